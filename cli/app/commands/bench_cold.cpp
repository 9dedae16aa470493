// SPDX-License-Identifier: GPL-2.0-or-later
// `sift bench cold`: what a user waits for. Each command (sift emd, hht, stft) runs as a whole,
// fresh process on an NPY input of each length, NPY out, and is timed from spawn to exit with
// its peak resident memory (wait4's ru_maxrss); in the same run the command's kernel (the
// decomposition, the decomposition and Hilbert spectrum, the STFT) is timed warm, in this
// process, on the same signal with the command's defaults. Reported: both times, their ratio
// (goal <= 1.2, issue #18), the peak memory and the output's size, and `sift --version` as a
// whole process. The inputs and outputs live in a scratch folder that is removed at the end.
#include <fcntl.h>
#include <fmt/core.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <system_error>
#include <vector>

#include "app/bench_util.hpp"
#include "app/command.hpp"
#include "app/option_groups.hpp"
#include "pipeline/budget.hpp"
#include "pipeline/decompose.hpp"
#include "pipeline/errors.hpp"
#include "sift/fft/stft.hpp"
#include "sift/io/error.hpp"
#include "sift/io/npy.hpp"

extern char** environ;  // NOLINT(readability-redundant-declaration): POSIX, for posix_spawn

namespace {

namespace fs = std::filesystem;

struct Args {
  std::vector<std::string> commands = {"emd", "hht", "stft"};
  std::vector<std::size_t> lengths = {10000, 100000, 1000000};
  std::size_t repeat = 5;
  double fs = 10000.0;
  sift::cli::BenchOutputArgs out{.min_time = 0.3, .json = {}};
};

/// A scratch folder under the system's temporary folder, removed with its contents.
class Scratch {
 public:
  Scratch() {
    std::string tmpl = (fs::temp_directory_path() / "sift-bench-cold-XXXXXX").string();
    if (mkdtemp(tmpl.data()) == nullptr) {
      throw sift::io::Error(fmt::format("cannot make a scratch folder {}: {}", tmpl,
                                        std::error_code(errno, std::generic_category()).message()));
    }
    dir_ = tmpl;
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  [[nodiscard]] const fs::path& dir() const noexcept { return dir_; }

 private:
  fs::path dir_;
};

struct ProcessRun {
  double seconds = 0.0;
  double peak_bytes = 0.0;
};

/// What the spawner sends back for one run.
struct Reply {
  double seconds = 0.0;
  double peak_bytes = 0.0;
  int status = 0;       ///< wait status
  int spawn_error = 0;  ///< errno of posix_spawn, 0 when it started
};

bool write_all(int fd, const void* data, std::size_t n) {
  const auto* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w <= 0) return false;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

bool read_all(int fd, void* data, std::size_t n) {
  auto* p = static_cast<char*>(data);
  while (n > 0) {
    const ssize_t r = ::read(fd, p, n);
    if (r <= 0) return false;
    p += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

/// Runs argv[0] with stdout to /dev/null and stderr to `log`, waits: wall time and peak RSS.
Reply spawn_and_wait(std::vector<std::string> argv_s, const std::string& log) {
  std::vector<char*> argv;
  for (auto& s : argv_s) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  Reply r;
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid = 0;
  r.spawn_error = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (r.spawn_error != 0) return r;
  rusage ru{};
  if (wait4(pid, &r.status, 0, &ru) != pid) r.status = -1;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.peak_bytes = static_cast<double>(ru.ru_maxrss) * 1024.0;
  return r;
}

/// Starts the timed processes from a small process of its own, forked before this one holds
/// any signal: Linux carries the peak memory of the address space a process was spawned from
/// into its ru_maxrss (exec keeps the larger), so a command spawned from here would be
/// charged with this benchmark's own memory. The spawner is this program as it started (about
/// 6 MiB), which is below any command's own peak.
class Spawner {
 public:
  explicit Spawner(std::string log) : log_(std::move(log)) {
    int req[2], rep[2];
    if (pipe(req) != 0 || pipe(rep) != 0)
      throw sift::io::Error("cannot make a pipe for the spawner");
    pid_ = fork();
    if (pid_ < 0) throw sift::io::Error("cannot fork the spawner");
    if (pid_ == 0) {
      ::close(req[1]);
      ::close(rep[0]);
      serve(req[0], rep[1]);
      _exit(0);
    }
    ::close(req[0]);
    ::close(rep[1]);
    to_ = req[1];
    from_ = rep[0];
  }
  Spawner(const Spawner&) = delete;
  Spawner& operator=(const Spawner&) = delete;
  ~Spawner() {
    ::close(to_);  // the spawner sees end of file and exits
    ::close(from_);
    int status = 0;
    waitpid(pid_, &status, 0);
  }

  /// Runs exe with args; io::Error with the command and the first line it printed on failure.
  ProcessRun run(const std::string& exe, const std::vector<std::string>& args) {
    std::vector<std::string> argv{exe};
    argv.insert(argv.end(), args.begin(), args.end());
    auto count = static_cast<std::uint32_t>(argv.size());
    bool ok = write_all(to_, &count, sizeof count);
    for (const auto& s : argv) {
      auto len = static_cast<std::uint32_t>(s.size());
      ok = ok && write_all(to_, &len, sizeof len) && write_all(to_, s.data(), s.size());
    }
    Reply r;
    if (!ok || !read_all(from_, &r, sizeof r)) throw sift::io::Error("the spawner process died");
    std::string cmd = exe;
    for (const auto& s : args) cmd += " " + s;
    if (r.spawn_error != 0) {
      throw sift::io::Error(
          fmt::format("cannot start '{}': {}", cmd,
                      std::error_code(r.spawn_error, std::generic_category()).message()));
    }
    if (!WIFEXITED(r.status) || WEXITSTATUS(r.status) != 0) {
      std::ifstream in(log_);
      std::string first;
      std::getline(in, first);
      throw sift::io::Error(fmt::format("'{}' failed (status {}): {}", cmd, r.status, first));
    }
    return {r.seconds, r.peak_bytes};
  }

  /// The fastest of `repeat` runs, and the largest peak memory among them.
  ProcessRun best(const std::string& exe, const std::vector<std::string>& args,
                  std::size_t repeat) {
    ProcessRun b{1e300, 0.0};
    for (std::size_t i = 0; i < repeat; ++i) {
      const ProcessRun p = run(exe, args);
      b.seconds = std::min(b.seconds, p.seconds);
      b.peak_bytes = std::max(b.peak_bytes, p.peak_bytes);
    }
    return b;
  }

 private:
  void serve(int in, int out) const {
    for (;;) {
      std::uint32_t count = 0;
      if (!read_all(in, &count, sizeof count)) return;
      std::vector<std::string> argv(count);
      for (auto& s : argv) {
        std::uint32_t len = 0;
        if (!read_all(in, &len, sizeof len)) return;
        s.resize(len);
        if (!read_all(in, s.data(), len)) return;
      }
      const Reply r = spawn_and_wait(std::move(argv), log_);
      if (!write_all(out, &r, sizeof r)) return;
    }
  }

  std::string log_;
  pid_t pid_ = -1;
  int to_ = -1, from_ = -1;
};

/// Two tones, one of them frequency-modulated, and white noise: a signal with a few IMFs.
std::vector<double> test_signal(std::size_t n, double fs) {
  std::mt19937_64 gen(20261225);
  std::normal_distribution<double> nd;
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / fs;
    x[i] = std::sin(2.0 * std::numbers::pi * 50.0 * t) +
           0.5 * std::sin(2.0 * std::numbers::pi * 300.0 * t +
                          0.1 * std::sin(2.0 * std::numbers::pi * t)) +
           0.3 * nd(gen);
  }
  return x;
}

/// x as a one-column NPY file, written directly: the scratch inputs must exist while this
/// command runs, not wait for its output transaction.
void write_scratch_npy(const std::string& path, const std::vector<double>& x) {
  std::ofstream out(path, std::ios::binary);
  const std::string header = sift::io::npy_header(x.size(), 1, true);
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  out.write(reinterpret_cast<const char*>(x.data()),
            static_cast<std::streamsize>(x.size() * sizeof(double)));
  if (!out.flush()) throw sift::io::Error(fmt::format("{}: cannot write the test signal", path));
}

/// The command's kernel on x, warm, in this process: the fastest of `repeat` runs after one.
double kernel_time(const std::string& command, const std::vector<double>& x, double fs,
                   std::size_t repeat) {
  const sift::cli::Globals quiet{.quiet = true, .command_line = {}};
  const sift::cli::EmdArgs emd;  // the commands' defaults
  std::function<void()> f;
  if (command == "emd") {
    f = [&] { (void)sift::cli::decompose(x, emd, quiet, fs); };
  } else if (command == "hht") {
    sift::io::Channel ch;
    ch.samples = x;
    ch.sample_rate = fs;
    ch.name = "x";
    ch.path = "x";
    f = [ch, &emd, &quiet] { (void)sift::cli::run_hht(ch, emd, sift::cli::SpectrumArgs{}, quiet); };
  } else {
    f = [&] {
      sift::fft::Spectrogram s;
      sift::fft::stft(x, sift::fft::StftOptions{}, s);
    };
  }
  f();
  double best = 1e300;
  for (std::size_t r = 0; r < repeat; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

void run(const Args& a, const sift::cli::Globals& g) {
  for (const auto& c : a.commands) {
    if (c != "emd" && c != "hht" && c != "stft") {
      throw sift::cli::InputError(fmt::format("--commands: '{}' is not one of emd, hht, stft", c));
    }
  }
  std::error_code ec;
  const std::string exe = fs::read_symlink("/proc/self/exe", ec).string();
  if (ec) throw sift::io::Error("cannot find this program's own file (/proc/self/exe)");
  for (std::size_t n : a.lengths) {
    sift::cli::check_decomposition_memory(n, sift::cli::EmdArgs{}, fmt::format("--lengths {}", n));
  }
  const Scratch scratch;
  Spawner spawner((scratch.dir() / "stderr.txt").string());
  std::FILE* table = sift::cli::bench_table_stream(a.out.json);
  nlohmann::json records = nlohmann::json::array();

  const ProcessRun version = spawner.best(exe, {"--version"}, std::max<std::size_t>(a.repeat, 20));
  records.push_back({{"command", "--version"},
                     {"whole_s", version.seconds},
                     {"peak_rss_bytes", version.peak_bytes}});
  if (!g.quiet) {
    fmt::print(table, "sift --version: {:.2f} ms, peak {:.1f} MiB (best of {})\n\n",
               version.seconds * 1e3, version.peak_bytes / 1048576.0,
               std::max<std::size_t>(a.repeat, 20));
    fmt::print(table, "{:>5} {:>9} {:>10} {:>10} {:>7} {:>10} {:>10} {:>7}\n", "cmd", "samples",
               "whole_s", "kernel_s", "ratio", "peak_MiB", "output_MiB", "peak/out");
  }
  for (std::size_t n : a.lengths) {
    const std::vector<double> x = test_signal(n, a.fs);
    const std::string in = (scratch.dir() / fmt::format("x{}.npy", n)).string();
    write_scratch_npy(in, x);
    for (const auto& c : a.commands) {
      const std::string out = (scratch.dir() / fmt::format("{}{}.npy", c, n)).string();
      const ProcessRun whole = spawner.best(
          exe, {c, in, "--fs", fmt::format("{:g}", a.fs), "-o", out, "--quiet"}, a.repeat);
      const double out_bytes = static_cast<double>(fs::file_size(out));
      const double kernel = kernel_time(c, x, a.fs, a.repeat);
      const double ratio = whole.seconds / kernel;
      records.push_back({{"command", c},
                         {"samples", n},
                         {"whole_s", whole.seconds},
                         {"kernel_s", kernel},
                         {"ratio_to_kernel", ratio},
                         {"peak_rss_bytes", whole.peak_bytes},
                         {"output_bytes", out_bytes},
                         {"peak_over_output", whole.peak_bytes / out_bytes}});
      if (!g.quiet) {
        fmt::print(table, "{:>5} {:>9} {:>10.4f} {:>10.4f} {:>7.2f} {:>10.1f} {:>10.1f} {:>7.2f}\n",
                   c, n, whole.seconds, kernel, ratio, whole.peak_bytes / 1048576.0,
                   out_bytes / 1048576.0, whole.peak_bytes / out_bytes);
      }
    }
  }
  sift::cli::write_bench_records(a.out, records);
}

void setup(sift::cli::Command& bench, sift::cli::Globals& g) {
  auto* cmd = bench.add_subcommand(
      "cold",
      "Whole commands as fresh processes (NPY in and out) against their warm kernels, with peak "
      "memory (goal: within 1.2x of the kernel)");
  auto a = std::make_shared<Args>();
  cmd->add_option("--commands", a->commands, "Commands to time: emd, hht, stft")->delimiter(',');
  cmd->add_option("--lengths", a->lengths, "Signal lengths in samples")
      ->delimiter(',')
      ->check(sift::cli::Range(std::size_t{100}, sift::cli::kMaxLength));
  cmd->add_option("--repeat", a->repeat, "Runs of each; the fastest is reported")
      ->check(sift::cli::Range(std::size_t{1}, std::size_t{1000}));
  cmd->add_option("--fs", a->fs, "Sample rate of the test signal, Hz")
      ->check(sift::cli::Range(1.0, 1e9));
  cmd->add_option("--json", a->out.json, "Write the records as JSON to FILE ('-' = stdout)");
  cmd->callback([a, &g] { run(*a, g); });
}

const sift::cli::BenchRegistrar reg{"cold", 50, &setup};

}  // namespace
