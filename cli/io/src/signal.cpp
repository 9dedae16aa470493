// SPDX-License-Identifier: GPL-2.0-or-later
#include "sift/io/signal.hpp"

#include <fmt/core.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "sift/io/channel_reader.hpp"
#include "sift/io/error.hpp"
#include "sift/io/json.hpp"
#include "sift/io/limits.hpp"
#include "sift/io/npy.hpp"
#include "sift/io/paths.hpp"
#include "sift/io/quote.hpp"
#include "sift/io/time_axis.hpp"
#include "sift/io/transaction.hpp"

namespace sift::io {
namespace {

/// The side file `<npy>.json` when there is one (nullopt when nothing of that name exists).
/// One that exists must be a readable regular file holding a JSON object.
std::optional<nlohmann::json> read_side_file(const std::string& npy) {
  const std::string side = npy + ".json";
  struct stat st {};
  if (::stat(side.c_str(), &st) != 0 && errno == ENOENT) return std::nullopt;
  nlohmann::json j = read_json_file(side);  // a FIFO, folder, ... is refused here
  if (!j.is_object()) {
    throw Error(fmt::format(
        "{}: expected a JSON object (the side file sift writes beside an NPY), got {}; fix or "
        "remove it",
        printable(side), json_type_name(j)));
  }
  return j;
}

/// The column names of a side file, printable; empty when it names none. Wrong types are
/// errors, naming the side file.
std::vector<std::string> side_columns(const nlohmann::json& j, const std::string& npy) {
  std::vector<std::string> names;
  const auto it = j.find("columns");
  if (it == j.end()) return names;
  const auto* columns = it->get_ptr<const nlohmann::json::array_t*>();
  if (columns == nullptr) {
    throw Error(fmt::format("{}.json: columns: expected an array of strings, got {}",
                            printable(npy), json_type_name(*it)));
  }
  for (std::size_t i = 0; i < columns->size(); ++i) {
    const auto* name = (*columns)[i].get_ptr<const std::string*>();
    if (name == nullptr) {
      throw Error(fmt::format("{}.json: columns[{}]: expected a string, got {}", printable(npy), i,
                              json_type_name((*columns)[i])));
    }
    names.push_back(printable(*name));
  }
  return names;
}

/// What the side file `<npy>.json` says: the column names (empty unless one per column) and the
/// sample rate.
struct NpySide {
  std::vector<std::string> names;
  std::optional<double> rate;
};
NpySide npy_side(const std::string& path, std::size_t cols) {
  NpySide side;
  const auto j = read_side_file(path);
  if (!j) return side;
  side.names = side_columns(*j, path);
  if (side.names.size() != cols) side.names.clear();
  if (const auto it = j->find("sample_rate"); it != j->end()) {
    const double v = it->is_number() ? it->get<double>() : 0.0;
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw Error(fmt::format(
          "{}.json: sample_rate: expected a positive number of Hz, got {}", printable(path),
          it->is_number() ? fmt::format("{}", v) : std::string(json_type_name(*it))));
    }
    side.rate = v;
  }
  return side;
}

/// The sample rate of an NPY without a time column: the side file's (which --fs must match),
/// or --fs.
double npy_rate(const std::string& path, const std::optional<double>& side_rate,
                const ReadOptions& opts) {
  const std::string where = printable(path);
  if (side_rate) {
    if (opts.sample_rate && std::abs(*opts.sample_rate - *side_rate) > 1e-9 * *side_rate) {
      throw Error(
          fmt::format("{}: --fs {} Hz disagrees with the file's {} Hz (side file {}.json); "
                      "drop --fs",
                      where, *opts.sample_rate, *side_rate, where));
    }
    return *side_rate;
  }
  if (opts.sample_rate) return *opts.sample_rate;
  throw Error(fmt::format("{}: NPY carries no sample rate; give it with --fs HZ", where));
}

}  // namespace

Signal read_npy(const std::string& path, const ReadOptions& opts) {
  const std::string where = printable(path);
  const NpyArray a = parse_npy(read_text_file(path), path);
  Signal s;
  s.path = path;
  s.format = "NPY";
  const std::size_t rows = a.shape[0];
  const std::size_t cols = a.shape.size() == 2 ? a.shape[1] : 1;
  if (rows == 0 || cols == 0) throw Error(fmt::format("{}: array is empty", where));
  // A side file written by `sift` (<path>.json) may name the columns and give the rate.
  auto [names, side_rate] = npy_side(path, cols);
  std::size_t first = 0;
  if (!names.empty() && names.front() == "time_s") first = 1;
  if (first == 1) {
    // A time column: the same uniformity and --fs rules as a CSV's.
    std::vector<double> t(rows);
    for (std::size_t r = 0; r < rows; ++r) t[r] = a.at(r, 0);
    const TimeAxis axis = check_time_axis(
        t, path, "time_s", [](std::size_t i) { return fmt::format("row {}", i); },
        opts.sample_rate);
    if (side_rate && !(std::abs(1.0 / *side_rate - axis.step) <= axis.rate_tolerance)) {
      throw Error(fmt::format(
          "{}: the side file's sample_rate {} Hz disagrees with the time_s column's {:.9g} Hz; "
          "fix or remove {}.json",
          where, *side_rate, axis.sample_rate, where));
    }
    s.sample_rate = axis.sample_rate;
    s.start_time = axis.start;
  } else {
    s.sample_rate = npy_rate(path, side_rate, opts);
  }
  for (std::size_t c = first; c < cols; ++c) {
    std::vector<double> col(rows);
    for (std::size_t r = 0; r < rows; ++r) col[r] = a.at(r, c);
    s.channels.push_back(std::move(col));
    s.channel_names.push_back(names.empty() ? fmt::format("col{}", c + 1) : names[c]);
  }
  if (s.channels.empty()) throw Error(fmt::format("{}: only a time column", where));
  return s;
}

Table read_table(const std::string& path) {
  note_input(path);  // no output of this run may replace it
  const std::string ext = extension_of(path);
  if (ext == ".npy") {
    const NpyArray a = parse_npy(read_text_file(path), path);
    const std::size_t rows = a.shape[0];
    const std::size_t cols = a.shape.size() == 2 ? a.shape[1] : 1;
    std::vector<std::string> names;
    if (const auto j = read_side_file(path)) names = side_columns(*j, path);
    if (names.size() != cols) names.clear();
    Table t;
    for (std::size_t c = 0; c < cols; ++c) {
      t.names.push_back(names.empty() ? fmt::format("col{}", c + 1) : names[c]);
      std::vector<double> col(rows);
      for (std::size_t r = 0; r < rows; ++r) col[r] = a.at(r, c);
      t.columns.push_back(std::move(col));
    }
    return t;
  }
  return read_csv_table(path);
}

Signal read_signal(const std::string& path, const ReadOptions& opts) {
  const std::string where = printable(path);
  if (opts.sample_rate && !(*opts.sample_rate > 0.0 && std::isfinite(*opts.sample_rate))) {
    throw Error(
        fmt::format("{}: --fs {} is not a sample rate; it must be a positive "
                    "number of Hz",
                    where, *opts.sample_rate));
  }
  note_input(path);  // no output of this run may replace it
  const std::string ext = extension_of(path);
  Signal s;
  if (ext == ".csv" || ext == ".txt" || ext == ".tsv") {
    s = read_csv(path, opts);
  } else if (ext == ".npy") {
    s = read_npy(path, opts);
  } else {
    s = read_audio(path, opts);
  }
  if (!(s.sample_rate > 0.0) || !std::isfinite(s.sample_rate)) {
    throw Error(fmt::format("{}: sample rate {} Hz is not positive", where, s.sample_rate));
  }
  if (!opts.allow_nonfinite) check_finite(s);
  check_magnitude(s);
  return s;
}

void check_finite(const Signal& s) {
  std::size_t bad = 0;
  std::size_t first_index = 0;
  std::string first_channel;
  for (std::size_t c = 0; c < s.channels.size(); ++c) {
    for (std::size_t i = 0; i < s.channels[c].size(); ++i) {
      if (!std::isfinite(s.channels[c][i])) {
        if (bad == 0) {
          first_index = i;
          first_channel = s.channel_names[c];
        }
        ++bad;
      }
    }
  }
  if (bad > 0) {
    throw Error(fmt::format(
        "{}: {} NaN/Inf sample{} (first: channel {}, sample {}); clean the data or pass "
        "--allow-nonfinite",
        printable(s.path), bad, bad == 1 ? "" : "s", printable(first_channel), first_index));
  }
}

void check_magnitude(const Signal& s) {
  double peak = 0.0;
  std::size_t first_index = 0;
  std::size_t first_channel = s.channels.size();
  for (std::size_t c = 0; c < s.channels.size(); ++c) {
    for (std::size_t i = 0; i < s.channels[c].size(); ++i) {
      const double m = std::abs(s.channels[c][i]);
      if (!std::isfinite(m) || m <= kMaxSampleMagnitude) continue;  // NaN/Inf: check_finite
      if (first_channel == s.channels.size()) {
        first_channel = c;
        first_index = i;
      }
      peak = std::max(peak, m);
    }
  }
  if (first_channel == s.channels.size()) return;
  throw Error(fmt::format(
      "{}: samples reach {:.3g} (first at sample {}, channel {}); Sift accepts |x| <= {:g} so "
      "that energies (squares, sums of squares) stay finite; rescale the data",
      printable(s.path), peak, first_index, printable(s.channel_names[first_channel]),
      kMaxSampleMagnitude));
}

std::size_t channel_index(const Signal& s, const std::string& which) {
  const std::string where = printable(s.path);
  const std::size_t count = s.channel_names.size();
  if (which.empty()) return 0;
  std::size_t k = 0;
  const auto [ptr, ec] = std::from_chars(which.data(), which.data() + which.size(), k);
  if (ec == std::errc() && ptr == which.data() + which.size()) {
    if (k < 1 || k > count) {
      throw Error(
          fmt::format("{}: --channel {} out of range: the file has {} channel{} "
                      "(1..{})",
                      where, which, count, count == 1 ? "" : "s", count));
    }
    return k - 1;
  }
  std::string names;
  std::size_t index = count;
  for (std::size_t c = 0; c < count; ++c) {
    if (s.channel_names[c] == which) index = c;
    if (c < 20) names += (c ? ", " : "") + printable(s.channel_names[c]);
  }
  if (count > 20) names += fmt::format(", ... ({} in all)", count);
  if (index == count) {
    throw Error(fmt::format("{}: no channel named {}; the channels are: {}", where,
                            io::quoted(which), names));
  }
  return index;
}

Channel select_channel(const Signal& s, const std::string& which) {
  const std::size_t index = channel_index(s, which);
  Channel ch;
  ch.path = s.path;
  ch.name = s.channel_names[index];
  ch.sample_rate = s.sample_rate;
  ch.samples = s.channels[index];
  ch.start_time = s.start_time;
  return ch;
}

namespace {

/// A 1-D or 2-D NPY's channel read piece by piece, or nullopt when the side file names a time
/// column (whose uniformity needs the whole column: the caller reads the file whole).
std::optional<ChannelReader::Opened> open_npy_channel(const std::string& path,
                                                      const ReadOptions& opts,
                                                      const std::string& channel) {
  const std::string where = printable(path);
  const std::uint64_t size = check_readable(path);
  constexpr std::uint64_t kHead = std::uint64_t{1} << 20;  // far beyond any real header
  auto in = std::make_shared<std::ifstream>(path, std::ios::binary);
  if (!*in) throw Error(fmt::format("{}: cannot open", where));
  std::string head(static_cast<std::size_t>(std::min(size, kHead)), '\0');
  in->read(head.data(), static_cast<std::streamsize>(head.size()));
  if (in->gcount() != static_cast<std::streamsize>(head.size())) {
    throw Error(fmt::format("{}: read failed", where));
  }
  const NpyLayout l = parse_npy_layout(head, size, path);
  const std::size_t rows = l.shape[0];
  const std::size_t cols = l.shape.size() == 2 ? l.shape[1] : 1;
  if (rows == 0 || cols == 0) throw Error(fmt::format("{}: array is empty", where));
  const NpySide side = npy_side(path, cols);
  if (!side.names.empty() && side.names.front() == "time_s") return std::nullopt;
  Signal names;
  names.path = path;
  for (std::size_t c = 0; c < cols; ++c) {
    names.channel_names.push_back(side.names.empty() ? fmt::format("col{}", c + 1) : side.names[c]);
  }
  const std::size_t index = channel_index(names, channel);
  ChannelReader::Opened o;
  o.name = names.channel_names[index];
  o.sample_rate = npy_rate(path, side.rate, opts);
  o.frames = rows;
  o.read = [in, l, rows, cols, index, where](std::size_t first, std::span<double> out) {
    const auto w = static_cast<std::size_t>(l.width);
    // Row-major 2-D: whole rows are read and the column picked; otherwise the column is
    // contiguous.
    const bool strided = cols > 1 && !l.fortran_order;
    const std::size_t stride = strided ? cols : 1;
    constexpr std::size_t kPiece = std::size_t{1} << 16;
    std::string buf;
    for (std::size_t done = 0; done < out.size();) {
      const std::size_t want = std::min(kPiece, out.size() - done), row = first + done;
      // The element of (row, index) in the file's order.
      const std::size_t at = strided           ? row * cols + index
                             : l.fortran_order ? index * rows + row
                                               : row;
      buf.resize(((want - 1) * stride + 1) * w);
      in->clear();
      in->seekg(static_cast<std::streamoff>(l.data_offset + at * w));
      in->read(buf.data(), static_cast<std::streamsize>(buf.size()));
      if (in->gcount() != static_cast<std::streamsize>(buf.size())) {
        throw Error(fmt::format("{}: read failed at row {}", where, first + done));
      }
      for (std::size_t i = 0; i < want; ++i)
        out[done + i] = npy_value(l, buf.data() + i * stride * w);
      done += want;
    }
  };
  return o;
}

}  // namespace

ChannelReader::ChannelReader(const std::string& path, const ReadOptions& opts,
                             const std::string& channel)
    : path_(path), allow_nonfinite_(opts.allow_nonfinite) {
  const std::string ext = extension_of(path);
  const bool text = ext == ".csv" || ext == ".txt" || ext == ".tsv";
  if (!text &&
      !(opts.sample_rate && !(*opts.sample_rate > 0.0 && std::isfinite(*opts.sample_rate)))) {
    note_input(path);  // no output of this run may replace it
    std::optional<Opened> o = ext == ".npy"
                                  ? open_npy_channel(path, opts, channel)
                                  : std::optional(open_audio_channel(path, opts, channel));
    if (o) {
      if (!(o->sample_rate > 0.0) || !std::isfinite(o->sample_rate)) {
        throw Error(
            fmt::format("{}: sample rate {} Hz is not positive", printable(path), o->sample_rate));
      }
      name_ = std::move(o->name);
      sample_rate_ = o->sample_rate;
      frames_ = o->frames;
      read_ = std::move(o->read);
      streamed_ = true;
      return;
    }
  }
  Signal s = read_signal(path, opts);  // the CSV readers, and every refusal of a bad --fs
  const std::size_t index = channel_index(s, channel);
  name_ = s.channel_names[index];
  sample_rate_ = s.sample_rate;
  start_time_ = s.start_time;
  held_ = std::move(s.channels[index]);
  frames_ = held_.size();
}

Channel ChannelReader::take() {
  Channel ch;
  ch.path = path_;
  ch.name = name_;
  ch.sample_rate = sample_rate_;
  ch.start_time = start_time_;
  ch.samples = std::move(held_);
  frames_ = 0;
  return ch;
}

void ChannelReader::read(std::size_t first, std::span<double> out) {
  if (first > frames_ || out.size() > frames_ - first) {
    throw Error(fmt::format("{}: samples [{}, {}) are outside the {} the channel has",
                            printable(path_), first, first + out.size(), frames_));
  }
  if (!streamed_) {
    std::copy_n(held_.begin() + static_cast<std::ptrdiff_t>(first), out.size(), out.begin());
    return;
  }
  read_(first, out);
  // read_signal's checks, on the piece.
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double v = out[i];
    if (!std::isfinite(v) && !allow_nonfinite_) {
      throw Error(fmt::format(
          "{}: NaN/Inf sample (channel {}, sample {}); clean the data or pass --allow-nonfinite",
          printable(path_), printable(name_), first + i));
    }
    if (std::isfinite(v) && std::abs(v) > kMaxSampleMagnitude) {
      throw Error(fmt::format(
          "{}: samples reach {:.3g} (at sample {}, channel {}); Sift accepts |x| <= {:g} so that "
          "energies (squares, sums of squares) stay finite; rescale the data",
          printable(path_), std::abs(v), first + i, printable(name_), kMaxSampleMagnitude));
    }
  }
}

}  // namespace sift::io
