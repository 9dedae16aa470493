// SPDX-License-Identifier: GPL-2.0-or-later
// `sift bench emd`: EMD of white noise (10 fixed siftings per IMF, the automatic IMF count, or
// the settings of --preset NAME[,NAME...]) against FFTW's r2c (FFTW_ESTIMATE plan) on the same
// signal, in the same run. Prints, per preset and N, both times, their ratio and the
// nanoseconds per sample per sifting (the presets sift as often as their tools do, so this is
// the cost of one sifting), then the exponent of EMD time against N (least squares on log-log).
// --json gives the records.
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "app/bench_util.hpp"
#include "app/command.hpp"
#include "app/option_groups.hpp"
#include "pipeline/budget.hpp"
#include "pipeline/errors.hpp"
#include "sift/fft/plan.hpp"
#include "sift/hht/emd.hpp"
#include "sift/hht/presets.hpp"
#include "sift/io/writers.hpp"

namespace {

namespace hht = sift::hht;

struct Args {
  std::vector<std::size_t> sizes = {10000, 100000, 1000000};
  std::vector<std::string> presets;  ///< empty: 10 fixed siftings
  std::vector<double> mask;          ///< masks in cycles per sample: time each setting masked
  std::size_t mask_phases = 4;
  sift::cli::BenchOutputArgs out;
};

using sift::cli::best_time;

// One setting (a preset, or the fixed-10 reference) over every size.
void run_one(const Args& a, const sift::cli::Globals& g, const std::string& label,
             const hht::EmdOptions& opts, nlohmann::json& records,
             const std::optional<hht::MaskOptions>& mask = std::nullopt) {
  std::vector<double> logn, logt;
  const std::size_t first = records.size();
  for (std::size_t n : a.sizes) {
    const sift::cli::EmdArgs e;  // a plain EMD's memory (masked ones hold fewer IMFs)
    sift::cli::check_decomposition_memory(n, e, fmt::format("--sizes {}", n));
    std::mt19937_64 gen(20240607);
    std::normal_distribution<double> nd;  // input only; its exact values do not matter
    std::vector<double> x(n);
    for (double& v : x) v = nd(gen);
    std::size_t siftings = 0, imfs = 0;
    const double emd_s = best_time(
        [&] {
          const hht::Decomposition d = mask ? hht::mask_emd(x, opts, *mask) : hht::emd(x, opts);
          siftings = 0;
          for (const auto& s : d.stats) siftings += s.siftings;
          imfs = d.size();
        },
        a.out.min_time);
    const sift::fft::RealPlan plan(n);
    std::vector<std::complex<double>> spec(plan.spectrum_size());
    const double fft_s = best_time([&] { plan.forward(x, spec); }, a.out.min_time);
    const double ns = emd_s * 1e9 / (static_cast<double>(n) * static_cast<double>(siftings));
    records.push_back({{"setting", label},
                       {"n", n},
                       {"emd_s", emd_s},
                       {"fft_s", fft_s},
                       {"ratio_to_fft", emd_s / fft_s},
                       {"ns_per_sample_sift", ns},
                       {"siftings", siftings},
                       {"imfs", imfs}});
    logn.push_back(std::log(static_cast<double>(n)));
    logt.push_back(std::log(emd_s));
    if (!g.quiet) {
      fmt::print(sift::cli::bench_table_stream(a.out.json),
                 "{:>10} {:>9} {:>11.6f} {:>11.6f} {:>9.1f} {:>18.2f} {:>9}\n", label, n, emd_s,
                 fft_s, emd_s / fft_s, ns, siftings);
    }
  }
  double exponent = 0.0;
  if (logn.size() >= 2) {
    double mx = 0.0, my = 0.0;
    for (std::size_t i = 0; i < logn.size(); ++i) {
      mx += logn[i];
      my += logt[i];
    }
    mx /= static_cast<double>(logn.size());
    my /= static_cast<double>(logn.size());
    double sxy = 0.0, sxx = 0.0;
    for (std::size_t i = 0; i < logn.size(); ++i) {
      sxy += (logn[i] - mx) * (logt[i] - my);
      sxx += (logn[i] - mx) * (logn[i] - mx);
    }
    exponent = sxy / sxx;
  }
  for (std::size_t i = first; i < records.size(); ++i) records[i]["time_exponent"] = exponent;
  if (!g.quiet && logn.size() >= 2)
    fmt::print(sift::cli::bench_table_stream(a.out.json), "{:>10} time ~ N^{:.3f}\n", label,
               exponent);
}

void run(const Args& a, const sift::cli::Globals& g) {
  nlohmann::json records = nlohmann::json::array();
  std::vector<std::pair<std::string, hht::EmdOptions>> settings;
  for (const std::string& p : a.presets) {
    try {
      settings.emplace_back(p, hht::preset(p));
    } catch (const std::invalid_argument& e) {
      throw sift::cli::InputError(fmt::format("--preset '{}': {}", p, e.what()));
    }
  }
  if (settings.empty()) {
    settings.emplace_back(
        "fixed10", hht::EmdOptions{.sifting = {.rule = hht::StopRule::fixed, .fixed_siftings = 10},
                                   .spline = hht::Spline::not_a_knot});
  }
  if (!g.quiet) {
    fmt::print(sift::cli::bench_table_stream(a.out.json),
               "{:>10} {:>9} {:>11} {:>11} {:>9} {:>18} {:>9}\n", "setting", "n", "emd_s", "fft_s",
               "ratio", "ns/sample/sifting", "siftings");
  }
  for (const auto& [label, opts] : settings) {
    run_one(a, g, label, opts, records);
    if (!a.mask.empty()) {
      // The same setting masked: its siftings count every phase's, so the ns per sample and
      // sifting compare directly with the plain line above (a masked IMF with P phases should
      // cost about P plain siftings of it).
      hht::MaskOptions m;
      m.frequencies = a.mask;
      m.max_imfs = a.mask.size();
      m.phases = a.mask_phases;
      try {
        m.validate();
      } catch (const std::invalid_argument& e) {
        throw sift::cli::InputError(fmt::format("--mask: {}", e.what()));
      }
      run_one(a, g, label + "+mask", opts, records, m);
    }
  }
  sift::cli::write_bench_records(a.out, records);
}

void setup(sift::cli::Command& bench, sift::cli::Globals& g) {
  auto* cmd = bench.add_subcommand(
      "emd", "EMD of white noise (10 siftings per IMF) against FFTW r2c on the same signal");
  auto a = std::make_shared<Args>();
  cmd->add_option("--sizes", a->sizes, "Signal lengths")
      ->delimiter(',')
      ->check(sift::cli::Range(std::size_t{16}, sift::cli::kMaxLength));
  cmd->add_option("--preset", a->presets,
                  "Time these presets' own settings instead of 10 fixed siftings "
                  "(default,rilling,pyemd,libeemd,emd,matlab)")
      ->delimiter(',');
  cmd->add_option("--mask", a->mask,
                  "Also time each setting with these masks, in cycles per sample (0 .. 0.5), one "
                  "IMF each, e.g. 0.2,0.1")
      ->delimiter(',')
      ->check(sift::cli::PositiveUpTo(0.5));
  cmd->add_option("--mask-phases", a->mask_phases, "Phases of each mask")
      ->check(sift::cli::Range(1, 64));
  sift::cli::add_bench_output_options(cmd, a->out);
  cmd->callback([a, &g] { run(*a, g); });
}

const sift::cli::BenchRegistrar reg{"emd", 30, &setup};

}  // namespace
