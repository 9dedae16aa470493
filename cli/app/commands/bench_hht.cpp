// SPDX-License-Identifier: GPL-2.0-or-later
// `sift bench hht`: the Hilbert spectrum against the STFT spectrogram of the same signal on
// the same time-frequency grid, in the same run. The STFT has frame F and hop H (F/2 + 1 bins,
// one frame per H samples); the HHT spectrum has F/2 + 1 linear bins over [0, fs/2] and time
// steps of H samples. HHT time = EMD + instantaneous frequency + accumulation + the dense map;
// the ratio to the STFT is printed with and without the EMD. --json gives the records.
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "app/bench_util.hpp"
#include "app/command.hpp"
#include "app/option_groups.hpp"
#include "pipeline/budget.hpp"
#include "pipeline/errors.hpp"
#include "sift/fft/stft.hpp"
#include "sift/hht/emd.hpp"
#include "sift/hht/instantaneous.hpp"
#include "sift/hht/spectrum.hpp"
#include "sift/io/writers.hpp"

namespace {

namespace hht = sift::hht;
namespace fft = sift::fft;

struct Args {
  std::vector<std::size_t> sizes = {1 << 14, 1 << 16, 1 << 18};
  std::size_t frame = 512;
  std::size_t hop = 128;
  double fs = 8192.0;
  std::string if_method = "analytic";
  sift::cli::BenchOutputArgs out;
};

using sift::cli::best_time;

// A run-up-like test signal: a chirp (2 % to 20 % of fs), a steady tone and seeded noise.
std::vector<double> signal(std::size_t n, double fs) {
  std::mt19937_64 gen(5);
  std::normal_distribution<double> nd;  // input only; its exact values do not matter
  std::vector<double> x(n);
  const double duration = static_cast<double>(n) / fs;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / fs;
    const double f0 = 0.02 * fs, f1 = 0.2 * fs;
    x[i] = std::cos(2.0 * std::numbers::pi * (f0 * t + 0.5 * (f1 - f0) / duration * t * t)) +
           0.5 * std::sin(2.0 * std::numbers::pi * 0.01 * fs * t) + 0.05 * nd(gen);
  }
  return x;
}

void run(const Args& a, const sift::cli::Globals& g) {
  if (a.hop < 1 || a.hop > a.frame) throw sift::cli::InputError("--hop must be in [1, --frame]");
  hht::InstantaneousOptions io;
  io.sample_rate = a.fs;
  io.method = hht::parse_frequency_method(a.if_method);
  hht::HilbertSpectrumOptions so;
  so.grid = {0.0, 0.5 * a.fs, a.frame / 2 + 1, hht::FrequencyScale::linear};
  so.decimation = a.hop;
  fft::StftOptions st;
  st.frame_size = a.frame;
  st.hop_size = a.hop;
  st.sample_rate = a.fs;
  const hht::EmdOptions eo{.sifting = {.rule = hht::StopRule::fixed, .fixed_siftings = 10}};

  nlohmann::json records = nlohmann::json::array();
  if (!g.quiet) {
    fmt::print(sift::cli::bench_table_stream(a.out.json),
               "{:>8} {:>6} {:>10} {:>10} {:>10} {:>10} {:>9} {:>11}\n", "n", "imfs", "emd_s",
               "if+spec_s", "stft_s", "steps", "hht/stft", "(no emd)");
  }
  for (std::size_t n : a.sizes) {
    if (n < a.frame) throw sift::cli::InputError(fmt::format("--sizes: {} is below --frame", n));
    sift::cli::SpectrumArgs sa;
    sa.bins = so.grid.bins;
    sa.decimate = a.hop;
    const sift::cli::EmdArgs e;
    sift::cli::check_decomposition_memory(n, e, fmt::format("--sizes {}", n));
    sift::cli::check_hilbert_memory(n, e, sa, 1.0);
    sift::cli::check_stft_memory(n, st, 1.0,
                                 fmt::format("--sizes {} --frame {} --hop {}", n, a.frame, a.hop));
    const auto x = signal(n, a.fs);
    hht::Decomposition d;
    const double emd_s = best_time([&] { d = hht::emd(x, eo); }, a.out.min_time);
    std::size_t steps = 0;
    const double spec_s = best_time(
        [&] {
          const auto inst = hht::instantaneous(d, io);
          const auto s = hht::hilbert_spectrum(inst, so);
          const auto m = s.dense();
          steps = s.steps();
          if (m.size() == 0) throw sift::cli::ComputeError("empty spectrum");
        },
        a.out.min_time);
    std::size_t frames = 0;
    const double stft_s = best_time(
        [&] {
          const auto s = fft::spectrogram(x, st, fft::SpectrumScaling::power);
          frames = s.frames();
        },
        a.out.min_time);
    const double ratio = (emd_s + spec_s) / stft_s;
    records.push_back({{"n", n},
                       {"imfs", d.size()},
                       {"emd_s", emd_s},
                       {"if_spectrum_s", spec_s},
                       {"stft_s", stft_s},
                       {"hht_steps", steps},
                       {"stft_frames", frames},
                       {"bins", so.grid.bins},
                       {"if", a.if_method},
                       {"ratio_hht_to_stft", ratio},
                       {"ratio_without_emd", spec_s / stft_s}});
    if (!g.quiet) {
      fmt::print(sift::cli::bench_table_stream(a.out.json),
                 "{:>8} {:>6} {:>10.5f} {:>10.5f} {:>10.5f} {:>10} {:>9.1f} {:>11.1f}\n", n,
                 d.size(), emd_s, spec_s, stft_s, steps, ratio, spec_s / stft_s);
    }
  }
  sift::cli::write_bench_records(a.out, records);
}

void setup(sift::cli::Command& bench, sift::cli::Globals& g) {
  auto* cmd = bench.add_subcommand(
      "hht", "Hilbert spectrum (EMD + IF + map) against the STFT on the same signal and grid");
  auto a = std::make_shared<Args>();
  cmd->add_option("--sizes", a->sizes, "Signal lengths")
      ->delimiter(',')
      ->check(sift::cli::Range(std::size_t{16}, sift::cli::kMaxLength));
  cmd->add_option("--frame", a->frame, "STFT frame (the grid has frame/2 + 1 bins)")
      ->check(sift::cli::Range(2, 1 << 20));
  cmd->add_option("--hop", a->hop, "STFT hop = HHT time step, samples")
      ->check(sift::cli::Range(1, 1 << 20));
  cmd->add_option("--fs", a->fs, "Sample rate, Hz")->check(sift::cli::PositiveUpTo(1e12));
  cmd->add_option("--if", a->if_method, "analytic | nht | dq | gzc");
  sift::cli::add_bench_output_options(cmd, a->out);
  cmd->callback([a, &g] { run(*a, g); });
}

const sift::cli::BenchRegistrar reg{"hht", 31, &setup};

}  // namespace
