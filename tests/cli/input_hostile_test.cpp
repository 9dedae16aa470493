// SPDX-License-Identifier: GPL-2.0-or-later
// Hostile inputs on the reading side (issue #15): sample rates that contradict the file, time
// columns in epoch seconds, samples whose squares overflow, devices / FIFOs / sockets given as
// files, headers that claim more than the file holds, JSON the library cannot represent,
// physically absurd configurations and bytes that would drive the user's terminal. Each is
// refused with one line "sift: PATH: problem; fix", exit code 2, or read correctly.
#include <fcntl.h>
#include <fmt/core.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sndfile.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "pipeline/errors.hpp"
#include "pipeline/powertrain_config.hpp"
#include "run_sift.hpp"
#include "sift/io/error.hpp"
#include "sift/io/json.hpp"
#include "sift/io/limits.hpp"
#include "sift/io/npy.hpp"
#include "sift/io/signal.hpp"
#include "sift/io/time_axis.hpp"

namespace {

using sift::test::run_sift;
using sift::test::RunResult;
using sift::test::TempDir;
using testing::HasSubstr;
using testing::Not;
using testing::StartsWith;
namespace fs = std::filesystem;

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

/// A C-order '<f8' NPY of `rows` x `cols` (row-major `data`); 1-D when cols == 0.
void write_npy(const std::string& path, std::size_t rows, std::size_t cols,
               const std::vector<double>& data) {
  std::string bytes = sift::io::npy_header(rows, cols == 0 ? 1 : cols, false, cols == 0);
  bytes.append(reinterpret_cast<const char*>(data.data()), data.size() * sizeof(double));
  write_text(path, bytes);
}

/// An NPY of (time_s, x) with the side file naming the columns; `t(k)` gives row k's time.
template <typename T>
void write_timed_npy(const std::string& path, std::size_t n, T&& t) {
  std::vector<double> data;
  for (std::size_t k = 0; k < n; ++k) {
    data.push_back(t(k));
    data.push_back(std::sin(0.05 * static_cast<double>(k)));
  }
  write_npy(path, n, 2, data);
  write_text(path + ".json", R"({"columns": ["time_s", "x"]})");
}

std::size_t lines_of(const std::string& s) {
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

/// The run was refused the way every input problem is: exit 2, one line "sift: ...".
void expect_refused(const RunResult& r, const std::string& what) {
  EXPECT_EQ(r.exit_code, 2) << what << "\n" << r.err;
  EXPECT_EQ(lines_of(r.err), 1U) << what << "\n" << r.err;
  EXPECT_THAT(r.err, StartsWith("sift: ")) << what;
  EXPECT_THAT(r.err, Not(HasSubstr("json.exception"))) << what;
  EXPECT_THAT(r.err, Not(HasSubstr("filesystem error"))) << what;
}

/// No byte of `s` but its final newline is a control byte (ESC, CR, NUL, ...).
bool no_control_bytes(const std::string& s) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if ((c < 0x20 && !(c == '\n' && i + 1 == s.size())) || c == 0x7F) return false;
  }
  return true;
}

template <typename F>
std::string io_error_of(F&& f) {
  try {
    f();
  } catch (const sift::io::Error& e) {
    return e.what();
  }
  return "(no error)";
}

/// Restores the memory limit when a test that lowered it ends.
struct MemoryLimitGuard {
  ~MemoryLimitGuard() { sift::io::set_memory_limit(sift::io::kDefaultMemoryLimit); }
};

// --- 1. sample rates and time columns -------------------------------------------------------

TEST(InputHostile, NpyFsMustAgreeWithTheTimeColumn) {
  TempDir d;
  const std::string in = d / "trace.npy";
  write_timed_npy(in, 1000, [](std::size_t k) { return static_cast<double>(k) * 1e-3; });
  auto r = run_sift({"info", in, "--fs", "5000"});
  expect_refused(r, "--fs 5000 on a 1 kHz time column");
  EXPECT_THAT(r.err, HasSubstr("trace.npy: --fs 5000 Hz disagrees with the time column's 1000 Hz"));
  r = run_sift({"info", in, "--fs", "1000"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("sample rate  1000 Hz"));
}

TEST(InputHostile, NpyNonUniformTimeColumnIsRefused) {
  TempDir d;
  const std::string in = d / "jitter.npy";
  write_timed_npy(in, 100, [](std::size_t k) {
    return static_cast<double>(k) * 1e-3 + (k >= 40 ? 2e-4 : 0.0);  // one step 1.2 ms
  });
  const auto r = run_sift({"info", in});
  expect_refused(r, "non-uniform NPY time column");
  EXPECT_THAT(r.err, HasSubstr("jitter.npy: row 40: time step"));
  EXPECT_THAT(r.err, HasSubstr("uniformly spaced"));
}

TEST(InputHostile, NpySideFileRateMustAgreeWithTheTimeColumn) {
  TempDir d;
  const std::string in = d / "t.npy";
  write_timed_npy(in, 100, [](std::size_t k) { return static_cast<double>(k) * 1e-3; });
  write_text(in + ".json", R"({"columns": ["time_s", "x"], "sample_rate": 500})");
  const auto r = run_sift({"info", in});
  expect_refused(r, "side file 500 Hz, time column 1000 Hz");
  EXPECT_THAT(r.err, HasSubstr("sample_rate 500 Hz disagrees with the time_s column's 1000 Hz"));
}

TEST(InputHostile, EpochSecondsTimeColumnsAreUniform) {
  TempDir d;
  const double t0 = 1.7e9;
  std::string csv = "time_s,x\n";
  for (int k = 0; k < 2000; ++k) {
    csv += fmt::format("{:.17g},{}\n", t0 + k * 1e-3, std::sin(0.01 * k));
  }
  write_text(d / "epoch.csv", csv);
  write_timed_npy(d / "epoch.npy", 2000,
                  [&](std::size_t k) { return t0 + static_cast<double>(k) * 1e-3; });
  for (const std::string& in : {d / "epoch.csv", d / "epoch.npy"}) {
    auto r = run_sift({"info", in});
    ASSERT_EQ(r.exit_code, 0) << in << ": " << r.err;
    EXPECT_THAT(r.out, HasSubstr("sample rate  1000 Hz")) << r.out;
    r = run_sift({"info", in, "--fs", "1000"});
    EXPECT_EQ(r.exit_code, 0) << in << ": " << r.err;
    r = run_sift({"info", in, "--fs", "1001"});
    expect_refused(r, "--fs 1001 on epoch times");
  }
}

TEST(InputHostile, TimeAxisToleranceCountsTheRoundingOfLargeTimes) {
  const auto row = [](std::size_t i) { return fmt::format("row {}", i); };
  // Epoch seconds at 1 kHz: each value carries ~1.2e-7 s of rounding, 1e-4 of a step.
  std::vector<double> t;
  for (int k = 0; k < 500; ++k) t.push_back(1.7e9 + k * 1e-3);
  const auto axis = sift::io::check_time_axis(t, "e.csv", "time_s", row);
  EXPECT_NEAR(axis.sample_rate, 1000.0, 1e-3);
  EXPECT_EQ(axis.start, 1.7e9);
  EXPECT_GT(axis.tolerance, 1e-7);
  // A real 1 % jitter is still caught (row 250 or 251: the two steps it changes).
  t[250] += 1e-5;
  EXPECT_THAT(io_error_of([&] { (void)sift::io::check_time_axis(t, "e.csv", "time_s", row); }),
              HasSubstr("e.csv: row 25"));
  // Times so large that their rounding approaches the step cannot give a rate.
  std::vector<double> coarse;
  for (int k = 0; k < 10; ++k) coarse.push_back(1e15 + k * 0.125);
  EXPECT_THAT(io_error_of([&] { (void)sift::io::check_time_axis(coarse, "c.csv", "t", row); }),
              HasSubstr("store times relative to the start"));
  // Small times keep the strict 1e-6 relative tolerance.
  EXPECT_NEAR(sift::io::time_step_tolerance(1e-3, 1.0), 1e-9, 1e-12);
}

TEST(InputHostile, CsvAndNpyShareTheTimeColumnMessage) {
  TempDir d;
  write_text(d / "j.csv", "t,x\n0,1\n0.001,2\n0.0025,3\n0.003,4\n");
  const auto r = run_sift({"info", d / "j.csv"});
  expect_refused(r, "non-uniform CSV");
  EXPECT_THAT(r.err, HasSubstr("j.csv: line 4: time step 0.0015 s differs from the mean step"));
}

// --- 2. samples whose squares overflow ------------------------------------------------------

TEST(InputHostile, HugeSamplesAreRefusedByEveryCommand) {
  TempDir d;
  std::string csv = "x\n";
  for (int k = 0; k < 400; ++k) csv += k == 37 ? "1e300\n" : fmt::format("{}\n", std::sin(0.1 * k));
  const std::string in = d / "huge.csv";
  write_text(in, csv);
  const std::vector<std::vector<std::string>> commands = {
      {"info", in, "--fs", "1000"},
      {"stft", in, "--fs", "1000", "-o", d / "s.csv"},
      {"psd", in, "--fs", "1000", "-o", d / "p.csv"},
      {"emd", in, "--fs", "1000", "-o", d / "e.csv"},
      {"hht", in, "--fs", "1000", "-o", d / "h.csv"},
      {"stft", in, "--fs", "1000", "--allow-nonfinite", "-o", d / "s.csv"}};
  for (const auto& args : commands) {
    const auto r = run_sift(args);
    expect_refused(r, args.front());
    EXPECT_THAT(r.err, HasSubstr("huge.csv: samples reach 1e+300 (first at sample 37, channel x); "
                                 "Sift accepts |x| <= 1e+100"))
        << r.err;
    EXPECT_THAT(r.err, HasSubstr("rescale the data"));
  }
  EXPECT_FALSE(fs::exists(d / "s.csv"));
}

TEST(InputHostile, SamplesUpToTheLimitGiveFiniteStatistics) {
  TempDir d;
  std::string csv = "x\n";
  for (int k = 0; k < 400; ++k) csv += fmt::format("{}\n", 1e100 * std::sin(0.1 * k + 0.5));
  write_text(d / "big.csv", csv);
  const auto r = run_sift({"info", d / "big.csv", "--fs", "1000"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, Not(HasSubstr("inf")));
  EXPECT_THAT(r.out, Not(HasSubstr("nan")));
}

TEST(InputHostile, CheckMagnitudeNamesTheFirstSampleAndLeavesNonFiniteAlone) {
  sift::io::Signal s;
  s.path = "w.wav";
  s.channel_names = {"ch1", "ch2"};
  s.channels = {{0.0, 1.0, NAN, INFINITY}, {0.0, -3e200, 2e150, 1.0}};
  EXPECT_THAT(io_error_of([&] { sift::io::check_magnitude(s); }),
              HasSubstr("w.wav: samples reach 3e+200 (first at sample 1, channel ch2)"));
  s.channels[1] = {0.0, -1e100, 1e100, 1.0};
  EXPECT_EQ(io_error_of([&] { sift::io::check_magnitude(s); }), "(no error)");
}

// --- 3. inputs that are not regular files ---------------------------------------------------

TEST(InputHostile, DevicesFifosAndSocketsAreRefusedWithoutReading) {
  TempDir d;
  const std::string link = d / "random.csv";
  fs::create_symlink("/dev/urandom", link);
  const std::string fifo = d / "pipe.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string sock = d / "s.wav";
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  ASSERT_LT(sock.size(), sizeof addr.sun_path);
  std::memcpy(addr.sun_path, sock.c_str(), sock.size() + 1);
  ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0);
  const std::pair<std::string, std::string> cases[] = {
      {"/dev/zero", "/dev/zero: is a character device, not a file; sift reads regular files"},
      {link, "random.csv: is a character device, not a file"},
      {fifo, "pipe.csv: is a FIFO (named pipe), not a file"},
      {sock, "s.wav: is a socket, not a file"}};
  const auto start = std::chrono::steady_clock::now();
  for (const auto& [path, message] : cases) {
    const auto r = run_sift({"info", path, "--fs", "100"});
    expect_refused(r, path);
    EXPECT_THAT(r.err, HasSubstr(message));
    EXPECT_THAT(r.err, HasSubstr("save the stream to a file first"));
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(60));
  ::close(fd);
}

TEST(InputHostile, BrokenLinksAndLoopsAreNamed) {
  TempDir d;
  fs::create_symlink(d / "nothing.csv", d / "dangling.csv");
  fs::create_symlink(d / "b.csv", d / "a.csv");
  fs::create_symlink(d / "a.csv", d / "b.csv");
  write_text(d / "file.csv", "1\n2\n");
  auto r = run_sift({"info", d / "dangling.csv", "--fs", "100"});
  expect_refused(r, "dangling link");
  EXPECT_THAT(r.err, HasSubstr("dangling.csv: no such file"));
  r = run_sift({"info", d / "a.csv", "--fs", "100"});
  expect_refused(r, "link loop");
  EXPECT_THAT(r.err, HasSubstr("a.csv: too many levels of symbolic links"));
  r = run_sift({"info", d / "file.csv/x.csv", "--fs", "100"});
  expect_refused(r, "file used as a folder");
  EXPECT_THAT(r.err, HasSubstr("no such file"));
}

TEST(InputHostile, ConfigAndSideFilesMustBeRegularToo) {
  TempDir d;
  auto r = run_sift({"modes", "--config", "/dev/zero"});
  expect_refused(r, "config /dev/zero");
  EXPECT_THAT(r.err, HasSubstr("/dev/zero: is a character device"));
  // A FIFO where the NPY side file would be: refused, not opened (opening would block).
  write_npy(d / "x.npy", 10, 0, std::vector<double>(10, 0.5));
  const std::string side = d / "x.npy.json";
  ASSERT_EQ(::mkfifo(side.c_str(), 0600), 0);
  r = run_sift({"info", d / "x.npy", "--fs", "100"});
  expect_refused(r, "FIFO side file");
  EXPECT_THAT(r.err, HasSubstr("x.npy.json: is a FIFO"));
}

// --- 4. memory: allocations bounded by the file and by the limit ----------------------------

TEST(InputHostile, ThousandChannelWavReadsInLittleMemory) {
  TempDir d;
  const std::string in = d / "wide.wav";
  SF_INFO info{};
  info.samplerate = 1000;
  info.channels = 1024;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* f = sf_open(in.c_str(), SFM_WRITE, &info);
  ASSERT_NE(f, nullptr) << sf_strerror(nullptr);
  std::vector<short> frames(4 * 1024, 100);
  ASSERT_EQ(sf_writef_short(f, frames.data(), 4), 4);
  sf_close(f);
  ASSERT_LT(fs::file_size(in), 9000U);
  const auto r = run_sift({"info", in});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("channels     1024"));
  // The peak resident size of one `sift info` of it, from wait4(): the reader used to
  // allocate (and zero) a 512 MiB block buffer for this 8 KiB file. (200 MB leaves room for
  // an AddressSanitizer build's own overhead.)
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1);
    ::dup2(devnull, 2);
    ::execl(SIFT_EXE, SIFT_EXE, "info", in.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  rusage ru{};
  ASSERT_EQ(::wait4(pid, &status, 0, &ru), pid);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_LT(ru.ru_maxrss, 200L * 1024) << "peak RSS " << ru.ru_maxrss << " kB";
}

TEST(InputHostile, ReadersCheckTheMemoryLimitBeforeAllocating) {
  TempDir d;
  const MemoryLimitGuard guard;
  std::string csv = "x\n";
  for (int k = 0; k < 2000; ++k) csv += "0.5\n";
  write_text(d / "m.csv", csv);
  write_npy(d / "m.npy", 2000, 0, std::vector<double>(2000, 0.5));
  SF_INFO info{};
  info.samplerate = 1000;
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* f = sf_open((d / "m.wav").c_str(), SFM_WRITE, &info);
  ASSERT_NE(f, nullptr);
  std::vector<short> x(2000, 7);
  ASSERT_EQ(sf_writef_short(f, x.data(), 2000), 2000);
  sf_close(f);
  sift::io::ReadOptions ro;
  ro.sample_rate = 1000.0;
  for (const char* name : {"m.csv", "m.npy", "m.wav"}) {
    sift::io::set_memory_limit(10000);  // 10 kB: less than 2000 decoded doubles
    EXPECT_THAT(io_error_of([&] { (void)sift::io::read_signal(d / name, ro); }),
                HasSubstr("more than the 10.0 kB memory limit (--max-memory)"))
        << name;
    sift::io::set_memory_limit(sift::io::kDefaultMemoryLimit);
    EXPECT_EQ(sift::io::read_signal(d / name, ro).frames(), 2000U) << name;
  }
}

TEST(InputHostile, NpyShapeBeyondTheFileIsRefusedBeforeAllocating) {
  TempDir d;
  std::string bytes = sift::io::npy_header(1000000000, 8, false);  // 64 GB claimed
  bytes.append(64, '\0');
  write_text(d / "big.npy", bytes);
  const auto r = run_sift({"info", d / "big.npy", "--fs", "100"});
  expect_refused(r, "NPY shape beyond the file");
  EXPECT_THAT(r.err, HasSubstr("truncated: shape needs 64000000000 bytes of data, 64 present"));
}

// --- 5. JSON errors: the file, the line and column, no library text -------------------------

TEST(InputHostile, ConfigNumberOutOfRangeNamesFileLineAndColumn) {
  TempDir d;
  const std::string c = d / "c.json";
  write_text(c, "{\n  \"inertias\": {\"J1\": 1e999}\n}\n");
  const auto r = run_sift({"modes", "--config", c});
  expect_refused(r, "1e999");
  EXPECT_THAT(r.err, HasSubstr("c.json: line 2, column 22: number 1e999 is out of range"));
}

TEST(InputHostile, ConfigSyntaxErrorsNameLineAndColumn) {
  TempDir d;
  const std::string c = d / "c.json";
  write_text(c, "{\n  \"inertias\": {\n    \"J1\": 0.4,\n  }\n}\n");
  auto r = run_sift({"modes", "--config", c});
  expect_refused(r, "trailing comma");
  EXPECT_THAT(r.err, HasSubstr("c.json: line 4, column 3: not valid JSON: "));
  write_text(c, "{\"inertias\": {\"J1\": 0.4}} trailing");
  r = run_sift({"modes", "--config", c});
  expect_refused(r, "trailing text");
  EXPECT_THAT(r.err, HasSubstr("c.json: line 1, column 29: not valid JSON"));
  write_text(c, "{\"inertias\": {\"J\xff\": 0.4}}");
  r = run_sift({"modes", "--config", c});
  expect_refused(r, "invalid UTF-8");
  EXPECT_TRUE(no_control_bytes(r.err));
  EXPECT_THAT(r.err, HasSubstr("c.json: line 1, column "));
  write_text(c, "{\"clutch\": {\"surfaces\": 18446744073709551615}}");
  r = run_sift({"modes", "--config", c});
  expect_refused(r, "huge integer");
  EXPECT_THAT(r.err, HasSubstr("clutch.surfaces: must be in 1..1000000, got 18446744073709551615"));
}

TEST(InputHostile, NpySideFileErrorsNameTheSideFile) {
  TempDir d;
  write_npy(d / "x.npy", 10, 0, std::vector<double>(10, 0.5));
  const std::pair<std::string, std::string> cases[] = {
      {"{\"sample_rate\": 1e999}", "x.npy.json: line 1, column 17: number 1e999 is out of range"},
      {"{\"sample_rate\": ", "x.npy.json: line 1, column 17: not valid JSON"},
      {"[1, 2]", "x.npy.json: expected a JSON object"},
      {"{\"columns\": [1]}", "x.npy.json: columns[0]: expected a string, got a number"},
      {"{\"sample_rate\": \"fast\"}", "x.npy.json: sample_rate: expected a positive number"},
      {"{\"sample_rate\": -5}",
       "x.npy.json: sample_rate: expected a positive number of Hz, got -5"}};
  for (const auto& [text, message] : cases) {
    write_text(d / "x.npy.json", text);
    const auto r = run_sift({"info", d / "x.npy"});
    expect_refused(r, text);
    EXPECT_THAT(r.err, HasSubstr(message)) << text;
  }
}

TEST(InputHostile, JsonPositionsAreOneBased) {
  EXPECT_EQ(sift::io::position_of("abc", 0).column, 1U);
  EXPECT_EQ(sift::io::position_of("a\nbc", 3).line, 2U);
  EXPECT_EQ(sift::io::position_of("a\nbc", 3).column, 2U);
  EXPECT_EQ(sift::io::position_of("a\n", 99).line, 2U);
  EXPECT_THAT(io_error_of([] { (void)sift::io::parse_json("[1, 2e400]", "n.json"); }),
              HasSubstr("n.json: line 1, column 5: number 2e400 is out of range"));
  EXPECT_THAT(io_error_of([] { (void)sift::io::parse_json("", "e.json"); }),
              HasSubstr("e.json: line 1, column 1: not valid JSON"));
}

// --- 6. physically absurd configurations ----------------------------------------------------

TEST(InputHostile, ImplausibleParametersAreRefusedNamingTheKey) {
  TempDir d;
  const std::pair<std::string, std::string> cases[] = {
      {R"({"inertias": {"J1": 1e-300}})", "inertias.J1 = 1e-300 kg m^2 is outside 1e-06..1e+05"},
      {R"({"inertias": {"J6": 1e9}})", "inertias.J6 = 1e+09 kg m^2 is outside"},
      {R"({"stiffnesses": {"K3": 4e20}})",
       "stiffnesses.K3 = 4e+20 N m/rad is outside 1e+00..1e+09"},
      {R"({"stiffnesses": {"K1": 0.001}})", "stiffnesses.K1 = 0.001 N m/rad is outside"},
      {R"({"dampings": {"C2": -1}})", "dampings.C2 = -1 N m s/rad is outside 0..1e+06"},
      {R"({"dampings": {"C1": 1e12}})", "dampings.C1 = 1e+12 N m s/rad is outside"},
      {R"({"gears": [{"i1": 1e6, "i2": 4.12, "i3": 3.04}]})", "gears[0].i1 = 1e+06 is outside"},
      {R"({"clutch": {"hub_inertia": 1e-12}})", "clutch.hub_inertia = 1e-12 kg m^2 is outside"},
      {R"({"absorber": {"name": "A", "inertia": 1e-9}})", "absorber.inertia = 1e-09 kg m^2"}};
  for (const auto& [text, message] : cases) {
    write_text(d / "c.json", text);
    const auto r = run_sift({"modes", "--config", d / "c.json"});
    expect_refused(r, text);
    EXPECT_THAT(r.err, HasSubstr("c.json: " + message)) << text;
  }
  // The shipped configuration (Table 1-3) is well inside every range.
  EXPECT_NO_THROW((void)sift::cli::read_powertrain_config(
      sift::test::source_path("samples/dct_powertrain.json")));
  EXPECT_NO_THROW((void)sift::cli::parse_powertrain_config(
      R"({"dampings": {"C1": 0}, "inertias": {"J1": 1e-6, "J6": 1e5}})", "edge.json"));
}

// --- 7. bytes that would drive the terminal -------------------------------------------------

TEST(InputHostile, CsvCellsAndNamesAreEchoedEscaped) {
  TempDir d;
  write_text(d / "esc.csv", "x\n1\n\x1b[2Jabc\n");
  auto r = run_sift({"info", d / "esc.csv", "--fs", "100"});
  expect_refused(r, "ESC in a cell");
  EXPECT_TRUE(no_control_bytes(r.err)) << r.err;
  EXPECT_THAT(r.err, HasSubstr("line 3, column 1 ('x'): '\\x1b[2Jabc' is not a number"));

  write_text(d / "cr.csv", std::string("a\x1b[7m\x07,b\n1,2\n3,ok\rfake\n"));
  r = run_sift({"info", d / "cr.csv", "--fs", "100"});
  expect_refused(r, "OSC in a header, CR in a cell");
  EXPECT_TRUE(no_control_bytes(r.err)) << r.err;
  EXPECT_THAT(r.err, HasSubstr("column 2 ('b'): 'ok\\rfake' is not a number"));

  write_text(d / "nul.csv", std::string("x\n1\nab\0cd\n", 11));
  r = run_sift({"info", d / "nul.csv", "--fs", "100"});
  expect_refused(r, "NUL in a cell");
  EXPECT_THAT(r.err, HasSubstr("'ab\\x00cd' is not a number"));  // not cut at the NUL

  // Header names are stored printable: info lists them escaped.
  write_text(d / "name.csv", "\x1b[31mred,y\n1,2\n3,4\n");
  r = run_sift({"info", d / "name.csv", "--fs", "100"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("\\x1b[31mred"));
  EXPECT_EQ(r.out.find('\x1b'), std::string::npos);
  r = run_sift(
      {"stft", d / "name.csv", "--fs", "100", "--channel", "\x1b[1mnope", "-o", d / "s.csv"});
  expect_refused(r, "unknown channel");
  EXPECT_TRUE(no_control_bytes(r.err)) << r.err;
  EXPECT_THAT(r.err,
              HasSubstr("no channel named '\\x1b[1mnope'; the channels are: \\x1b[31mred, y"));
}

TEST(InputHostile, PathsNpyHeadersAndJsonAreEchoedEscaped) {
  TempDir d;
  auto r = run_sift({"info", d / "gone\x1b[2J.csv"});
  expect_refused(r, "ESC in a path");
  EXPECT_TRUE(no_control_bytes(r.err)) << r.err;
  EXPECT_THAT(r.err, HasSubstr("gone\\x1b[2J.csv: no such file"));

  std::string npy = sift::io::npy_header(4, 1, false, true);
  const auto at = npy.find("<f8");
  npy.replace(at, 3, "\x1b[J");
  npy.append(32, '\0');
  write_text(d / "h.npy", npy);
  r = run_sift({"info", d / "h.npy", "--fs", "10"});
  expect_refused(r, "ESC in an NPY dtype");
  EXPECT_TRUE(no_control_bytes(r.err)) << r.err;
  EXPECT_THAT(r.err, HasSubstr("dtype '\\x1b[J' is not supported"));

  const std::pair<std::string, std::string> configs[] = {
      {R"({"inertias": {"J\u001b[2J": 1}})", "inertias.J\\x1b[2J: unknown key"},
      {R"({"engine": {"excitation": "\u001b[5m"}})", "excitation: '\\x1b[5m' holds control"},
      {R"({"absorber": {"name": "A\rB"}})", "absorber.name: 'A\\rB' holds control characters"},
      {R"({"absorber": {"name": "A", "node": "J2\u0007"}})", "absorber.node: 'J2\\x07' holds"}};
  for (const auto& [text, message] : configs) {
    write_text(d / "c.json", text);
    r = run_sift({"modes", "--config", d / "c.json"});
    expect_refused(r, text);
    EXPECT_TRUE(no_control_bytes(r.err)) << r.err;
    EXPECT_THAT(r.err, HasSubstr(message)) << text;
  }
}

}  // namespace
