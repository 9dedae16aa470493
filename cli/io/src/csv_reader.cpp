// SPDX-License-Identifier: GPL-2.0-or-later
// CSV signals. Accepted shapes:
//   - one column of values (then --fs gives the sample rate);
//   - a header row and one or more columns, one of which may be a time column (named "t",
//     "time", "time_s", "time (s)", "seconds", or anything starting with "time");
//   - no header, several columns: the first is time unless --fs is given.
// Delimiter: comma, semicolon or tab, whichever the first line uses most (with ';' a decimal
// comma is accepted). Lines whose first non-blank character is '#' are comments, blank lines
// are skipped. The time column must be strictly increasing and uniform, as check_time_axis
// (time_axis.hpp, shared with the NPY reader) says; the first row that breaks this is named.
#include <fcntl.h>
#include <fmt/core.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string_view>

#include "sift/io/error.hpp"
#include "sift/io/limits.hpp"
#include "sift/io/paths.hpp"
#include "sift/io/quote.hpp"
#include "sift/io/signal.hpp"
#include "sift/io/time_axis.hpp"

namespace sift::io {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

std::string unquote(std::string_view s) {
  s = trim(s);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return std::string(s);
}

char detect_delimiter(std::string_view line) {
  const auto commas = std::count(line.begin(), line.end(), ',');
  const auto semis = std::count(line.begin(), line.end(), ';');
  const auto tabs = std::count(line.begin(), line.end(), '\t');
  if (tabs >= commas && tabs >= semis && tabs > 0) return '\t';
  if (semis >= commas && semis > 0) return ';';
  return ',';
}

void split(std::string_view line, char delim, std::vector<std::string_view>& cells) {
  cells.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t pos = line.find(delim, start);
    if (pos == std::string_view::npos) {
      cells.push_back(trim(line.substr(start)));
      return;
    }
    cells.push_back(trim(line.substr(start, pos - start)));
    start = pos + 1;
  }
}

/// Parses a whole cell as a double (nan/inf accepted; the finiteness check comes later).
bool parse_number(std::string_view cell, bool decimal_comma, double& value) {
  if (cell.size() >= 2 && cell.front() == '"' && cell.back() == '"') {
    cell = cell.substr(1, cell.size() - 2);
  }
  if (cell.empty()) return false;
  std::string buf;
  if (decimal_comma && cell.find(',') != std::string_view::npos) {
    buf.assign(cell);
    std::replace(buf.begin(), buf.end(), ',', '.');
    cell = buf;
  }
  if (cell.front() == '+') cell.remove_prefix(1);
  const char* first = cell.data();
  const char* last = cell.data() + cell.size();
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec == std::errc::result_out_of_range) {
    // from_chars reports over/underflow without a value: map to +-inf / 0 as strtod does.
    value = std::strtod(std::string(cell).c_str(), nullptr);
    return true;
  }
  return ec == std::errc() && ptr == last;
}

bool is_time_name(std::string name) {
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return name == "t" || name == "t_s" || name == "seconds" || name == "sec" ||
         name.rfind("time", 0) == 0;
}

}  // namespace

namespace {

/// The cells of a CSV text: header names (or col1..colN), numeric columns, and the file line
/// of each data row. No interpretation of what the columns mean.
struct CsvGrid {
  std::vector<std::string> header;
  std::vector<std::vector<double>> columns;
  std::vector<std::size_t> row_line;
  bool has_header = false;
};

CsvGrid parse_grid(const std::string& text, const std::string& name) {
  const std::string where = printable(name);
  std::vector<std::string_view> cells;
  std::vector<std::string> header;
  std::vector<std::vector<double>> columns;
  std::vector<std::size_t> row_line;  // file line of each data row, for messages
  char delim = 0;
  bool decimal_comma = false;
  std::size_t line_no = 0;
  std::size_t width = 0;
  bool has_header = false;

  std::string_view rest(text);
  if (rest.substr(0, 3) == "\xEF\xBB\xBF") rest.remove_prefix(3);  // UTF-8 byte-order mark
  while (!rest.empty()) {
    const std::size_t eol = rest.find('\n');
    std::string_view line = rest.substr(0, eol);
    rest = eol == std::string_view::npos ? std::string_view{} : rest.substr(eol + 1);
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string_view content = trim(line);
    if (content.empty() || content.front() == '#') continue;

    if (delim == 0) {
      delim = detect_delimiter(content);
      decimal_comma = delim == ';';
      split(content, delim, cells);
      width = cells.size();
      double probe = 0.0;
      const bool numeric = std::all_of(cells.begin(), cells.end(), [&](std::string_view c) {
        return parse_number(c, decimal_comma, probe);
      });
      columns.assign(width, {});
      if (!numeric) {
        has_header = true;
        // Names are kept printable (io::printable): they reach messages, tables and plots.
        for (auto c : cells) header.push_back(printable(unquote(c)));
        continue;
      }
    } else {
      split(content, delim, cells);
    }
    if (cells.size() != width) {
      throw Error(fmt::format("{}: line {} has {} cells, expected {}", where, line_no, cells.size(),
                              width));
    }
    for (std::size_t c = 0; c < width; ++c) {
      double v = 0.0;
      if (!parse_number(cells[c], decimal_comma, v)) {
        const std::string col = header.empty()
                                    ? fmt::format("{}", c + 1)
                                    : fmt::format("{} ({})", c + 1, io::quoted(header[c]));
        throw Error(fmt::format("{}: line {}, column {}: {} is not a number", where, line_no, col,
                                io::quoted(cells[c])));
      }
      columns[c].push_back(v);
    }
    row_line.push_back(line_no);
  }
  if (delim == 0) throw Error(fmt::format("{}: no data (only comments or blank lines)", where));
  if (row_line.empty()) throw Error(fmt::format("{}: header but no data rows", where));
  if (header.empty()) {
    for (std::size_t c = 0; c < width; ++c) header.push_back(fmt::format("col{}", c + 1));
  }
  return {std::move(header), std::move(columns), std::move(row_line), has_header};
}

}  // namespace

Table parse_csv_table(const std::string& text, const std::string& name) {
  CsvGrid g = parse_grid(text, name);
  return {std::move(g.header), std::move(g.columns)};
}

Signal parse_csv(const std::string& text, const std::string& name, const ReadOptions& opts) {
  CsvGrid g = parse_grid(text, name);
  auto& header = g.header;
  auto& columns = g.columns;
  const auto& row_line = g.row_line;
  const std::size_t width = header.size();

  // Which column, if any, is time?
  std::optional<std::size_t> time_col;
  if (g.has_header) {
    for (std::size_t c = 0; c < width; ++c) {
      if (is_time_name(header[c])) {
        time_col = c;
        break;
      }
    }
  } else if (width > 1 && !opts.sample_rate) {
    time_col = 0;
  }

  Signal s;
  s.path = name;
  s.format = "CSV";
  if (time_col) {
    const TimeAxis axis = check_time_axis(
        columns[*time_col], name, header[*time_col],
        [&](std::size_t i) { return fmt::format("line {}", row_line[i]); }, opts.sample_rate);
    s.sample_rate = axis.sample_rate;
    s.start_time = axis.start;
  } else {
    if (!opts.sample_rate) {
      throw Error(fmt::format(
          "{}: no time column; give the sample rate with --fs HZ (or add a 'time_s' column)",
          printable(name)));
    }
    s.sample_rate = *opts.sample_rate;
  }
  for (std::size_t c = 0; c < width; ++c) {
    if (time_col && c == *time_col) continue;
    s.channel_names.push_back(header[c]);
    s.channels.push_back(std::move(columns[c]));
  }
  if (s.channels.empty()) {
    throw Error(fmt::format("{}: only a time column, no values", printable(name)));
  }
  return s;
}

std::string read_text_file(const std::string& path) {
  const std::uint64_t size = check_readable(path);
  const std::string where = printable(path);
  check_memory(static_cast<double>(size), where, "the whole file is read into memory");
  // Read at most the size stat() gave: a file that grows while it is read (a log being
  // written) is read as it was.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw Error(fmt::format("{}: cannot open: {}", where, std::strerror(errno)));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {  // replaced since check_readable
    ::close(fd);
    throw Error(fmt::format("{}: is not a regular file; sift reads regular files", where));
  }
  std::string bytes(static_cast<std::size_t>(size), '\0');
  std::size_t got = 0;
  while (got < bytes.size()) {
    const ::ssize_t n = ::read(fd, bytes.data() + got, bytes.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw Error(fmt::format("{}: read failed: {}", where, std::strerror(err)));
    }
    if (n == 0) break;  // shrank while being read
    got += static_cast<std::size_t>(n);
  }
  ::close(fd);
  bytes.resize(got);
  if (bytes.empty()) throw Error(fmt::format("{}: file is empty", where));
  return bytes;
}

namespace {

/// The decoded grid of a CSV text holds at most one double per cell, and a cell ends at a
/// delimiter or a line end: bytes + 8 per such byte bounds what parsing allocates.
void check_csv_memory(const std::string& text, const std::string& path) {
  const auto ends = std::count_if(text.begin(), text.end(), [](char c) {
    return c == ',' || c == ';' || c == '\t' || c == '\n';
  });
  check_memory(static_cast<double>(text.size()) + 8.0 * (static_cast<double>(ends) + 1.0),
               printable(path), "its cells are decoded as 8-byte numbers");
}

}  // namespace

Signal read_csv(const std::string& path, const ReadOptions& opts) {
  const std::string text = read_text_file(path);
  check_csv_memory(text, path);
  return parse_csv(text, path, opts);
}

Table read_csv_table(const std::string& path) {
  const std::string text = read_text_file(path);
  check_csv_memory(text, path);
  return parse_csv_table(text, path);
}

}  // namespace sift::io
