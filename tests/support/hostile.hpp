// SPDX-License-Identifier: GPL-2.0-or-later
// The machinery of the hostile-input suite (tests/cli/hostile_test.cpp, issue #15): run `sift`
// in a folder of its own under resource limits and a wall-clock budget, photograph the folder
// before and after, and check what an output file holds.
//
// The child gets stdin from /dev/null, stdout and stderr in files outside its folder, its own
// process group (a timeout kills the group), RLIMIT_AS (bounded memory; not under AddressSanitizer,
// whose shadow memory reserves terabytes of address space), RLIMIT_CPU, RLIMIT_FSIZE and no core
// files.
#pragma once

#include <fcntl.h>
#include <sndfile.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace sift::test::hostile {

namespace fs = std::filesystem;

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

/// How much slower sift runs under the sanitizers: time budgets are multiplied by this.
inline constexpr double kSanitizerSlowdown = 5.0;

/// The address-space limit of the child outside sanitizers (the 4 GiB --max-memory default of
/// sift plus room for the program, its libraries and its threads' stacks).
inline constexpr rlim_t kAddressSpace = rlim_t{6} << 30;
/// No output of the suite comes near this; a runaway writer is stopped by SIGXFSZ.
inline constexpr rlim_t kFileSize = rlim_t{512} << 20;

struct Limits {
  double wall_seconds = 10.0;  ///< killed (the whole process group) after this
  int interrupt_signal = 0;    ///< sent once a hidden ('.') entry shows up in the folder, or ...
  double interrupt_after = 0;  ///< ... after this many seconds (0: only on a hidden entry)
  std::string drain;           ///< a FIFO in the folder that is read (and discarded) meanwhile
};

struct Outcome {
  int code = -1;   ///< exit status, or 128 + signal number
  int signal = 0;  ///< the signal that ended it, 0 if it exited
  bool timed_out = false;
  bool interrupted = false;  ///< Limits::interrupt_signal was sent
  double seconds = 0;
  long max_rss_kb = 0;
  std::string out;
  std::string err;
};

inline std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline bool has_hidden_entry(const fs::path& dir) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().filename().string().front() == '.') return true;
  }
  return false;
}

/// Runs `exe args...` in `cwd`; stdout and stderr go through files in `io`.
inline Outcome run_limited(const std::string& exe, const std::vector<std::string>& args,
                           const fs::path& cwd, const fs::path& io, const Limits& lim) {
  std::vector<std::string> strings{exe};
  strings.insert(strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  argv.reserve(strings.size() + 1);
  for (auto& s : strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  const std::string dir = cwd.string();
  const std::string out_path = (io / "stdout").string();
  const std::string err_path = (io / "stderr").string();
  const int in_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  const int out_fd = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  const int err_fd = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  int drain_fd = -1;
  if (!lim.drain.empty()) {
    drain_fd = ::open((cwd / lim.drain).c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  }
  Outcome r;
  if (in_fd < 0 || out_fd < 0 || err_fd < 0) {
    r.err = "hostile: cannot open the capture files";
    return r;
  }
  const double wall = lim.wall_seconds * (kSanitized ? kSanitizerSlowdown : 1.0);
  const auto cpu = static_cast<rlim_t>(wall) + 5;
  const rlimit as_limit{kAddressSpace, kAddressSpace};
  const rlimit cpu_limit{cpu, cpu + 5};
  const rlimit fsize_limit{kFileSize, kFileSize};
  const rlimit core_limit{0, 0};

  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {  // the child: async-signal-safe calls only
    (void)::setpgid(0, 0);
    if (::chdir(dir.c_str()) != 0) ::_exit(126);
    if (::dup2(in_fd, 0) < 0 || ::dup2(out_fd, 1) < 0 || ::dup2(err_fd, 2) < 0) ::_exit(126);
    if (!kSanitized) (void)::setrlimit(RLIMIT_AS, &as_limit);
    (void)::setrlimit(RLIMIT_CPU, &cpu_limit);
    (void)::setrlimit(RLIMIT_FSIZE, &fsize_limit);
    (void)::setrlimit(RLIMIT_CORE, &core_limit);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(in_fd);
  ::close(out_fd);
  ::close(err_fd);
  if (pid < 0) {
    r.err = std::string("hostile: fork failed: ") + std::strerror(errno);
    if (drain_fd >= 0) ::close(drain_fd);
    return r;
  }
  (void)::setpgid(pid, pid);  // both sides, whichever runs first; EACCES after exec is harmless
  int status = 0;
  rusage usage{};
  std::vector<char> sink(1 << 16);
  for (;;) {
    const pid_t w = ::wait4(pid, &status, WNOHANG, &usage);
    if (w == pid) break;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (elapsed > wall) {
      (void)::kill(-pid, SIGKILL);
      (void)::kill(pid, SIGKILL);
      (void)::wait4(pid, &status, 0, &usage);
      r.timed_out = true;
      break;
    }
    if (lim.interrupt_signal != 0 && !r.interrupted &&
        ((lim.interrupt_after > 0 && elapsed >= lim.interrupt_after) || has_hidden_entry(cwd))) {
      (void)::kill(pid, lim.interrupt_signal);
      r.interrupted = true;
    }
    if (drain_fd >= 0) {
      while (::read(drain_fd, sink.data(), sink.size()) > 0) {
      }
    }
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  if (drain_fd >= 0) ::close(drain_fd);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.max_rss_kb = usage.ru_maxrss;
  if (WIFEXITED(status)) {
    r.code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    r.signal = WTERMSIG(status);
    r.code = 128 + r.signal;
  }
  r.out = read_all(out_path);
  r.err = read_all(err_path);
  return r;
}

// ---- The folder before and after ------------------------------------------------------------

struct Entry {
  char type = '?';  ///< f regular, d folder, l symlink, p FIFO, c/b device, s socket
  std::uintmax_t size = 0;
  std::int64_t mtime_ns = 0;
  std::uint64_t inode = 0;
  std::uint64_t hash = 0;  ///< FNV-1a of a regular file's bytes
  std::string link;        ///< a symlink's target
};
using Snapshot = std::map<std::string, Entry>;  ///< by path relative to the folder

inline std::uint64_t fnv1a(const fs::path& p) {
  std::uint64_t h = 1469598103934665603ULL;
  std::ifstream in(p, std::ios::binary);
  std::vector<char> buf(1 << 16);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const auto n = static_cast<std::size_t>(in.gcount());
    for (std::size_t i = 0; i < n; ++i) {
      h ^= static_cast<unsigned char>(buf[i]);
      h *= 1099511628211ULL;
    }
  }
  return h;
}

inline char type_of(mode_t m) {
  if (S_ISREG(m)) return 'f';
  if (S_ISDIR(m)) return 'd';
  if (S_ISLNK(m)) return 'l';
  if (S_ISFIFO(m)) return 'p';
  if (S_ISCHR(m)) return 'c';
  if (S_ISBLK(m)) return 'b';
  if (S_ISSOCK(m)) return 's';
  return '?';
}

inline const char* type_name(char t) {
  switch (t) {
    case 'f':
      return "a regular file";
    case 'd':
      return "a folder";
    case 'l':
      return "a symlink";
    case 'p':
      return "a FIFO";
    case 'c':
      return "a character device";
    case 'b':
      return "a block device";
    case 's':
      return "a socket";
    default:
      return "something else";
  }
}

/// Every entry under `root` (symlinks and FIFOs are looked at, never followed or opened).
inline Snapshot snapshot(const fs::path& root) {
  Snapshot s;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(root, ec), end; !ec && it != end; it.increment(ec)) {
    struct stat st {};
    if (::lstat(it->path().c_str(), &st) != 0) continue;
    Entry e;
    e.type = type_of(st.st_mode);
    e.size = static_cast<std::uintmax_t>(st.st_size);
    e.mtime_ns = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
    e.inode = static_cast<std::uint64_t>(st.st_ino);
    if (e.type == 'f') e.hash = fnv1a(it->path());
    if (e.type == 'l') e.link = fs::read_symlink(it->path(), ec).string();
    s[it->path().lexically_relative(root).generic_string()] = e;
  }
  return s;
}

// ---- What an output holds -------------------------------------------------------------------

/// Bytes a terminal would interpret, escaped for a failure message.
inline std::string escaped(const std::string& s, std::size_t max = 600) {
  std::string out;
  for (const char ch : s.substr(0, max)) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') {
      out += "\\n";
    } else if (c < 0x20 || c == 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", c);
      out += b;
    } else {
      out += ch;
    }
  }
  if (s.size() > max) out += "...(" + std::to_string(s.size()) + " bytes)";
  return out;
}

/// "" when every data cell of a sift CSV ('#' lines, one header row, numbers) is a finite
/// number (or NaN, with `nan_ok`: a documented "no value"), else what is wrong first.
inline std::string csv_problem(const std::string& text, bool nan_ok = false) {
  std::istringstream in(text);
  std::string line;
  std::size_t lineno = 0;
  bool header = false;
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      header = true;
      continue;
    }
    ++rows;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str() || *end != '\0') {
        return "line " + std::to_string(lineno) + ": '" + escaped(cell, 40) + "' is not a number";
      }
      if (!std::isfinite(v) && !(nan_ok && std::isnan(v))) {
        return "line " + std::to_string(lineno) + ": non-finite value '" + cell + "'";
      }
    }
  }
  if (!header) return "no header row";
  return "";
}

/// "" for a little-endian float64 NPY whose every value is finite.
inline std::string npy_problem(const std::string& bytes, bool nan_ok = false) {
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0) return "not an NPY file";
  const auto u8 = [&](std::size_t i) {
    return static_cast<std::size_t>(static_cast<unsigned char>(bytes[i]));
  };
  std::size_t header_len = 0;
  std::size_t start = 0;
  if (bytes[6] == 1) {
    header_len = u8(8) | (u8(9) << 8);
    start = 10;
  } else {
    if (bytes.size() < 12) return "truncated NPY header";
    header_len = u8(8) | (u8(9) << 8) | (u8(10) << 16) | (u8(11) << 24);
    start = 12;
  }
  if (start + header_len > bytes.size()) return "truncated NPY header";
  const std::string header = bytes.substr(start, header_len);
  if (header.find("'<f8'") == std::string::npos) return "";  // only float64 is checked
  const auto open = header.find('(', header.find("'shape'"));
  const auto close = header.find(')', open);
  if (open == std::string::npos || close == std::string::npos) return "no shape in the header";
  std::size_t count = 1;
  std::stringstream shape(header.substr(open + 1, close - open - 1));
  std::string dim;
  while (std::getline(shape, dim, ',')) {
    if (dim.find_first_of("0123456789") == std::string::npos) continue;
    count *= std::stoul(dim);
  }
  const std::size_t data = start + header_len;
  if (bytes.size() - data != count * sizeof(double)) {
    return "holds " + std::to_string(bytes.size() - data) + " data bytes for " +
           std::to_string(count) + " values";
  }
  for (std::size_t i = 0; i < count; ++i) {
    double v = 0;
    std::memcpy(&v, bytes.data() + data + i * sizeof(double), sizeof v);
    if (!std::isfinite(v) && !(nan_ok && std::isnan(v))) {
      return "value " + std::to_string(i) + " is " + std::to_string(v);
    }
  }
  return "";
}

/// "" for JSON whose numbers are all finite. nlohmann::json writes NaN and infinity as null, so
/// a null among numbers (in an array holding numbers, or in an object whose values are mostly
/// numbers) counts as a non-finite number unless `nan_ok`; other nulls (a WAV trace's
/// "time_column") are fine.
inline std::string json_problem(const std::string& text, bool nan_ok = false) {
  const auto j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return "not valid JSON";
  std::string bad;
  const auto numeric_siblings = [](const nlohmann::json& parent) {
    std::size_t numbers = 0;
    for (const auto& x : parent) {
      if (x.is_number()) ++numbers;
    }
    return parent.is_array() ? numbers > 0 : 2 * numbers >= parent.size();
  };
  const std::function<void(const nlohmann::json&, const nlohmann::json*, const std::string&)> walk =
      [&](const nlohmann::json& v, const nlohmann::json* parent, const std::string& where) {
        if (!bad.empty()) return;
        if (v.is_null()) {
          if (!nan_ok && parent != nullptr && numeric_siblings(*parent)) {
            bad = where + " is null among numbers (NaN or infinity)";
          }
        } else if (v.is_number_float() && !std::isfinite(v.get<double>())) {
          bad = where + " is not finite";
        } else if (v.is_object()) {
          for (const auto& [k, x] : v.items()) walk(x, &v, where + "/" + k);
        } else if (v.is_array()) {
          for (std::size_t i = 0; i < v.size(); ++i)
            walk(v[i], &v, where + "/" + std::to_string(i));
        }
      };
  walk(j, nullptr, "");
  return bad;
}

/// "" for a sound file (libsndfile) whose every sample is finite.
inline std::string audio_problem(const fs::path& p, bool nan_ok = false) {
  SF_INFO info{};
  SNDFILE* f = sf_open(p.c_str(), SFM_READ, &info);
  if (f == nullptr) return std::string("libsndfile cannot read it: ") + sf_strerror(nullptr);
  std::vector<double> buf(4096 * static_cast<std::size_t>(std::max(info.channels, 1)));
  std::string bad;
  for (;;) {
    const sf_count_t n = sf_readf_double(f, buf.data(), 4096);
    if (n <= 0) break;
    for (std::size_t i = 0; i < static_cast<std::size_t>(n * info.channels); ++i) {
      if (!std::isfinite(buf[i]) && !(nan_ok && std::isnan(buf[i]))) bad = "a sample is not finite";
    }
  }
  sf_close(f);
  return bad;
}

/// What is wrong with an output file, by its extension ("" if nothing, or not checked).
inline std::string output_problem(const fs::path& p, bool nan_ok = false) {
  std::string ext = p.extension().string();
  for (auto& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (ext == ".csv") return csv_problem(read_all(p), nan_ok);
  if (ext == ".npy") return npy_problem(read_all(p), nan_ok);
  if (ext == ".json") return json_problem(read_all(p), nan_ok);
  if (ext == ".wav" || ext == ".flac") return audio_problem(p, nan_ok);
  if (ext == ".png") {
    const std::string b = read_all(p);
    return b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0 ? "" : "not a PNG file";
  }
  if (ext == ".svg") return read_all(p).find("<svg") != std::string::npos ? "" : "not an SVG file";
  return "";
}

}  // namespace sift::test::hostile
