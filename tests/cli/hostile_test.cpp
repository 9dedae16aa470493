// SPDX-License-Identifier: GPL-2.0-or-later
// The hostile-input suite (issue #15): bad and edge inputs for every command, each run in a
// folder of its own holding a set of small inputs, under a memory limit and a time budget. Per
// case it checks
//   - the exit code (2 for refused input or usage, 0 for a finished run; some cases accept either),
//   - on failure: exactly one line on stderr, "sift: ...", naming the input or option at fault,
//     no byte below 0x20 but the final newline, no raw library text ("::", json.exception,
//     filesystem error, surface) and no 25-digit numbers,
//   - the folder afterwards: every file set up is still there, of the same type, with the same
//     bytes, inode and mtime; a failed run added nothing; a finished run added exactly its outputs
//     and no hidden temporaries,
//   - every CSV, NPY, JSON and sound file written holds finite numbers only, and so does stdout
//     (NaN is let through where a command documents it as "no value": dominant's steps with no
//     ridge, the study's damping ratio of rigid modes, runs given --allow-nonfinite),
//   - the time budget (killed after it) and the memory limit (RLIMIT_AS 6 GiB, RSS below a bound).
// One ctest test per case, "Issue15/Hostile.Case/<name>  # GetParam() = <class>", the class being
// d1..d12 (the numbered defects of the issue) or "regression" (the classes already handled):
// `ctest -R Issue15` runs the suite, `ctest -R '= d6$'` one class.
//
// Cases that fail on the current build are listed in known_failing() and reported as skipped,
// with what the build does, unless SIFT_HOSTILE_ALL=1 (which runs them, and fails): remove a
// name from the list when its fix lands. The "devnull_*" cases give /dev/null as an output, which
// a build that renames its outputs into place would replace, as root, by a regular file: they run
// only with SIFT_HOSTILE_DEVNULL=1 (and put /dev/null back with mknod if it was replaced). Cases
// that could exhaust memory if their defect came back ("heavy") need RLIMIT_AS and are skipped
// under the sanitizers, where the time budgets are 5x, and so are the input checks every analysis
// command shares, but for stft and emd (every run costs a second there); there the skipped cases,
// and the known failures, are not instantiated at all. SIFT_HOSTILE_VERBOSE=1
// prints every case's exit code, time, peak memory and stderr.
#include "hostile.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include "run_sift.hpp"

namespace {

namespace fs = std::filesystem;
namespace h = sift::test::hostile;

// ---- Known failures on the current build (issue #15); empty this as the fixes land ----------

// Case name -> what the current build still does wrong, by the defect classes of the issue. Empty
// since 2026-12-25; add a case here (with what the build does) only while its fix is under way.
// HostileTable.CoversEveryCommand fails on a name that no longer names a case.
const std::map<std::string, std::string>& known_failing() {
  static const std::map<std::string, std::string> m = {};
  return m;
}

// ---- Inputs ---------------------------------------------------------------------------------

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

double tone_at(std::size_t i, double fs = 1000.0) {
  const double t = static_cast<double>(i) / fs;
  // Two tones EMD separates without hitting its sifting cap (no warning on stderr).
  return std::sin(2.0 * std::numbers::pi * 50.0 * t) +
         0.5 * std::sin(2.0 * std::numbers::pi * 7.0 * t);
}

std::string time_csv(std::size_t n, const std::function<double(std::size_t)>& x, double fs = 1000.0,
                     double t0 = 0.0) {
  std::string s = "time_s,x\n";
  for (std::size_t i = 0; i < n; ++i) {
    s += num(t0 + static_cast<double>(i) / fs) + "," + num(x(i)) + "\n";
  }
  return s;
}

std::string column_csv(std::size_t n, const std::function<double(std::size_t)>& x) {
  std::string s = "x\n";
  for (std::size_t i = 0; i < n; ++i) s += num(x(i)) + "\n";
  return s;
}

std::string npy(const std::string& shape, const std::vector<double>& v,
                const std::string& descr = "<f8") {
  std::string hdr = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + shape + ", }";
  hdr += std::string((64 - (10 + hdr.size() + 1) % 64) % 64, ' ') + "\n";
  std::string out("\x93NUMPY\x01\x00", 8);
  out += static_cast<char>(hdr.size() & 0xff);
  out += static_cast<char>(hdr.size() >> 8);
  out += hdr;
  const std::size_t at = out.size();
  out.resize(at + v.size() * sizeof(double));
  if (!v.empty()) std::memcpy(out.data() + at, v.data(), v.size() * sizeof(double));
  return out;
}

std::vector<double> two_columns(std::size_t n, const std::function<double(std::size_t)>& t) {
  std::vector<double> v;
  for (std::size_t i = 0; i < n; ++i) {
    v.push_back(t(i));
    v.push_back(tone_at(i));
  }
  return v;
}

void le(std::string& s, std::uint32_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) s += static_cast<char>((v >> (8 * i)) & 0xffU);
}

/// A 16-bit PCM WAV; `data_bytes` of sample data (a ramp), the header claims `claimed` bytes.
std::string wav16(std::uint32_t channels, std::uint32_t rate, std::uint32_t data_bytes,
                  std::uint32_t claimed) {
  std::string s = "RIFF";
  le(s, 36 + claimed, 4);
  s += "WAVEfmt ";
  le(s, 16, 4);
  le(s, 1, 2);  // PCM
  le(s, channels, 2);
  le(s, rate, 4);
  le(s, rate * channels * 2, 4);
  le(s, channels * 2, 2);
  le(s, 16, 2);
  s += "data";
  le(s, claimed, 4);
  for (std::uint32_t i = 0; i < data_bytes / 2; ++i) le(s, (i * 37U) & 0x3fffU, 2);
  return s;
}

/// A string literal's bytes, NULs included.
template <std::size_t N>
std::string bytes_of(const char (&s)[N]) {
  return {s, N - 1};
}

void write_file(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

/// The inputs every case finds in its folder (unless bare).
const std::map<std::string, std::string>& standard_inputs() {
  static const std::map<std::string, std::string> m = [] {
    std::map<std::string, std::string> f;
    const auto tone = [](std::size_t i) { return tone_at(i); };
    f["tone.csv"] = time_csv(1000, tone);
    f["mono.csv"] = column_csv(1000, tone);
    f["mono.npy"] = npy("(1000,)", [] {
      std::vector<double> v;
      for (std::size_t i = 0; i < 1000; ++i) v.push_back(tone_at(i));
      return v;
    }());
    f["trace.npy"] =
        npy("(1000, 2)",
            two_columns(1000, [](std::size_t i) { return static_cast<double>(i) / 1000.0; }));
    f["trace.npy.json"] = "{\"columns\": [\"time_s\", \"x\"]}\n";
    f["nan.csv"] = time_csv(1000, [](std::size_t i) {
      return i == 500 ? std::numeric_limits<double>::quiet_NaN() : tone_at(i);
    });
    f["inf.csv"] = time_csv(1000, [](std::size_t i) {
      return i == 300 ? std::numeric_limits<double>::infinity() : tone_at(i);
    });
    f["huge.csv"] = time_csv(1000, [](std::size_t i) { return 1e200 * tone_at(i); });
    f["zeros.csv"] = time_csv(1000, [](std::size_t) { return 0.0; });
    f["const.csv"] = time_csv(1000, [](std::size_t) { return 3.0; });
    f["one.csv"] = column_csv(1, tone);
    f["two.csv"] = column_csv(2, [](std::size_t i) { return 1.0 + static_cast<double>(i); });
    f["three.csv"] = column_csv(3, [](std::size_t i) { return i == 1 ? -1.0 : 1.0; });
    std::string track = "time_s,freq_hz,amplitude\n";
    for (int i = 0; i < 50; ++i) {
      track += num(0.02 * i) + "," + num(50.0 + i) + "," + num(1.0 + 0.01 * i) + "\n";
    }
    f["track.csv"] = track;
    f["runup.wav"] = sift::test::slurp(sift::test::source_path("samples/runup.wav"));
    return f;
  }();
  return m;
}

// ---- Cases ----------------------------------------------------------------------------------

using Setup = std::function<void(const fs::path&)>;
/// A case's own check of the outcome: "" if fine, else what is wrong.
using Extra = std::function<std::string(const fs::path&, const h::Outcome&)>;

struct Case {
  std::string name;
  std::string klass;  ///< the defect class of issue #15 (d1..d12), or "regression"
  std::vector<std::string> args;
  std::vector<int> codes{0};         ///< accepted exit codes
  std::vector<std::string> names;    ///< an error line holds at least one of these
  std::vector<std::string> outputs;  ///< what a finished run may add or change ("dir/", "?opt")
  std::vector<Setup> setups;
  Extra extra;
  h::Limits limits;
  long max_rss_mb = 1024;
  bool heavy = false;  ///< may exhaust memory if defective: needs RLIMIT_AS
  /// Takes the same path through the reader as a case of stft and emd: skipped under the
  /// sanitizers, where every run costs a second (the suite would double the ASan stage of CI).
  bool shared_path = false;
  bool bare = false;  ///< the folder starts empty
  bool json_stdout = false;
  bool nan_ok = false;  ///< NaN (never infinity) is a documented "no value" in this output
  std::string gate;     ///< environment variable that must be 1 for the case to run

  Case& fails(std::vector<std::string> n) {
    codes = {2};
    names = std::move(n);
    return *this;
  }
  Case& writes(std::vector<std::string> o) {
    codes = {0};
    outputs = std::move(o);
    return *this;
  }
  /// Refused (2, naming one of n) or finished (0, writing o): both are fine.
  Case& either(std::vector<std::string> n, std::vector<std::string> o) {
    codes = {0, 2};
    names = std::move(n);
    outputs = std::move(o);
    return *this;
  }
  Case& given(Setup s) {
    setups.push_back(std::move(s));
    return *this;
  }
  Case& within(double s) {
    limits.wall_seconds = s;
    return *this;
  }
  Case& big() {
    heavy = true;
    return *this;
  }
  Case& rss(long mb) {
    max_rss_mb = mb;
    return *this;
  }
  Case& check(Extra e) {
    extra = std::move(e);
    return *this;
  }
  Case& json() {
    json_stdout = true;
    return *this;
  }
  Case& nan_allowed() {
    nan_ok = true;
    return *this;
  }
};

/// The class of the cases that pass now and must keep passing.
const char* const kReg = "regression";

Case C(std::string klass, std::string name, std::vector<std::string> args) {
  Case c;
  c.klass = std::move(klass);
  c.name = std::move(name);
  c.args = std::move(args);
  return c;
}

Setup file(const std::string& name, const std::string& bytes) {
  return [=](const fs::path& d) { write_file(d / name, bytes); };
}
Setup folder(const std::string& name) {
  return [=](const fs::path& d) { fs::create_directories(d / name); };
}
Setup fifo(const std::string& name) {
  return [=](const fs::path& d) { ASSERT_EQ(::mkfifo((d / name).c_str(), 0644), 0); };
}
Setup symlink(const std::string& target, const std::string& name) {
  return [=](const fs::path& d) { fs::create_symlink(target, d / name); };
}
Setup hardlink(const std::string& target, const std::string& name) {
  return [=](const fs::path& d) { fs::create_hard_link(d / target, d / name); };
}

Extra stdout_has(const std::string& text) {
  return [=](const fs::path&, const h::Outcome& r) {
    return r.code != 0 || r.out.find(text) != std::string::npos
               ? std::string()
               : "stdout does not say '" + text + "'";
  };
}

/// /dev/null must stay the character device 1:3; if a run replaced it, put it back (as root).
Extra devnull_intact() {
  return [](const fs::path&, const h::Outcome&) {
    struct stat st {};
    if (::lstat("/dev/null", &st) == 0 && S_ISCHR(st.st_mode) && st.st_rdev == makedev(1, 3)) {
      return std::string();
    }
    std::error_code ec;
    fs::remove("/dev/null", ec);
    const bool restored = ::mknod("/dev/null", S_IFCHR | 0666, makedev(1, 3)) == 0;
    if (restored) (void)::chmod("/dev/null", 0666);
    return std::string("/dev/null is no longer a character device") +
           (restored ? " (restored with mknod)" : " (COULD NOT RESTORE IT)");
  };
}

std::string repeat(char c, std::size_t n) { return std::string(n, c); }

std::vector<std::string> cat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The analysis commands, with the arguments that make each write one small output.
struct Analysis {
  std::string cmd;
  std::vector<std::string> options;  ///< compare's default frame (512) is too long for 1000 samples
  std::string flag;
  std::string out;
  [[nodiscard]] std::vector<std::string> sink(const std::string& to) const {
    return cat(options, {flag, to});
  }
};
const std::vector<Analysis>& analyses() {
  static const std::vector<Analysis> a = {
      {"stft", {}, "-o", "o.csv"},
      {"psd", {}, "-o", "o.csv"},
      {"peaks", {}, "-o", "o.csv"},
      {"emd", {}, "-o", "o.csv"},
      {"hht", {}, "-o", "o.csv"},
      {"dominant", {}, "-o", "o.csv"},
      {"marginal", {}, "-o", "o.csv"},
      {"compare", {"--frame", "128", "--hop", "32"}, "--png", "o.png"},
  };
  return a;
}

void add_analysis_cases(std::vector<Case>& v) {
  for (const auto& a : analyses()) {
    const auto run = [&](const std::vector<std::string>& head) { return cat(head, a.sink(a.out)); };
    const std::string& n = a.cmd;
    const std::size_t first = v.size();
    // Ordinary runs: the suite's checks pass on good input.
    v.push_back(C(kReg, n + "_ok_csv", run({n, "tone.csv"})).writes({a.out}));
    v.push_back(C(kReg, n + "_ok_npy_fs", run({n, "mono.npy", "--fs", "1000"})).writes({a.out}));
    // Files that are not signals.
    v.push_back(C(kReg, n + "_missing_file", run({n, "nope.csv"})).fails({"nope.csv"}));
    v.push_back(
        C(kReg, n + "_folder_as_file", run({n, "d.csv"})).given(folder("d.csv")).fails({"d.csv"}));
    v.push_back(
        C(kReg, n + "_empty_file", run({n, "e.csv"})).given(file("e.csv", "")).fails({"e.csv"}));
    // Sample rates.
    v.push_back(C(kReg, n + "_fs_missing", run({n, "mono.csv"})).fails({"mono.csv"}));
    v.push_back(C(kReg, n + "_fs_zero", run({n, "mono.csv", "--fs", "0"})).fails({"--fs"}));
    v.push_back(C(kReg, n + "_fs_negative", run({n, "mono.csv", "--fs", "-1000"})).fails({"--fs"}));
    v.push_back(
        C(kReg, n + "_fs_contradicts", run({n, "tone.csv", "--fs", "500"})).fails({"--fs"}));
    // Too short, degenerate and non-finite signals.
    for (const char* s : {"one", "two", "three"}) {
      const std::string f = std::string(s) + ".csv";
      v.push_back(C(kReg, n + "_short_" + s, run({n, f, "--fs", "1000"})).either({f}, {a.out}));
    }
    v.push_back(C(kReg, n + "_zeros", run({n, "zeros.csv"})).either({"zeros.csv"}, {a.out}));
    v.push_back(C(kReg, n + "_constant", run({n, "const.csv"})).either({"const.csv"}, {a.out}));
    v.push_back(C(kReg, n + "_nan_sample", run({n, "nan.csv"})).fails({"nan.csv"}));
    v.push_back(C("d5", n + "_huge_samples", run({n, "huge.csv"})).either({"huge.csv"}, {a.out}));
    v.push_back(
        C(kReg, n + "_channel_absurd", run({n, "tone.csv", "--channel", "99"})).fails({"99"}));
    // The output must never replace the input.
    if (a.out != "o.png") {
      v.push_back(
          C("d11", n + "_output_is_input", {n, "tone.csv", "-o", "tone.csv"}).fails({"tone.csv"}));
    }
    v.push_back(
        C(kReg, n + "_output_folder_missing", cat({n, "tone.csv"}, a.sink("nodir/" + a.out)))
            .fails({"nodir"}));
    // dominant: "steps with nothing in --band have freq_hz = nan" (its documentation).
    if (n == "dominant") {
      for (std::size_t i = first; i < v.size(); ++i) v[i].nan_ok = true;
    }
    // The input and output checks all commands share, once under the sanitizers; the short,
    // degenerate and huge signals reach each command's own code and always run.
    static const std::set<std::string> shared = {
        "ok_npy_fs",  "missing_file",   "folder_as_file",  "empty_file",
        "fs_missing", "fs_zero",        "fs_negative",     "fs_contradicts",
        "nan_sample", "channel_absurd", "output_is_input", "output_folder_missing"};
    if (n != "stft" && n != "emd") {
      for (std::size_t i = first; i < v.size(); ++i) {
        v[i].shared_path = shared.count(v[i].name.substr(n.size() + 1)) != 0;
      }
    }
  }
  v.push_back(C(kReg, "stft_inf_sample", {"stft", "inf.csv", "-o", "o.csv"}).fails({"inf.csv"}));
  v.push_back(C(kReg, "emd_channel_zero", {"emd", "tone.csv", "--channel", "0", "-o", "o.csv"})
                  .fails({"--channel", "channel 0"}));
  v.push_back(C(kReg, "psd_channel_name", {"psd", "tone.csv", "--channel", "nosuch", "-o", "o.csv"})
                  .fails({"nosuch"}));
  v.push_back(
      C(kReg, "stft_fs_nan", {"stft", "mono.csv", "--fs", "nan", "-o", "o.csv"}).fails({"--fs"}));
  v.push_back(
      C(kReg, "hht_fs_inf", {"hht", "mono.csv", "--fs", "inf", "-o", "o.csv"}).fails({"--fs"}));
}

void add_info_cases(std::vector<Case>& v) {
  v.push_back(C(kReg, "info_ok_wav", {"info", "runup.wav"}).check(stdout_has("8000 Hz")));
  v.push_back(C(kReg, "info_ok_json", {"info", "--json", "tone.csv"}).json());
  v.push_back(C(kReg, "info_missing_file", {"info", "nope.wav"}).fails({"nope.wav"}));
  v.push_back(C(kReg, "info_folder", {"info", "d.wav"}).given(folder("d.wav")).fails({"d.wav"}));
  v.push_back(
      C(kReg, "info_empty_file", {"info", "e.wav"}).given(file("e.wav", "")).fails({"e.wav"}));
  v.push_back(C(kReg, "info_unknown_format", {"info", "notes.xyz"})
                  .given(file("notes.xyz", "just some text\n"))
                  .fails({"notes.xyz"}));
  v.push_back(C(kReg, "info_truncated_wav", {"info", "t.wav"})
                  .given(file("t.wav", wav16(1, 8000, 1000, 64000)))
                  .fails({"t.wav"}));
  v.push_back(C(kReg, "info_wav_header_only", {"info", "t.wav"})
                  .given(file("t.wav", wav16(1, 8000, 0, 0).substr(0, 30)))
                  .fails({"t.wav"}));
  v.push_back(C(kReg, "info_ragged_csv", {"info", "r.csv"})
                  .given(file("r.csv", "time_s,x\n0,1\n0.001,2,7\n0.002,3\n"))
                  .fails({"r.csv"}));
  v.push_back(C(kReg, "info_non_numeric", {"info", "n.csv"})
                  .given(file("n.csv", "time_s,x\n0,1\n0.001,abc\n0.002,3\n"))
                  .fails({"n.csv"}));
  v.push_back(C(kReg, "info_header_only_csv", {"info", "h.csv"})
                  .given(file("h.csv", "time_s,x\n"))
                  .fails({"h.csv"}));
  v.push_back(C(kReg, "info_binary_csv", {"info", "b.csv"})
                  .given(file("b.csv", bytes_of("\x7f"
                                                "ELF\x02\x01\x01\0\0\0\xff\xfe")))
                  .fails({"b.csv"}));
  v.push_back(C(kReg, "info_one_row_time_csv", {"info", "r1.csv"})
                  .given(file("r1.csv", "time_s,x\n0,1\n"))
                  .fails({"r1.csv"}));
  v.push_back(C(kReg, "info_nan_counted", {"info", "nan.csv"}));
  v.push_back(C(kReg, "info_crlf_csv", {"info", "crlf.csv"})
                  .given(file("crlf.csv", "time_s,x\r\n0,1\r\n0.001,2\r\n0.002,3\r\n0.003,1\r\n"))
                  .check(stdout_has("1000 Hz")));
  v.push_back(C(kReg, "info_csv_with_bom", {"info", "bom.csv"})
                  .given(file("bom.csv", "\xef\xbb\xbftime_s,x\n0,1\n0.001,2\n0.002,3\n"))
                  .check(stdout_has("1000 Hz")));
  v.push_back(C(kReg, "info_semicolon_csv", {"info", "semi.csv"})
                  .given(file("semi.csv", "time_s;x\n0;1\n0.001;2\n0.002;3\n"))
                  .check(stdout_has("1000 Hz")));
  v.push_back(C(kReg, "info_time_decreasing", {"info", "dec.csv"})
                  .given(file("dec.csv", "time_s,x\n0.003,1\n0.002,2\n0.001,3\n0,1\n"))
                  .fails({"dec.csv"}));
  v.push_back(C(kReg, "info_time_repeated", {"info", "dup.csv"})
                  .given(file("dup.csv", "time_s,x\n0,1\n0,2\n0,3\n"))
                  .fails({"dup.csv"}));
  v.push_back(C(kReg, "info_wav_rate_zero", {"info", "r0.wav"})
                  .given(file("r0.wav", wav16(1, 0, 200, 200)))
                  .fails({"r0.wav"}));
  v.push_back(C(kReg, "info_wav_no_channels", {"info", "c0.wav"})
                  .given(file("c0.wav", wav16(0, 8000, 200, 200)))
                  .fails({"c0.wav"}));
  v.push_back(C(kReg, "info_fs_zero", {"info", "mono.csv", "--fs", "0"}).fails({"--fs"}));
  v.push_back(C(kReg, "info_fs_negative", {"info", "mono.npy", "--fs", "-8000"}).fails({"--fs"}));
  v.push_back(C(kReg, "info_fs_missing_npy", {"info", "mono.npy"}).fails({"mono.npy"}));
  v.push_back(C(kReg, "info_npy_wrong_dtype", {"info", "i.npy", "--fs", "1000"})
                  .given(file("i.npy", npy("(2,)", {0, 0}, "<U4")))
                  .fails({"i.npy"}));
  v.push_back(C(kReg, "info_npy_bad_magic", {"info", "m.npy", "--fs", "1000"})
                  .given(file("m.npy", "NUMPY but not really\n"))
                  .fails({"m.npy"}));
  v.push_back(C(kReg, "info_npy_truncated", {"info", "t.npy", "--fs", "1000"})
                  .given(file("t.npy", npy("(1000,)", std::vector<double>(10, 1.0))))
                  .fails({"t.npy"}));
  v.push_back(C("d6", "info_npy_huge_shape", {"info", "s.npy", "--fs", "1000"})
                  .given(file("s.npy", npy("(1000000000000,)", std::vector<double>(4, 1.0))))
                  .fails({"s.npy"})
                  .within(3)
                  .big());
  // d4: the time axis of NPY files and of CSV files in epoch seconds.
  v.push_back(C("d4", "info_npy_fs_contradicts_time", {"info", "trace.npy", "--fs", "5000"})
                  .fails({"--fs"}));
  v.push_back(C("d4", "info_npy_time_nonuniform", {"info", "nu.npy"})
                  .given(file("nu.npy", npy("(1000, 2)", two_columns(1000,
                                                                     [](std::size_t i) {
                                                                       const double t =
                                                                           static_cast<double>(i) /
                                                                           1000.0;
                                                                       return t * t;
                                                                     }))))
                  .given(file("nu.npy.json", "{\"columns\": [\"time_s\", \"x\"]}\n"))
                  .fails({"nu.npy"}));
  v.push_back(C("d4", "info_csv_epoch_time", {"info", "epoch.csv"})
                  .given(file("epoch.csv",
                              time_csv(
                                  1000, [](std::size_t i) { return tone_at(i); }, 1000.0, 1.7e9)))
                  .check(stdout_has("1000 Hz")));
  v.push_back(C("d4", "info_npy_epoch_time", {"info", "epoch.npy"})
                  .given(file("epoch.npy",
                              npy("(1000, 2)", two_columns(1000,
                                                           [](std::size_t i) {
                                                             return 1.7e9 +
                                                                    static_cast<double>(i) / 1000.0;
                                                           }))))
                  .given(file("epoch.npy.json", "{\"columns\": [\"time_s\", \"x\"]}\n"))
                  .check(stdout_has("1000 Hz")));
  // d5: huge samples.
  v.push_back(C("d5", "info_huge_samples", {"info", "huge.csv"}).either({"huge.csv"}, {}));
  v.push_back(C("d5", "info_json_huge_samples", {"info", "--json", "huge.csv"})
                  .either({"huge.csv"}, {})
                  .json());
  // d6: things that are not files, or never end.
  v.push_back(C("d6", "info_fifo_nobody_writes", {"info", "f.csv"})
                  .given(fifo("f.csv"))
                  .fails({"f.csv"})
                  .within(3));
  v.push_back(C("d6", "info_symlink_to_urandom", {"info", "r.csv"})
                  .given(symlink("/dev/urandom", "r.csv"))
                  .fails({"r.csv"})
                  .within(3)
                  .big());
  v.push_back(C("d6", "emd_fifo_nobody_writes", {"emd", "f.csv", "-o", "o.csv"})
                  .given(fifo("f.csv"))
                  .fails({"f.csv"})
                  .within(3));
  v.push_back(C("d6", "stft_symlink_to_urandom", {"stft", "r.csv", "-o", "o.csv"})
                  .given(symlink("/dev/urandom", "r.csv"))
                  .fails({"r.csv"})
                  .within(3)
                  .big());
  v.push_back(C("d9", "info_dev_zero", {"info", "/dev/zero"}).fails({"/dev/zero"}).within(3).big());
  v.push_back(C("d6", "info_wav_1024_channels", {"info", "wide.wav"})
                  .given(file("wide.wav", wav16(1024, 8000, 8192, 8192)))
                  .either({"wide.wav"}, {})
                  .within(3)
                  .rss(200));
  v.push_back(C("d6", "stft_wav_1024_channels", {"stft", "wide.wav", "-o", "o.csv"})
                  .given(file("wide.wav", wav16(1024, 8000, 8192, 8192)))
                  .either({"wide.wav"}, {"o.csv"})
                  .within(3)
                  .rss(200));
  // d10: what the error line echoes.
  v.push_back(C("d10", "info_name_with_escapes", {"info", "a\x1b[31mred\rb.csv"}).fails({"red"}));
  v.push_back(C("d10", "info_cell_with_escapes", {"info", "esc.csv"})
                  .given(file("esc.csv", "time_s,x\n0,1\n0.001,\x1b]0;pwned\x07\n0.002,3\n"))
                  .fails({"esc.csv"}));
  v.push_back(C("d10", "info_cell_with_nul", {"info", "nul.csv"})
                  .given(file("nul.csv", bytes_of("time_s,x\n0,1\n0.001,a\0b\n0.002,3\n")))
                  .fails({"nul.csv"}));
  v.push_back(C("d10", "info_header_with_escapes", {"info", "hdr.csv", "--json"})
                  .given(file("hdr.csv", "time_s,\x1b[2Jx\n0,1\n0.001,2\n0.002,3\n")));
  v.push_back(C("d10", "info_header_with_escapes_table", {"info", "hdr.csv"})
                  .given(file("hdr.csv", "time_s,\x1b[2Jx\n0,1\n0.001,2\n0.002,3\n")));
  v.push_back(C("d10", "emd_channel_with_escapes",
                {"emd", "tone.csv", "--channel", "\x1b[2Jzz", "-o", "o.csv"})
                  .fails({"zz"}));
  v.push_back(
      C("d10", "stft_window_with_cr", {"stft", "tone.csv", "--window", "hann\rX", "-o", "o.csv"})
          .fails({"--window", "hann"}));
}

void add_shell_cases(std::vector<Case>& v) {
  v.push_back(C("d8", "shell_no_command", {}).fails({"command"}));
  v.push_back(C("d8", "shell_unknown_command", {"frobnicate"}).fails({"frobnicate"}));
  v.push_back(C("d8", "shell_unknown_option", {"info", "--frobnicate", "tone.csv"})
                  .fails({"--frobnicate"}));
  v.push_back(C("d8", "shell_missing_positional", {"stft", "-o", "o.csv"}).fails({"IN"}));
  v.push_back(C("d8", "shell_missing_required_option", {"psd", "tone.csv"}).fails({"--output"}));
  v.push_back(C("d8", "shell_not_a_number", {"stft", "tone.csv", "--frame", "abc", "-o", "o.csv"})
                  .fails({"--frame"}));
  v.push_back(
      C("d8", "shell_number_overflow", {"stft", "tone.csv", "--frame", "1e400", "-o", "o.csv"})
          .fails({"--frame"}));
  v.push_back(
      C("d8", "shell_range_error_digits", {"emd", "tone.csv", "--noise", "-1e308", "-o", "o.csv"})
          .fails({"--noise"}));
  v.push_back(C("d8", "shell_int_range_error", {"hht", "tone.csv", "--bins", "0", "-o", "o.csv"})
                  .fails({"--bins"}));
  v.push_back(C("d8", "shell_member_error", {"psd", "tone.csv", "--average", "mode", "-o", "o.csv"})
                  .fails({"--average"}));
  v.push_back(C("d8", "shell_option_without_value", {"stft", "tone.csv", "-o"}).fails({"-o"}));
  v.push_back(C(kReg, "shell_help", {"stft", "--help"}).check(stdout_has("--frame")));
  // d7: unsigned options accept negative values.
  v.push_back(C("d7", "emd_seed_negative", {"emd", "tone.csv", "--seed", "-1", "-o", "o.csv"})
                  .fails({"--seed"}));
  v.push_back(
      C("d7", "hht_decimate_negative", {"hht", "tone.csv", "--decimate", "-1", "-o", "o.csv"})
          .fails({"--decimate"}));
  v.push_back(
      C("d7", "frf_points_negative", {"frf", "--points", "-1", "-o", "f.csv"}).fails({"--points"}));
  v.push_back(C("d7", "stft_frame_negative", {"stft", "tone.csv", "--frame", "-256", "-o", "o.csv"})
                  .fails({"--frame"}));
  v.push_back(
      C("d7", "psd_segment_negative", {"psd", "tone.csv", "--segment", "-128", "-o", "o.csv"})
          .fails({"--segment"}));
  v.push_back(
      C("d7", "emd_max_imfs_negative", {"emd", "tone.csv", "--max-imfs", "-3", "-o", "o.csv"})
          .fails({"--max-imfs"}));
  v.push_back(C("d7", "emd_threads_negative", {"emd", "tone.csv", "--threads", "-2", "-o", "o.csv"})
                  .fails({"--threads"}));
  v.push_back(C("d7", "campbell_points_negative", {"campbell", "--points", "-5", "-o", "c.csv"})
                  .fails({"--points"}));
  v.push_back(C("d7", "dominant_max_jump_negative",
                {"dominant", "tone.csv", "--max-jump", "-1", "-o", "o.csv"})
                  .fails({"--max-jump"})
                  .nan_allowed());
  v.push_back(
      C("d7", "bench_emd_sizes_negative", {"bench", "emd", "--sizes", "-1000"}).fails({"--sizes"}));
}

void add_stft_psd_peaks_cases(std::vector<Case>& v) {
  v.push_back(
      C(kReg, "stft_ok_npy", {"stft", "runup.wav", "-o", "s.npy"}).writes({"s.npy", "s.npy.json"}));
  v.push_back(C(kReg, "stft_ok_png_svg", {"stft", "runup.wav", "--png", "s.png", "--svg", "s.svg"})
                  .writes({"s.png", "s.svg"}));
  v.push_back(C(kReg, "stft_db_of_zeros", {"stft", "zeros.csv", "--db", "-o", "o.csv"})
                  .either({"zeros.csv"}, {"o.csv"}));
  v.push_back(C(kReg, "stft_hop_zero", {"stft", "tone.csv", "--hop", "0", "-o", "o.csv"})
                  .either({"--hop"}, {"o.csv"}));
  v.push_back(C(kReg, "stft_overlap_not_below_frame",
                {"stft", "tone.csv", "--frame", "128", "--overlap", "128", "-o", "o.csv"})
                  .fails({"--overlap"}));
  v.push_back(
      C(kReg, "stft_nfft_below_frame",
        {"stft", "tone.csv", "--frame", "128", "--hop", "32", "--nfft", "64", "-o", "o.csv"})
          .fails({"--nfft"}));
  v.push_back(
      C(kReg, "stft_window_unknown", {"stft", "tone.csv", "--window", "frob", "-o", "o.csv"})
          .fails({"frob"}));
  v.push_back(C("d6", "stft_frame_longer_than_signal",
                {"stft", "tone.csv", "--frame", "4096", "-o", "o.csv"})
                  .fails({"--frame", "tone.csv"}));
  v.push_back(C("d6", "plot_png_above_largest_side",
                {"stft", "tone.csv", "--png", "o.png", "--width", "8193"})
                  .fails({"--width"}));
  v.push_back(C(kReg, "stft_kaiser_beta_nan",
                {"stft", "tone.csv", "--window", "kaiser", "--beta", "nan", "-o", "o.csv"})
                  .fails({"--beta"}));
  v.push_back(C(kReg, "stft_fmin_above_fmax",
                {"stft", "tone.csv", "--fmin", "400", "--fmax", "100", "-o", "o.csv"})
                  .fails({"--fmin", "--fmax"}));
  v.push_back(C(kReg, "stft_nothing_to_write", {"stft", "tone.csv"}).fails({"-o"}));
  v.push_back(
      C(kReg, "stft_unknown_output_type", {"stft", "tone.csv", "-o", "o.xyz"}).fails({"o.xyz"}));
  v.push_back(C(kReg, "stft_rpm_column_missing",
                {"stft", "tone.csv", "--rpm-column", "rpm", "--png", "o.png"})
                  .fails({"rpm"}));
  v.push_back(C("d6", "stft_frame_1e8", {"stft", "tone.csv", "--frame", "100000000", "-o", "o.csv"})
                  .fails({"--frame"})
                  .within(3)
                  .big());
  v.push_back(C("d6", "stft_nfft_1e9", {"stft", "tone.csv", "--nfft", "1000000000", "-o", "o.csv"})
                  .fails({"--nfft"})
                  .within(3)
                  .big());
  v.push_back(C("d6", "stft_png_16384_square",
                {"stft", "tone.csv", "--png", "o.png", "--width", "16384", "--height", "16384"})
                  .either({"--width", "--height"}, {"o.png"})
                  .rss(4096)
                  .big());
  v.push_back(
      C("d12", "stft_output_name_254", {"stft", "tone.csv", "-o", repeat('q', 250) + ".csv"})
          .writes({repeat('q', 250) + ".csv"}));
  v.push_back(
      C("d12", "stft_output_name_255", {"stft", "tone.csv", "-o", repeat('q', 251) + ".csv"})
          .writes({repeat('q', 251) + ".csv"}));
  v.push_back(C(kReg, "stft_output_name_256", {"stft", "tone.csv", "-o", repeat('q', 252) + ".csv"})
                  .fails({"qqqqqqqq"}));
  v.push_back(
      C("d9", "stft_svg_unwritable", {"stft", "tone.csv", "--svg", repeat('v', 252) + ".svg"})
          .fails({"vvvvvvvv"}));
  v.push_back(C("d2", "stft_npy_side_file_is_folder", {"stft", "runup.wav", "-o", "out.npy"})
                  .given(folder("out.npy.json"))
                  .fails({"out.npy"}));
  v.push_back(C("d2", "stft_png_unwritable_after_csv",
                {"stft", "tone.csv", "-o", "o.csv", "--png", repeat('p', 252) + ".png"})
                  .fails({"pppppppp"}));
  v.push_back(C("d2", "stft_wisdom_unwritable",
                {"stft", "tone.csv", "-o", "o.csv", "--wisdom", repeat('w', 256)})
                  .fails({"wwwwwwww"}));
  v.push_back(C("d11", "stft_output_hard_link_to_input", {"stft", "tone.csv", "-o", "t2.csv"})
                  .given(hardlink("tone.csv", "t2.csv"))
                  .fails({"t2.csv", "tone.csv"}));
  v.push_back(C("d11", "stft_output_symlink_to_input", {"stft", "tone.csv", "-o", "l.csv"})
                  .given(symlink("tone.csv", "l.csv"))
                  .fails({"l.csv", "tone.csv"}));
  v.push_back(C("d11", "stft_output_same_file_other_spelling",
                {"stft", "tone.csv", "-o", "./sub/../tone.csv"})
                  .given(folder("sub"))
                  .fails({"tone.csv"}));
  v.push_back(
      C("d11", "stft_output_symlink_written_through", {"stft", "tone.csv", "-o", "link.csv"})
          .given(file("real.csv", "old contents\n"))
          .given(symlink("real.csv", "link.csv"))
          .writes({"link.csv", "real.csv"})
          .check([](const fs::path& d, const h::Outcome& r) {
            return r.code != 0 || h::read_all(d / "real.csv").rfind("# sift", 0) == 0
                       ? std::string()
                       : std::string("real.csv (the link's target) was not written");
          }));
  v.push_back(C("d11", "stft_output_fifo", {"stft", "tone.csv", "-o", "pipe.csv"})
                  .given(fifo("pipe.csv"))
                  .either({"pipe.csv"}, {"pipe.csv"})
                  .within(5));
  v.back().limits.drain = "pipe.csv";
  v.push_back(C(kReg, "stft_overwrites_old_output", {"stft", "tone.csv", "-o", "old.csv"})
                  .given(file("old.csv", "yesterday's result\n"))
                  .writes({"old.csv"}));
  // psd
  v.push_back(C(kReg, "psd_ok_json", {"psd", "runup.wav", "-o", "p.json"}).writes({"p.json"}));
  v.push_back(C(kReg, "psd_db_of_zeros", {"psd", "zeros.csv", "--db", "-o", "o.csv"})
                  .either({"zeros.csv"}, {"o.csv"}));
  v.push_back(C(kReg, "psd_segment_zero", {"psd", "tone.csv", "--segment", "0", "-o", "o.csv"})
                  .fails({"--segment"}));
  v.push_back(
      C("d6", "psd_segment_1e8", {"psd", "tone.csv", "--segment", "100000000", "-o", "o.csv"})
          .fails({"--segment"})
          .within(3)
          .big());
  v.push_back(C(kReg, "psd_nfft_below_segment",
                {"psd", "tone.csv", "--segment", "128", "--nfft", "64", "-o", "o.csv"})
                  .fails({"--nfft"}));
  v.push_back(C(kReg, "psd_band_reversed", {"psd", "tone.csv", "--band", "300:100", "-o", "o.csv"})
                  .fails({"--band"}));
  v.push_back(C(kReg, "psd_band_garbage", {"psd", "tone.csv", "--band", "abc", "-o", "o.csv"})
                  .fails({"--band"}));
  // peaks
  v.push_back(C(kReg, "peaks_ok_ridge", {"peaks", "runup.wav", "--method", "ridge", "-o", "p.npy"})
                  .writes({"p.npy", "?p.npy.json"}));
  v.push_back(C(kReg, "peaks_frame_zero", {"peaks", "tone.csv", "--frame", "0", "-o", "o.csv"})
                  .fails({"--frame"}));
  v.push_back(
      C("d6", "peaks_nfft_1e9", {"peaks", "tone.csv", "--nfft", "1000000000", "-o", "o.csv"})
          .fails({"--nfft"})
          .within(3)
          .big());
  v.push_back(
      C(kReg, "peaks_band_outside", {"peaks", "tone.csv", "--band", "600:900", "-o", "o.csv"})
          .fails({"--band"}));
}

void add_emd_family_cases(std::vector<Case>& v) {
  v.push_back(
      C(kReg, "emd_ok_npy_summary", {"emd", "runup.wav", "-o", "i.npy", "--summary", "s.json"})
          .writes({"i.npy", "?i.npy.json", "s.json"}));
  v.push_back(C(kReg, "emd_ok_wav", {"emd", "tone.csv", "-o", "i.wav"}).writes({"i.wav"}));
  v.push_back(C(kReg, "emd_ok_eemd",
                {"emd", "tone.csv", "--method", "eemd", "--ensemble", "4", "-o", "i.csv"})
                  .writes({"i.csv"}));
  v.push_back(C(kReg, "emd_method_unknown", {"emd", "tone.csv", "--method", "frob", "-o", "o.csv"})
                  .fails({"frob"}));
  v.push_back(C(kReg, "emd_preset_unknown", {"emd", "tone.csv", "--preset", "frob", "-o", "o.csv"})
                  .fails({"frob"}));
  v.push_back(C(kReg, "emd_stop_garbage", {"emd", "tone.csv", "--stop", "frob:1", "-o", "o.csv"})
                  .fails({"--stop", "frob"}));
  v.push_back(C(kReg, "emd_stop_rilling_reversed",
                {"emd", "tone.csv", "--stop", "rilling:0.5,0.05,0.05", "-o", "o.csv"})
                  .fails({"--stop", "THETA2"}));
  v.push_back(C(kReg, "emd_stop_sd_negative", {"emd", "tone.csv", "--stop", "sd:-1", "-o", "o.csv"})
                  .fails({"--stop", "sd"}));
  v.push_back(C(kReg, "emd_spline_unknown", {"emd", "tone.csv", "--spline", "frob", "-o", "o.csv"})
                  .fails({"frob"}));
  v.push_back(
      C(kReg, "emd_boundary_unknown", {"emd", "tone.csv", "--boundary", "frob", "-o", "o.csv"})
          .fails({"frob"}));
  v.push_back(C(kReg, "emd_mask_garbage", {"emd", "tone.csv", "--mask", "1,x", "-o", "o.csv"})
                  .fails({"--mask"}));
  v.push_back(C(kReg, "emd_noise_nan",
                {"emd", "tone.csv", "--method", "eemd", "--noise", "nan", "-o", "o.csv"})
                  .fails({"--noise"}));
  v.push_back(C(kReg, "emd_rpm_file_missing",
                {"emd", "tone.csv", "--mask", "orders:2", "--rpm-column", "rpm", "--rpm-file",
                 "nope.csv", "-o", "o.csv"})
                  .fails({"nope.csv"}));
  v.push_back(
      C("d6", "emd_stop_fixed_1e8", {"emd", "tone.csv", "--stop", "fixed:100000000", "-o", "o.csv"})
          .either({"--stop"}, {"o.csv"}));
  v.push_back(C("d6", "emd_ensemble_1e9",
                {"emd", "tone.csv", "--method", "eemd", "--ensemble", "1000000000", "-o", "o.csv"})
                  .either({"--ensemble"}, {"o.csv"})
                  .big());
  v.push_back(C("d6", "emd_threads_1e5",
                {"emd", "tone.csv", "--method", "eemd", "--ensemble", "2", "--threads", "100000",
                 "-o", "o.csv"})
                  .either({"--threads"}, {"o.csv"}));
  v.push_back(
      C("d9", "emd_allow_nonfinite_nan", {"emd", "nan.csv", "--allow-nonfinite", "-o", "o.csv"})
          .fails({"--allow-nonfinite", "nan.csv"}));
  v.push_back(
      C("d9", "hht_allow_nonfinite_nan", {"hht", "nan.csv", "--allow-nonfinite", "-o", "o.csv"})
          .either({"--allow-nonfinite", "nan.csv"}, {"o.csv"})
          .nan_allowed());
  v.push_back(
      C("d9", "stft_allow_nonfinite_nan", {"stft", "nan.csv", "--allow-nonfinite", "-o", "o.csv"})
          .either({"--allow-nonfinite", "nan.csv"}, {"o.csv"})
          .nan_allowed());
  v.push_back(C("d2", "emd_png_unwritable_after_csv",
                {"emd", "tone.csv", "-o", "o.csv", "--png", repeat('p', 252) + ".png"})
                  .fails({"pppppppp"}));
  v.push_back(C("d2", "emd_summary_unwritable_after_csv",
                {"emd", "tone.csv", "-o", "o.csv", "--summary", repeat('s', 251) + ".json"})
                  .fails({"ssssssss"}));
  v.push_back(
      C("d11", "emd_summary_is_input", {"emd", "tone.csv", "-o", "o.csv", "--summary", "tone.csv"})
          .fails({"tone.csv"}));
  v.push_back(
      C("d11", "emd_two_outputs_one_file", {"emd", "tone.csv", "-o", "o.csv", "--summary", "o.csv"})
          .fails({"o.csv"}));
  // hht
  v.push_back(C(kReg, "hht_ok_png", {"hht", "runup.wav", "-o", "h.npy", "--png", "h.png"})
                  .writes({"h.npy", "?h.npy.json", "h.png"}));
  v.push_back(C("d6", "hht_bins_1e5", {"hht", "runup.wav", "--bins", "100000", "-o", "o.npy"})
                  .either({"--bins"}, {"o.npy", "?o.npy.json"})
                  .rss(4096)
                  .big());
  v.push_back(C(kReg, "hht_fmin_above_fmax",
                {"hht", "tone.csv", "--fmin", "400", "--fmax", "100", "-o", "o.csv"})
                  .fails({"--fmin", "--fmax"}));
  v.push_back(C(kReg, "hht_log_fmin_zero", {"hht", "tone.csv", "--log", "-o", "o.csv"})
                  .fails({"--fmin", "--log"}));
  v.push_back(C(kReg, "hht_if_unknown", {"hht", "tone.csv", "--if", "frob", "-o", "o.csv"})
                  .fails({"frob"}));
  v.push_back(C(kReg, "hht_value_unknown", {"hht", "tone.csv", "--value", "frob", "-o", "o.csv"})
                  .fails({"frob"}));
  v.push_back(
      C("d6", "hht_decimate_1e8", {"hht", "tone.csv", "--decimate", "100000000", "-o", "o.csv"})
          .either({"--decimate"}, {"o.csv"}));
  v.push_back(
      C(kReg, "hht_manifest_missing", {"hht", "tone.csv", "--rpm-from-manifest", "-o", "o.csv"})
          .fails({"manifest"}));
  v.push_back(C("d12", "hht_manifest_of_another_trace",
                {"hht", "tone.csv", "--rpm-from-manifest", "-o", "o.csv"})
                  .given(file("tone.csv.manifest.json",
                              "{\"trace\": \"other.csv\", \"format\": \"csv\", \"rows\": 201, "
                              "\"sample_rate\": 10000.0, \"duration_s\": 0.02, \"t_start_s\": 0.0, "
                              "\"time_column\": \"time_s\", \"channels\": [\"time_s\", \"rpm\"], "
                              "\"rpm_track\": {\"mode\": \"constant\", \"rpm\": 1500.0}}\n"))
                  .fails({"manifest"}));
  v.push_back(C("d2", "hht_png_unwritable_after_csv",
                {"hht", "tone.csv", "-o", "o.csv", "--png", repeat('p', 252) + ".png"})
                  .fails({"pppppppp"}));
  // marginal
  v.push_back(C(kReg, "marginal_ok_stdout", {"marginal", "tone.csv"}));
  v.push_back(C(kReg, "marginal_ok_energy_band",
                {"marginal", "tone.csv", "--energy", "e.csv", "--band", "40:60", "-o", "m.csv"})
                  .writes({"e.csv", "m.csv"}));
  v.push_back(
      C(kReg, "marginal_peaks_zero", {"marginal", "tone.csv", "--peaks", "0"}).fails({"--peaks"}));
  v.push_back(C(kReg, "marginal_peaks_1e5", {"marginal", "tone.csv", "--peaks", "100000"})
                  .fails({"--peaks"}));
  v.push_back(C(kReg, "marginal_band_garbage",
                {"marginal", "tone.csv", "--energy", "e.csv", "--band", "x:y"})
                  .fails({"--band"}));
  v.push_back(C("d2", "marginal_energy_unwritable_after_output",
                {"marginal", "tone.csv", "-o", "m.csv", "--energy", repeat('e', 252) + ".csv"})
                  .fails({"eeeeeeee"}));
  // dominant
  v.push_back(C(kReg, "dominant_ok_stft_tracks",
                {"dominant", "runup.wav", "--method", "stft", "--tracks", "2", "-o", "d.csv"})
                  .writes({"d.csv"})
                  .nan_allowed());
  v.push_back(C(kReg, "dominant_method_unknown",
                {"dominant", "tone.csv", "--method", "frob", "-o", "o.csv"})
                  .fails({"frob"}));
  v.push_back(
      C(kReg, "dominant_tracks_zero", {"dominant", "tone.csv", "--tracks", "0", "-o", "o.csv"})
          .fails({"--tracks"}));
  v.push_back(
      C(kReg, "dominant_tracks_1001", {"dominant", "tone.csv", "--tracks", "1001", "-o", "o.csv"})
          .fails({"--tracks"}));
  v.push_back(C(kReg, "dominant_band_reversed",
                {"dominant", "tone.csv", "--band", "300:100", "-o", "o.csv"})
                  .fails({"--band"}));
  v.push_back(C(kReg, "dominant_orders_without_rpm",
                {"dominant", "tone.csv", "--orders", "2,4", "-o", "o.csv"})
                  .fails({"--orders", "--rpm-column"}));
  v.push_back(C("d6", "dominant_stft_frame_16M",
                {"dominant", "tone.csv", "--method", "stft", "--frame", "16777216", "-o", "o.csv"})
                  .fails({"--frame"})
                  .within(3)
                  .big());
  v.push_back(C("d2", "dominant_png_unwritable_after_csv",
                {"dominant", "tone.csv", "-o", "o.csv", "--png", repeat('p', 252) + ".png"})
                  .fails({"pppppppp"}));
  // compare
  v.push_back(
      C(kReg, "compare_ok_svg", {"compare", "runup.wav", "--svg", "c.svg"}).writes({"c.svg"}));
  v.push_back(
      C(kReg, "compare_nothing_to_write", {"compare", "tone.csv"}).fails({"--png", "--svg"}));
  v.push_back(
      C("d6", "compare_frame_16M", {"compare", "tone.csv", "--frame", "16777216", "--png", "o.png"})
          .fails({"--frame"})
          .within(3)
          .big());
  v.push_back(C("d2", "compare_svg_unwritable_after_png",
                {"compare", "tone.csv", "--frame", "128", "--png", "o.png", "--svg",
                 repeat('v', 252) + ".svg"})
                  .fails({"vvvvvvvv"}));
}

void add_plot_cases(std::vector<Case>& v) {
  v.push_back(C(kReg, "plot_ok_track", {"plot", "track.csv", "--png", "p.png"}).writes({"p.png"}));
  v.push_back(
      C(kReg, "plot_missing_file", {"plot", "nope.csv", "--png", "p.png"}).fails({"nope.csv"}));
  v.push_back(C(kReg, "plot_nothing_to_write", {"plot", "track.csv"}).fails({"--png", "--svg"}));
  v.push_back(C(kReg, "plot_header_only", {"plot", "h.csv", "--png", "p.png"})
                  .given(file("h.csv", "time_s,freq_hz,amplitude\n"))
                  .fails({"h.csv"}));
  v.push_back(C("d12", "plot_empty_npy", {"plot", "e.npy", "--png", "p.png"})
                  .given(file("e.npy", npy("(0,)", {})))
                  .fails({"e.npy"}));
  v.push_back(C("d12", "plot_all_nan", {"plot", "n.csv", "--png", "p.png"})
                  .given(file("n.csv", "time_s,x\n0,nan\n1,nan\n2,nan\n"))
                  .fails({"n.csv"}));
  v.push_back(
      C(kReg, "plot_xlim_reversed", {"plot", "track.csv", "--png", "p.png", "--xlim", "5:1"})
          .fails({"--xlim"}));
  v.push_back(C(kReg, "plot_ylim_garbage", {"plot", "track.csv", "--png", "p.png", "--ylim", "a:b"})
                  .fails({"--ylim"}));
  v.push_back(
      C(kReg, "plot_kind_unknown", {"plot", "track.csv", "--png", "p.png", "--kind", "frob"})
          .fails({"frob"}));
  v.push_back(
      C(kReg, "plot_scale_unknown", {"plot", "track.csv", "--png", "p.png", "--scale", "frob"})
          .fails({"frob"}));
  v.push_back(C(kReg, "plot_output_folder_missing", {"plot", "track.csv", "--png", "nodir/p.png"})
                  .fails({"nodir"}));
  v.push_back(C("d6", "plot_png_16384_square",
                {"plot", "track.csv", "--png", "p.png", "--width", "16384", "--height", "16384"})
                  .either({"--width", "--height"}, {"p.png"})
                  .rss(4096)
                  .big());
  v.push_back(C("d10", "plot_title_with_escapes",
                {"plot", "track.csv", "--svg", "p.svg", "--title", "a\x1b[2Jb"})
                  .writes({"p.svg"})
                  .check([](const fs::path& d, const h::Outcome& r) {
                    return r.code != 0 || h::read_all(d / "p.svg").find('\x1b') == std::string::npos
                               ? std::string()
                               : std::string("p.svg holds the raw ESC byte of the title");
                  }));
}

const std::string kDegenerate = "{\"inertias\": {\"J1\": 1e-300}}\n";

void add_model_cases(std::vector<Case>& v) {
  // modes
  v.push_back(C(kReg, "modes_ok", {"modes"}));
  v.push_back(C(kReg, "modes_ok_json_gear", {"modes", "--json", "--gear", "3"}).json());
  v.push_back(C(kReg, "modes_gear_7", {"modes", "--gear", "7"}).fails({"--gear", "7"}));
  v.push_back(C(kReg, "modes_gear_garbage", {"modes", "--gear", "x"}).fails({"--gear"}));
  v.push_back(
      C(kReg, "modes_config_missing", {"modes", "--config", "nope.json"}).fails({"nope.json"}));
  v.push_back(C(kReg, "modes_config_folder", {"modes", "--config", "cfg"})
                  .given(folder("cfg"))
                  .fails({"cfg"}));
  v.push_back(C("d9", "modes_config_not_json", {"modes", "--config", "c.json"})
                  .given(file("c.json", "{\"inertias\": "))
                  .fails({"c.json"}));
  v.push_back(C(kReg, "modes_config_empty", {"modes", "--config", "c.json"})
                  .given(file("c.json", ""))
                  .fails({"c.json"}));
  v.push_back(C("d9", "modes_config_number_overflow", {"modes", "--config", "c.json"})
                  .given(file("c.json", "{\"inertias\": {\"J1\": 1e999}}\n"))
                  .fails({"c.json"}));
  v.push_back(C(kReg, "modes_config_wrong_type", {"modes", "--config", "c.json"})
                  .given(file("c.json", "{\"inertias\": \"heavy\"}\n"))
                  .fails({"c.json", "inertias"}));
  v.push_back(C(kReg, "modes_config_negative_inertia", {"modes", "--config", "c.json"})
                  .given(file("c.json", "{\"inertias\": {\"J1\": -0.3}}\n"))
                  .fails({"J1"}));
  v.push_back(C("d12", "modes_config_degenerate_inertia", {"modes", "--config", "c.json"})
                  .given(file("c.json", kDegenerate))
                  .fails({"J1"}));
  v.push_back(C("d10", "modes_config_key_with_escapes", {"modes", "--config", "c.json"})
                  .given(file("c.json", "{\"inertias\": {\"J\\u001b[31m1\": 0.3}}\n"))
                  .fails({"c.json"}));
  v.push_back(C("d6", "modes_config_symlink_to_urandom", {"modes", "--config", "c.json"})
                  .given(symlink("/dev/urandom", "c.json"))
                  .fails({"c.json"})
                  .within(3)
                  .big());
  v.push_back(C("d6", "modes_config_fifo", {"modes", "--config", "c.json"})
                  .given(fifo("c.json"))
                  .fails({"c.json"})
                  .within(3));
  v.push_back(
      C(kReg, "modes_absorber_unknown_node", {"modes", "--absorber", "J99"}).fails({"J99"}));
  // frf
  v.push_back(C(kReg, "frf_ok_csv", {"frf", "-o", "f.csv"}).writes({"f.csv"}));
  v.push_back(
      C(kReg, "frf_ok_json_log", {"frf", "--log", "--quantity", "acceleration", "-o", "f.json"})
          .writes({"f.json"}));
  v.push_back(
      C(kReg, "frf_points_zero", {"frf", "--points", "0", "-o", "f.csv"}).fails({"--points"}));
  v.push_back(C("d6", "frf_points_4e9", {"frf", "--points", "4000000000", "-o", "f.csv"})
                  .fails({"--points"})
                  .within(3)
                  .big());
  v.push_back(
      C(kReg, "frf_fmin_above_fmax", {"frf", "--fmin", "100", "--fmax", "10", "-o", "f.csv"})
          .fails({"--fmin", "--fmax"}));
  v.push_back(
      C(kReg, "frf_input_unknown_node", {"frf", "--input", "J99", "-o", "f.csv"}).fails({"J99"}));
  v.push_back(C(kReg, "frf_output_unknown_node", {"frf", "--output", "J2-J99", "-o", "f.csv"})
                  .fails({"J99"}));
  v.push_back(C(kReg, "frf_gear_9", {"frf", "--gear", "9", "-o", "f.csv"}).fails({"--gear", "9"}));
  v.push_back(C(kReg, "frf_unknown_output_type", {"frf", "-o", "f.xyz"}).fails({"f.xyz"}));
  v.push_back(C(kReg, "frf_output_folder_missing", {"frf", "-o", "nodir/f.csv"}).fails({"nodir"}));
  v.push_back(
      C("d12", "frf_config_degenerate_inertia", {"frf", "--config", "c.json", "-o", "f.csv"})
          .given(file("c.json", kDegenerate))
          .fails({"J1"}));
  // campbell
  v.push_back(C(kReg, "campbell_ok_csv_png", {"campbell", "-o", "c.csv", "--png", "c.png"})
                  .writes({"c.csv", "c.png"}));
  v.push_back(C(kReg, "campbell_ok_json", {"campbell", "--gear", "2", "--json"}).json());
  v.push_back(C("d6", "campbell_points_4e9", {"campbell", "--points", "4000000000", "-o", "c.csv"})
                  .fails({"--points"})
                  .within(3)
                  .big());
  v.push_back(C(kReg, "campbell_points_one", {"campbell", "--points", "1", "-o", "c.csv"})
                  .fails({"--points"}));
  v.push_back(C(kReg, "campbell_rpm_reversed", {"campbell", "--rpm", "4500:1500", "-o", "c.csv"})
                  .fails({"--rpm"}));
  v.push_back(C(kReg, "campbell_rpm_garbage", {"campbell", "--rpm", "fast", "-o", "c.csv"})
                  .fails({"--rpm"}));
  v.push_back(C(kReg, "campbell_output_folder_missing", {"campbell", "-o", "nodir/c.csv"})
                  .fails({"nodir"}));
  v.push_back(
      C(kReg, "campbell_gear_zero", {"campbell", "--gear", "0", "-o", "c.csv"}).fails({"--gear"}));
  v.push_back(C("d2", "campbell_png_unwritable_after_csv",
                {"campbell", "-o", "c.csv", "--png", repeat('p', 252) + ".png"})
                  .fails({"pppppppp"}));
  // sensitivity
  v.push_back(C(kReg, "sensitivity_ok_csv", {"sensitivity", "--gear", "all", "-o", "s.csv"})
                  .writes({"s.csv"}));
  v.push_back(C(kReg, "sensitivity_ok_json_stdout", {"sensitivity", "--json"}).json());
  v.push_back(C(kReg, "sensitivity_gear_zero", {"sensitivity", "--gear", "0"}).fails({"--gear"}));
  v.push_back(C(kReg, "sensitivity_output_folder_missing", {"sensitivity", "-o", "nodir/s.csv"})
                  .fails({"nodir"}));
  v.push_back(
      C(kReg, "sensitivity_unknown_output_type", {"sensitivity", "-o", "s.xyz"}).fails({"s.xyz"}));
  v.push_back(C("d12", "sensitivity_config_degenerate_inertia",
                {"sensitivity", "--config", "c.json", "-o", "s.csv"})
                  .given(file("c.json", kDegenerate))
                  .fails({"J1"}));
}

void add_simulate_cases(std::vector<Case>& v) {
  const std::vector<std::string> quick = {"--duration", "0.2", "--fs", "1000"};
  const auto steady = [&](const std::vector<std::string>& extra) {
    return cat(cat({"simulate", "steady"}, quick), extra);
  };
  v.push_back(C(kReg, "simulate_ok_steady_csv", steady({"-o", "t.csv"}))
                  .writes({"t.csv", "t.csv.manifest.json"}));
  v.push_back(C(kReg, "simulate_ok_shift_wav", {"simulate", "shift", "--fs", "2000", "-o", "t.wav"})
                  .writes({"t.wav", "t.wav.manifest.json"}));
  v.push_back(C(kReg, "simulate_ok_sweep_npy",
                {"simulate", "sweep", "--duration", "0.5", "--fs", "1000", "--channels",
                 "time_s,rpm,omega_J1", "-o", "t.npy"})
                  .writes({"t.npy", "?t.npy.json", "t.npy.manifest.json"}));
  v.push_back(C("d8", "simulate_no_scenario", {"simulate", "-o", "t.csv"})
                  .fails({"sweep", "scenario", "command"}));
  v.push_back(
      C("d8", "simulate_gear_zero", steady({"--gear", "0", "-o", "t.csv"})).fails({"--gear"}));
  v.push_back(
      C(kReg, "simulate_gear_9", steady({"--gear", "9", "-o", "t.csv"})).fails({"--gear", "9"}));
  v.push_back(C(kReg, "simulate_shift_same_gear",
                {"simulate", "shift", "--from", "2", "--to", "2", "-o", "t.csv"})
                  .fails({"--to", "--from"}));
  v.push_back(C(kReg, "simulate_shift_same_clutch",
                {"simulate", "shift", "--from", "2", "--to", "4", "-o", "t.csv"})
                  .fails({"--to", "--from"}));
  v.push_back(C(kReg, "simulate_sequence_same_clutch",
                {"simulate", "sequence", "--gears", "1,3", "-o", "t.csv"})
                  .fails({"--gears"}));
  v.push_back(
      C(kReg, "simulate_rpm_negative", steady({"--rpm", "-1000", "-o", "t.csv"})).fails({"--rpm"}));
  v.push_back(
      C(kReg, "simulate_rpm_garbage", steady({"--rpm", "fast", "-o", "t.csv"})).fails({"--rpm"}));
  v.push_back(C("d6", "simulate_rpm_absurd", steady({"--rpm", "1e12", "-o", "t.csv"}))
                  .fails({"--rpm", "1e12"}));
  v.push_back(C("d6", "campbell_rpm_absurd", {"campbell", "--rpm", "1500:1e9", "-o", "c.csv"})
                  .fails({"--rpm"}));
  v.push_back(C(kReg, "simulate_channels_unknown", steady({"--channels", "frob", "-o", "t.csv"}))
                  .fails({"frob"}));
  v.push_back(
      C(kReg, "simulate_rtol_negative", steady({"--rtol", "-1", "-o", "t.csv"})).fails({"--rtol"}));
  v.push_back(
      C(kReg, "simulate_atol_nan", steady({"--atol", "nan", "-o", "t.csv"})).fails({"--atol"}));
  v.push_back(
      C(kReg, "simulate_output_folder_missing", steady({"-o", "nodir/t.csv"})).fails({"nodir"}));
  v.push_back(C(kReg, "simulate_unknown_output_type", steady({"-o", "t.xyz"})).fails({"t.xyz"}));
  v.push_back(C("d6", "simulate_duration_1e9",
                {"simulate", "steady", "--duration", "1000000000", "-o", "t.npy"})
                  .fails({"--duration"})
                  .within(3)
                  .big());
  v.push_back(C("d6", "simulate_fs_1e12",
                {"simulate", "steady", "--duration", "1", "--fs", "1e12", "-o", "t.npy"})
                  .fails({"--fs"})
                  .within(3)
                  .big());
  v.push_back(C("d2", "simulate_manifest_is_folder", steady({"-o", "t.csv"}))
                  .given(folder("t.csv.manifest.json"))
                  .fails({"t.csv"}));
  v.push_back(C("d2", "simulate_png_unwritable_after_trace",
                steady({"-o", "t.csv", "--png", repeat('p', 252) + ".png"}))
                  .fails({"pppppppp"}));
  v.push_back(
      C("d12", "simulate_config_degenerate_inertia", steady({"--config", "c.json", "-o", "t.csv"}))
          .given(file("c.json", kDegenerate))
          .fails({"J1"}));
  v.push_back(C("d11", "simulate_output_is_config", steady({"--config", "c.csv", "-o", "c.csv"}))
                  .given(file("c.csv", "{}\n"))
                  .fails({"c.csv"}));
}

void add_bench_study_cases(std::vector<Case>& v) {
  v.push_back(C("d12", "bench_emd_json_stdout",
                {"bench", "emd", "--sizes", "1000", "--min-time", "0.01", "--json", "-"})
                  .json());
  v.push_back(C(kReg, "bench_stft_ok_json_file",
                {"bench", "stft", "--frames", "256", "--length", "4096", "--min-time", "0.01",
                 "--json", "b.json"})
                  .writes({"b.json"}));
  v.push_back(C(kReg, "bench_sim_ok", {"bench", "sim", "--duration", "0.1", "--fs", "1000"}));
  v.push_back(C(kReg, "bench_hht_ok", {"bench", "hht", "--sizes", "4096", "--min-time", "0.01"}));
  v.push_back(C("d8", "bench_no_subcommand", {"bench"}).fails({"stft", "command"}));
  v.push_back(
      C(kReg, "bench_stft_frame_zero", {"bench", "stft", "--frames", "0", "--length", "4096"})
          .fails({"--frames"}));
  v.push_back(C("d6", "bench_stft_length_1e12", {"bench", "stft", "--length", "1000000000000"})
                  .fails({"--length"})
                  .within(3)
                  .big());
  v.push_back(C("d6", "bench_sim_duration_1e9", {"bench", "sim", "--duration", "1000000000"})
                  .fails({"--duration"})
                  .within(3)
                  .big());
  v.push_back(C(kReg, "bench_emd_sizes_zero", {"bench", "emd", "--sizes", "0"}).fails({"--sizes"}));
  v.push_back(C(kReg, "bench_json_folder_missing",
                {"bench", "stft", "--frames", "256", "--length", "4096", "--min-time", "0.01",
                 "--json", "nodir/b.json"})
                  .fails({"nodir"}));
  // study (the modes stage only: a fraction of a second). Its table2_modes.csv gives the rigid
  // modes' undefined damping ratio as nan (null in summary.json).
  const std::vector<std::string> modes = {"--only", "modes"};
  const std::size_t first = v.size();
  v.push_back(C(kReg, "study_ok_new_folder", cat({"study", "out"}, modes)).writes({"out/"}));
  v.push_back(C("d3", "study_trailing_slash", cat({"study", "out/"}, modes)).writes({"out/"}));
  v.push_back(C("d3", "study_existing_empty_folder", cat({"study", "out"}, modes))
                  .given(folder("out"))
                  .writes({"out/"}));
  v.push_back(C("d3", "study_existing_empty_folder_trailing_slash", cat({"study", "out/"}, modes))
                  .given(folder("out"))
                  .writes({"out/"}));
  Case dot = C("d3", "study_dot_in_empty_folder", cat({"study", "."}, modes)).writes({"*"});
  dot.bare = true;
  v.push_back(dot);
  v.push_back(C(kReg, "study_existing_nonempty_folder", cat({"study", "out"}, modes))
                  .given(folder("out"))
                  .given(file("out/keep.txt", "mine\n"))
                  .fails({"out"})
                  .within(3));
  v.push_back(
      C(kReg, "study_outdir_is_file", cat({"study", "tone.csv"}, modes)).fails({"tone.csv"}));
  v.push_back(C(kReg, "study_only_unknown", {"study", "out", "--only", "frob"}).fails({"frob"}));
  v.push_back(C(kReg, "study_parent_missing", cat({"study", "nodir/out"}, modes)).fails({"nodir"}));
  v.push_back(C("d7", "study_seed_negative", cat({"study", "out", "--seed", "-1"}, modes))
                  .fails({"--seed"}));
  for (std::size_t i = first; i < v.size(); ++i) v[i].nan_ok = true;
}

void add_signal_cases(std::vector<Case>& v) {
  // d1: SIGTERM while a temporary exists leaves nothing behind (143 or killed by SIGTERM); if the
  // run finished before a temporary showed up, its outputs are complete.
  Case study = C("d1", "sigterm_study_leaves_nothing", {"study", "out", "--only", "modes"});
  study.codes = {128 + SIGTERM, 0};
  study.outputs = {"out/"};
  study.limits.interrupt_signal = SIGTERM;
  study.limits.interrupt_after = 0.3;
  study.nan_ok = true;
  v.push_back(study);
  Case stft = C("d1", "sigterm_stft_leaves_nothing",
                {"stft", "runup.wav", "--frame", "256", "--hop", "2", "-o", "big.csv"});
  stft.codes = {128 + SIGTERM, 0};
  stft.outputs = {"big.csv"};
  stft.limits.interrupt_signal = SIGTERM;
  v.push_back(stft);
  // d11, gated: as root these would replace /dev/null on a build that renames over its outputs.
  Case bench = C("d11", "devnull_bench_json",
                 {"bench", "stft", "--frames", "256", "--length", "4096", "--min-time", "0.01",
                  "--json", "/dev/null"});
  bench.codes = {0, 2};
  bench.names = {"/dev/null"};
  bench.gate = "SIFT_HOSTILE_DEVNULL";
  bench.extra = devnull_intact();
  v.push_back(bench);
  Case png = C("d11", "devnull_stft_png", {"stft", "tone.csv", "--png", "/dev/null"});
  png.codes = {0, 2};
  png.names = {"/dev/null"};
  png.gate = "SIFT_HOSTILE_DEVNULL";
  png.extra = devnull_intact();
  v.push_back(png);
}

const std::vector<Case>& all_cases() {
  static const std::vector<Case> v = [] {
    std::vector<Case> c;
    add_shell_cases(c);
    add_info_cases(c);
    add_analysis_cases(c);
    add_stft_psd_peaks_cases(c);
    add_emd_family_cases(c);
    add_plot_cases(c);
    add_model_cases(c);
    add_simulate_cases(c);
    add_bench_study_cases(c);
    add_signal_cases(c);
    return c;
  }();
  return v;
}

// ---- Checks ---------------------------------------------------------------------------------

bool env_is_1(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr && std::string(v) == "1";
}

std::string quote_args(const std::vector<std::string>& args) {
  std::string s = "sift";
  for (const auto& a : args) s += " " + h::escaped(a, 80);
  return s;
}

/// Raw text of a library or of CLI11 that must not reach the user.
const std::vector<std::string>& raw_library_text() {
  static const std::vector<std::string> v = {"::",           "[json.exception", "filesystem error",
                                             "surface",      "Run with --help", "max_size",
                                             "basic_string", "what()",          "terminate called"};
  return v;
}

void check_error_line(const Case& c, const std::string& err, std::vector<std::string>& bad) {
  const auto newlines = std::count(err.begin(), err.end(), '\n');
  if (err.empty()) {
    bad.emplace_back("stderr is empty: no message");
    return;
  }
  if (newlines != 1 || err.back() != '\n') {
    bad.push_back("stderr holds " + std::to_string(newlines) + " lines, want exactly one");
  }
  if (err.rfind("sift: ", 0) != 0) bad.emplace_back("the message does not start with 'sift: '");
  for (std::size_t i = 0; i + 1 < err.size(); ++i) {
    const auto ch = static_cast<unsigned char>(err[i]);
    if ((ch < 0x20 && ch != '\n') || ch == 0x7f) {
      char b[64];
      std::snprintf(b, sizeof b, "control byte 0x%02x at offset %zu of stderr", ch, i);
      bad.emplace_back(b);
      break;
    }
  }
  if (!c.names.empty() && std::none_of(c.names.begin(), c.names.end(), [&](const auto& n) {
        return err.find(n) != std::string::npos;
      })) {
    std::string want;
    for (const auto& n : c.names) want += (want.empty() ? "'" : " or '") + h::escaped(n, 30) + "'";
    bad.push_back("the message does not name " + want);
  }
  for (const auto& raw : raw_library_text()) {
    if (err.find(raw) != std::string::npos) bad.push_back("raw library text '" + raw + "'");
  }
  std::size_t digits = 0;
  for (const char ch : err) {
    digits = (ch >= '0' && ch <= '9') ? digits + 1 : 0;
    if (digits == 25) bad.emplace_back("a number of 25 digits or more");
  }
}

void check_stdout(const Case& c, const h::Outcome& r, std::vector<std::string>& bad) {
  for (std::size_t i = 0; i < r.out.size(); ++i) {
    const auto ch = static_cast<unsigned char>(r.out[i]);
    if ((ch < 0x20 && ch != '\n' && ch != '\t') || ch == 0x7f) {
      bad.push_back("control byte in stdout at offset " + std::to_string(i));
      break;
    }
  }
  // Non-finite numbers as C++ and fmt print them, as words of their own: not "info", not the
  // JSON key "nan" or the file name nan.csv.
  const std::string& o = r.out;
  const auto part_of_word = [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) != 0 || ch == '_' || ch == '"' ||
           ch == '\'' || ch == '.';
  };
  for (const std::string word : {"inf", "nan"}) {
    if (c.nan_ok && word == "nan") continue;
    for (auto at = o.find(word); at != std::string::npos; at = o.find(word, at + 1)) {
      const bool before = at > 0 && part_of_word(o[at - 1]);
      const bool after = at + 3 < o.size() && part_of_word(o[at + 3]);
      if (!before && !after) {
        bad.push_back("stdout holds a non-finite number: '..." +
                      h::escaped(o.substr(at >= 20 ? at - 20 : 0, 40), 40) + "...'");
        break;
      }
    }
  }
  if (c.json_stdout && r.code == 0) {
    const std::string p = h::json_problem(r.out, c.nan_ok);
    if (!p.empty()) bad.push_back("stdout: " + p);
  }
}

bool is_output(const Case& c, const std::string& rel) {
  for (std::string o : c.outputs) {
    if (!o.empty() && o[0] == '?') o.erase(0, 1);
    if (o == "*" || rel == o) return true;
    if (!o.empty() && o.back() == '/' && (rel == o.substr(0, o.size() - 1) || rel.rfind(o, 0) == 0))
      return true;
  }
  return false;
}

void check_folder(const Case& c, const h::Outcome& r, const h::Snapshot& before,
                  const h::Snapshot& after, const fs::path& dir, std::vector<std::string>& bad) {
  const bool finished = r.code == 0;
  for (const auto& [rel, e] : before) {
    const auto it = after.find(rel);
    if (it == after.end()) {
      bad.push_back(rel + " was removed");
      continue;
    }
    const h::Entry& a = it->second;
    if (a.type != e.type) {
      bad.push_back(rel + " was " + h::type_name(e.type) + ", now " + h::type_name(a.type));
      continue;
    }
    if (finished && is_output(c, rel)) continue;
    if (e.type == 'f' &&
        (a.size != e.size || a.hash != e.hash || a.mtime_ns != e.mtime_ns || a.inode != e.inode)) {
      bad.push_back(rel + " was changed or replaced");
    }
    if (e.type == 'l' && a.link != e.link) bad.push_back(rel + " now points elsewhere");
  }
  // What a run killed by the timeout left is the kill's doing (nothing cleans up after SIGKILL).
  if (r.timed_out) return;
  for (const auto& [rel, a] : after) {
    if (before.count(rel) != 0) continue;
    const std::string leaf = fs::path(rel).filename().string();
    const bool named = std::find(c.outputs.begin(), c.outputs.end(), rel) != c.outputs.end();
    if (!leaf.empty() && leaf[0] == '.' && !named) {
      bad.push_back("hidden leftover " + h::escaped(rel, 80));
    } else if (!finished || !is_output(c, rel)) {
      bad.push_back(std::string(finished ? "unexpected new " : "left behind by a failed run: ") +
                    h::type_name(a.type) + " " + h::escaped(rel, 80));
    }
  }
  if (!finished) return;
  for (const auto& o : c.outputs) {
    if (o.empty() || o[0] == '?' || o == "*") continue;
    const std::string rel = o.back() == '/' ? o.substr(0, o.size() - 1) : o;
    if (after.count(rel) == 0) bad.push_back("output " + h::escaped(rel, 80) + " was not written");
  }
  for (const auto& [rel, a] : after) {
    if (a.type != 'f') continue;
    const auto b = before.find(rel);
    if (b != before.end() && b->second.hash == a.hash && b->second.size == a.size) continue;
    const std::string p = h::output_problem(dir / rel, c.nan_ok);
    if (!p.empty()) bad.push_back(h::escaped(rel, 80) + ": " + p);
  }
}

std::vector<std::string> check_outcome(const Case& c, const h::Outcome& r,
                                       const h::Snapshot& before, const h::Snapshot& after,
                                       const fs::path& dir) {
  std::vector<std::string> bad;
  const double budget = c.limits.wall_seconds * (h::kSanitized ? h::kSanitizerSlowdown : 1.0);
  if (r.timed_out) {
    bad.push_back("did not finish within " + num(budget) + " s (killed)");
  } else {
    if (std::find(c.codes.begin(), c.codes.end(), r.code) == c.codes.end()) {
      std::string want;
      for (const int code : c.codes) want += (want.empty() ? "" : " or ") + std::to_string(code);
      bad.push_back("exit code " + std::to_string(r.code) +
                    (r.signal != 0 ? " (signal " + std::to_string(r.signal) + ")" : "") +
                    ", want " + want);
    }
    if (r.code != 0 && c.limits.interrupt_signal == 0) check_error_line(c, r.err, bad);
  }
  if (r.code == 0) {
    for (const char ch : r.err) {
      const auto u = static_cast<unsigned char>(ch);
      if ((u < 0x20 && u != '\n') || u == 0x7f) {
        bad.emplace_back("control byte on stderr of a finished run");
        break;
      }
    }
  }
  check_stdout(c, r, bad);
  check_folder(c, r, before, after, dir, bad);
  if (!h::kSanitized && r.max_rss_kb > c.max_rss_mb * 1024) {
    bad.push_back("peak memory " + std::to_string(r.max_rss_kb / 1024) + " MB, bound " +
                  std::to_string(c.max_rss_mb) + " MB");
  }
  if (c.extra) {
    const std::string p = c.extra(dir, r);
    if (!p.empty()) bad.push_back(p);
  }
  return bad;
}

// ---- The tests ------------------------------------------------------------------------------

// What gtest prints for a parameter (instead of its bytes).
void PrintTo(const Case& c, std::ostream* os) { *os << c.klass; }

class Hostile : public testing::TestWithParam<Case> {};

TEST_P(Hostile, Case) {
  const Case& c = GetParam();
  const auto known = known_failing().find(c.name);
  if (known != known_failing().end() && !env_is_1("SIFT_HOSTILE_ALL")) {
    GTEST_SKIP() << "known to fail on this build (issue #15): " << known->second
                 << "; run with SIFT_HOSTILE_ALL=1";
  }
  if (!c.gate.empty() && !env_is_1(c.gate.c_str())) {
    GTEST_SKIP() << "runs only with " << c.gate << "=1";
  }
  if (c.heavy && h::kSanitized) GTEST_SKIP() << "needs RLIMIT_AS, not available under ASan";
  if (c.shared_path && h::kSanitized) {
    GTEST_SKIP() << "the same reader path as stft/emd, run once under the sanitizers";
  }
  sift::test::TempDir root;
  const fs::path dir = root.path() / "case";
  const fs::path io = root.path() / "io";
  fs::create_directory(dir);
  fs::create_directory(io);
  if (!c.bare) {
    for (const auto& [name, bytes] : standard_inputs()) write_file(dir / name, bytes);
  }
  for (const auto& s : c.setups) s(dir);
  const h::Snapshot before = h::snapshot(dir);
  const h::Outcome r = h::run_limited(SIFT_EXE, c.args, dir, io, c.limits);
  const h::Snapshot after = h::snapshot(dir);
  const auto bad = check_outcome(c, r, before, after, dir);
  if (env_is_1("SIFT_HOSTILE_VERBOSE")) {
    std::printf("[ hostile  ] %s: exit %d, %.2f s, %ld MB: %s\n", c.name.c_str(), r.code, r.seconds,
                r.max_rss_kb / 1024, h::escaped(r.err, 300).c_str());
  }
  if (!bad.empty()) {
    std::string msg = quote_args(c.args) + "\n  exit " + std::to_string(r.code) + " after " +
                      num(std::round(r.seconds * 100) / 100) + " s, peak " +
                      std::to_string(r.max_rss_kb / 1024) +
                      " MB\n  stderr: " + h::escaped(r.err, 400) + "\n";
    if (!r.out.empty()) msg += "  stdout: " + h::escaped(r.out, 200) + "\n";
    for (const auto& b : bad) msg += "  - " + b + "\n";
    ADD_FAILURE() << msg;
  }
}

// Under the sanitizers the cases skipped there are not even instantiated: each ctest test starts
// an instrumented cli_tests, half a second of CPU for nothing.
std::vector<Case> instantiated_cases() {
  std::vector<Case> v;
  for (const auto& c : all_cases()) {
    const bool known = known_failing().count(c.name) != 0 && !env_is_1("SIFT_HOSTILE_ALL");
    if (!h::kSanitized || !(c.heavy || c.shared_path || known || !c.gate.empty())) v.push_back(c);
  }
  return v;
}

INSTANTIATE_TEST_SUITE_P(Issue15, Hostile, testing::ValuesIn(instantiated_cases()),
                         [](const testing::TestParamInfo<Case>& p) { return p.param.name; });

// The table itself: enough cases, unique names, every command, no stale known failure.
TEST(HostileTable, CoversEveryCommand) {
  const auto& cases = all_cases();
  EXPECT_GE(cases.size(), 100U);
  std::set<std::string> names;
  std::map<std::string, int> per_command;
  for (const auto& c : cases) {
    EXPECT_TRUE(names.insert(c.name).second) << "duplicate case " << c.name;
    per_command[c.args.empty() ? "(none)" : c.args[0]]++;
  }
  for (const char* cmd :
       {"info", "emd", "hht", "dominant", "marginal", "compare", "stft", "psd", "peaks", "plot",
        "modes", "frf", "campbell", "sensitivity", "simulate", "study", "bench"}) {
    EXPECT_GT(per_command[cmd], 0) << "no case for sift " << cmd;
  }
  for (const auto& [name, why] : known_failing()) {
    EXPECT_EQ(names.count(name), 1U) << "known_failing() names no case: " << name;
  }
  // Cases and known failures per command and per class, on stdout (ctest -V shows them).
  std::map<std::string, std::pair<int, int>> command, klass;
  for (const auto& c : cases) {
    const int known = known_failing().count(c.name) != 0 ? 1 : 0;
    const std::string cmd = c.name.rfind("shell_", 0) == 0 ? "(shell)" : c.args[0];
    command[cmd].first++;
    command[cmd].second += known;
    klass[c.klass].first++;
    klass[c.klass].second += known;
  }
  const auto sanitizer_skips = std::count_if(cases.begin(), cases.end(), [](const Case& c) {
    return (c.heavy || c.shared_path) && known_failing().count(c.name) == 0;
  });
  std::printf("%zu cases, %zu known to fail, %td more skipped under the sanitizers\n", cases.size(),
              known_failing().size(), sanitizer_skips);
  for (const auto* table : {&command, &klass}) {
    for (const auto& [key, n] : *table)
      std::printf("  %-12s %3d cases, %3d known to fail\n", key.c_str(), n.first, n.second);
  }
}

}  // namespace
