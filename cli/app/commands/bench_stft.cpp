// SPDX-License-Identifier: GPL-2.0-or-later
// `sift bench stft`: STFT throughput (samples/s) and its ratio to the raw FFTs of the same
// frames, measured in the same run. The raw figure executes the same cached FFTW plan (via
// sift::fft::RealPlan, a size check over fftw_execute_dft_r2c) straight on each frame of the
// signal into the same frames x bins layout: no window, no padding, no scaling. Goal: ratio
// <= 1.25 (docs/performance.md).
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <complex>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "app/bench_util.hpp"
#include "app/command.hpp"
#include "app/option_groups.hpp"
#include "pipeline/budget.hpp"
#include "pipeline/errors.hpp"
#include "sift/fft/plan.hpp"
#include "sift/fft/stft.hpp"
#include "sift/io/writers.hpp"

namespace {

namespace fft = sift::fft;

struct Args {
  std::vector<std::size_t> frames = {256, 1024, 4096};
  std::size_t length = 1 << 20;
  std::size_t hop_divisor = 4;
  sift::cli::BenchOutputArgs out{.min_time = 0.3, .json = {}};
};

using sift::cli::best_time;

void run(const Args& a, const sift::cli::Globals& g) {
  std::mt19937_64 gen(7);
  std::vector<double> x(a.length);
  for (double& v : x) v = static_cast<double>(gen() >> 11) * 0x1.0p-53 - 0.5;
  nlohmann::json records = nlohmann::json::array();
  if (!g.quiet)
    fmt::print(sift::cli::bench_table_stream(a.out.json),
               "{:>7} {:>6} {:>8} {:>11} {:>11} {:>7} {:>12}\n", "frame", "hop", "frames", "stft_s",
               "raw_fft_s", "ratio", "Msamples/s");
  for (std::size_t frame : a.frames) {
    const std::size_t hop = std::max<std::size_t>(1, frame / a.hop_divisor);
    const fft::StftOptions opts{.frame_size = frame, .hop_size = hop};
    opts.validate();
    if (a.length < frame)
      throw sift::cli::InputError(
          fmt::format("--length {} is below the frame {}", a.length, frame));
    // The spectrogram and the raw FFTs' frames x bins (as much again).
    sift::cli::check_stft_memory(
        a.length, opts, 2.0, fmt::format("--length {} --frames {} (hop {})", a.length, frame, hop));
    fft::Spectrogram s;
    fft::stft(x, opts, s);  // plans and sizes the output outside the timing
    const double stft_s = best_time([&] { fft::stft(x, opts, s); }, a.out.min_time);

    // Raw: the same number of frames, each a full frame of the signal (the last ones clamped
    // inside x), into a frames x bins buffer.
    const std::size_t count = s.frames(), bins = opts.bins();
    const auto plan = fft::cached_real_plan(frame);
    std::vector<std::complex<double>> out(count * bins);
    const std::span<const double> xs(x);
    const double raw_s = best_time(
        [&] {
          for (std::size_t k = 0; k < count; ++k) {
            const std::size_t start = std::min(k * hop, a.length - frame);
            plan->forward(xs.subspan(start, frame), std::span(out).subspan(k * bins, bins));
          }
        },
        a.out.min_time);
    const double ratio = stft_s / raw_s;
    const double rate = static_cast<double>(a.length) / stft_s;
    records.push_back({{"frame", frame},
                       {"hop", hop},
                       {"frames", count},
                       {"samples", a.length},
                       {"stft_s", stft_s},
                       {"raw_fft_s", raw_s},
                       {"ratio_to_fft", ratio},
                       {"samples_per_s", rate}});
    if (!g.quiet)
      fmt::print(sift::cli::bench_table_stream(a.out.json),
                 "{:>7} {:>6} {:>8} {:>11.6f} {:>11.6f} {:>7.3f} {:>12.1f}\n", frame, hop, count,
                 stft_s, raw_s, ratio, rate / 1e6);
  }
  sift::cli::write_bench_records(a.out, records);
}

void setup(sift::cli::Command& bench, sift::cli::Globals& g) {
  auto* cmd = bench.add_subcommand(
      "stft", "STFT throughput and its ratio to raw FFTW on the same frames (goal <= 1.25)");
  auto a = std::make_shared<Args>();
  cmd->add_option("--frames", a->frames, "Frame sizes")
      ->delimiter(',')
      ->check(sift::cli::Range(std::size_t{1}, sift::cli::kMaxLength));
  cmd->add_option("--length", a->length, "Signal length in samples")
      ->check(sift::cli::Range(std::size_t{1}, sift::cli::kMaxLength));
  cmd->add_option("--hop-divisor", a->hop_divisor, "hop = frame / this")
      ->check(sift::cli::Range(std::size_t{1}, sift::cli::kMaxLength));
  sift::cli::add_bench_output_options(cmd, a->out);
  cmd->callback([a, &g] { run(*a, g); });
}

const sift::cli::BenchRegistrar reg{"stft", 20, &setup};

}  // namespace
