// SPDX-License-Identifier: GPL-2.0-or-later
// `sift bench sim`: the engine sweep of docs/performance.md (2nd gear, 1500 -> 4500 rpm, the
// absorber on J2 in the modified scheme, output at 10 kHz): wall time, real-time factor, and
// steps, RHS and Jacobian evaluations per simulated second. Goal: >= 200x real time.
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <memory>

#include "app/bench_util.hpp"
#include "app/command.hpp"
#include "pipeline/budget.hpp"
#include "pipeline/errors.hpp"
#include "sift/io/writers.hpp"
#include "sift/sim/dual_clutch.hpp"
#include "sift/sim/simulate.hpp"

namespace {

namespace sim = sift::sim;

struct Args {
  double duration = 30.0;
  double fs = 10000.0;
  int repeat = 1;
  std::optional<double> rtol, atol;
  std::string json;
};

void run(const Args& a, const sift::cli::Globals& g) {
  sim::dual_clutch::Parameters p;
  p.absorber.node = "J2";
  p.absorber.tuning = {
      .scheme = sim::TuningScheme::modified, .rpm_low = 1500.0, .rpm_high = 4500.0};
  sim::dual_clutch::Scenario s = sim::dual_clutch::sweep(p, 2, 1500.0, 4500.0, a.duration, a.fs);
  if (a.rtol) s.options.rtol = *a.rtol;
  if (a.atol) s.options.atol = *a.atol;
  try {
    s.options.validate();
  } catch (const std::invalid_argument& e) {
    throw sift::cli::InputError(e.what());
  }
  const double rows = std::floor(a.duration * a.fs) + 1.0;
  sift::cli::check_table_memory(
      rows, 64.0, 2.0,
      fmt::format("--duration {:g} s at --fs {:g} Hz ({:g} rows)", a.duration, a.fs, rows),
      "give a shorter --duration or a lower --fs");
  double best = 1e300;
  double best_cpu = 1e300;  // process CPU time: less disturbed than wall time on a busy machine
  sim::SimResult r;
  for (int k = 0; k < a.repeat; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    r = sim::simulate(s.network, s.drive, s.options);
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!r.ok()) throw sift::cli::ComputeError("bench sim: the solver failed: " + r.message);
    best = std::min(best, wall);
    best_cpu = std::min(best_cpu, cpu);
  }
  const double per_s = 1.0 / a.duration;
  const nlohmann::json record = {{"scenario", "sweep gear 2, 1500->4500 rpm, absorber J2 modified"},
                                 {"duration_s", a.duration},
                                 {"output_rate_hz", a.fs},
                                 {"rows", r.rows()},
                                 {"rtol", s.options.rtol},
                                 {"atol", s.options.atol},
                                 {"wall_s", best},
                                 {"cpu_s", best_cpu},
                                 {"realtime_factor", a.duration / best},
                                 {"steps_per_sim_s", static_cast<double>(r.stats.steps) * per_s},
                                 {"rhs_per_sim_s", static_cast<double>(r.stats.rhs_evals) * per_s},
                                 {"jac_per_sim_s", static_cast<double>(r.stats.jac_evals) * per_s},
                                 {"error_test_fails", r.stats.error_test_fails},
                                 {"repeat", a.repeat}};
  if (!g.quiet || a.json.empty()) {
    fmt::print(
        sift::cli::bench_table_stream(a.json),
        "sweep {:g} s at {:g} Hz output (rtol {:g}, atol {:g}): wall {:.3f} s, {:.1f}x real "
        "time (cpu {:.3f} s, {:.1f}x)\n  per simulated second: {:.0f} steps, {:.0f} RHS, {:.1f} "
        "Jacobians\n",
        a.duration, a.fs, s.options.rtol, s.options.atol, best, a.duration / best, best_cpu,
        a.duration / best_cpu, static_cast<double>(r.stats.steps) * per_s,
        static_cast<double>(r.stats.rhs_evals) * per_s,
        static_cast<double>(r.stats.jac_evals) * per_s);
  }
  if (a.json == "-") {
    fmt::print("{}\n", record.dump(2));
  } else if (!a.json.empty()) {
    sift::io::write_json(a.json, record);
  }
}

void setup(sift::cli::Command& bench, sift::cli::Globals& g) {
  auto* cmd = bench.add_subcommand(
      "sim", "Simulator speed: the 30 s engine sweep at 10 kHz output (goal >= 200x real time)");
  auto a = std::make_shared<Args>();
  cmd->add_option("--duration", a->duration, "Simulated seconds")
      ->check(sift::cli::PositiveUpTo(1e6));
  cmd->add_option("--fs", a->fs, "Output rate in Hz")->check(sift::cli::PositiveUpTo(1e7));
  cmd->add_option("--repeat", a->repeat, "Runs; the fastest counts")
      ->check(sift::cli::Range(1, 100));
  cmd->add_option("--rtol", a->rtol, "Relative tolerance (default: the library's)")
      ->check(sift::cli::PositiveUpTo(0.5));
  cmd->add_option("--atol", a->atol, "Absolute tolerance (default: the library's)")
      ->check(sift::cli::PositiveUpTo(1e3));
  cmd->add_option("--json", a->json, "Write the record as JSON to FILE ('-' = stdout)");
  cmd->callback([a, &g] { run(*a, g); });
}

const sift::cli::BenchRegistrar reg{"sim", 40, &setup};

}  // namespace
