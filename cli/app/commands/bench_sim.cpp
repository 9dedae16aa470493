// SPDX-License-Identifier: GPL-2.0-or-later
// `sift bench sim`: the engine sweep of docs/performance.md (2nd gear, 1500 -> 4500 rpm, the
// absorber on J2 in the modified scheme, output at 10 kHz): wall time, real-time factor, and
// steps, RHS and Jacobian evaluations per simulated second, for the integrator the library picks
// (auto: ARKODE's explicit Runge-Kutta here) and for CVODE's BDF, runs alternating so that both
// see the same machine load. Goal: >= 200x real time.
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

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
  std::string integrator = "both";  ///< auto | bdf | erk | both (erk and bdf, alternating)
  std::string json;
};

/// The fastest of the repeats of one integrator.
struct Timing {
  sim::Integrator integrator = sim::Integrator::automatic;
  double wall = 1e300;
  double cpu = 1e300;  // process CPU time: less disturbed than wall time on a busy machine
  sim::SimResult r;
};

nlohmann::json timing_json(const Timing& t, double duration) {
  const double per_s = 1.0 / duration;
  return {{"integrator", sim::to_string(t.r.integrator)},
          {"wall_s", t.wall},
          {"cpu_s", t.cpu},
          {"realtime_factor", duration / t.wall},
          {"steps_per_sim_s", static_cast<double>(t.r.stats.steps) * per_s},
          {"rhs_per_sim_s", static_cast<double>(t.r.stats.rhs_evals) * per_s},
          {"jac_per_sim_s", static_cast<double>(t.r.stats.jac_evals) * per_s},
          {"error_test_fails", t.r.stats.error_test_fails}};
}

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
  // The integrators to time: the one asked for, or the automatic choice and BDF.
  std::vector<Timing> runs(a.integrator == "both" ? 2 : 1);
  runs[0].integrator =
      a.integrator == "both" ? sim::Integrator::automatic : sim::parse_integrator(a.integrator);
  if (runs.size() > 1) runs[1].integrator = sim::Integrator::bdf;
  for (int k = 0; k < a.repeat; ++k) {
    for (Timing& t : runs) {  // alternating, so that a change of load hits both alike
      s.options.integrator = t.integrator;
      const auto t0 = std::chrono::steady_clock::now();
      const std::clock_t c0 = std::clock();
      t.r = sim::simulate(s.network, s.drive, s.options);
      const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!t.r.ok()) throw sift::cli::ComputeError("bench sim: the solver failed: " + t.r.message);
      t.wall = std::min(t.wall, wall);
      t.cpu = std::min(t.cpu, cpu);
    }
  }
  const Timing& main = runs.front();
  nlohmann::json record = {{"scenario", "sweep gear 2, 1500->4500 rpm, absorber J2 modified"},
                           {"duration_s", a.duration},
                           {"output_rate_hz", a.fs},
                           {"rows", main.r.rows()},
                           {"rtol", s.options.rtol},
                           {"atol", s.options.atol},
                           {"repeat", a.repeat}};
  record.update(timing_json(main, a.duration));
  if (runs.size() > 1) {
    record["bdf"] = timing_json(runs[1], a.duration);
    record["speedup_over_bdf"] = runs[1].wall / main.wall;
    record["cpu_speedup_over_bdf"] = runs[1].cpu / main.cpu;
  }
  if (!g.quiet || a.json.empty()) {
    std::FILE* out = sift::cli::bench_table_stream(a.json);
    fmt::print(out, "sweep {:g} s at {:g} Hz output (rtol {:g}, atol {:g}), best of {}:\n",
               a.duration, a.fs, s.options.rtol, s.options.atol, a.repeat);
    const double per_s = 1.0 / a.duration;
    for (const Timing& t : runs) {
      fmt::print(out,
                 "  {:>3}{}: wall {:.3f} s, {:.1f}x real time (cpu {:.3f} s, {:.1f}x); per "
                 "simulated second: {:.0f} steps, {:.0f} RHS, {:.1f} Jacobians\n",
                 sim::to_string(t.r.integrator),
                 t.integrator == sim::Integrator::automatic ? " (auto)" : "       ", t.wall,
                 a.duration / t.wall, t.cpu, a.duration / t.cpu,
                 static_cast<double>(t.r.stats.steps) * per_s,
                 static_cast<double>(t.r.stats.rhs_evals) * per_s,
                 static_cast<double>(t.r.stats.jac_evals) * per_s);
    }
    if (runs.size() > 1) {
      fmt::print(out, "  auto / bdf: {:.2f}x wall, {:.2f}x cpu\n", runs[1].wall / main.wall,
                 runs[1].cpu / main.cpu);
    }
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
  cmd->add_option("--integrator", a->integrator,
                  "auto, bdf, erk, or both (auto and bdf, alternating; the JSON's top level is "
                  "auto's, \"bdf\" the other)")
      ->check(sift::cli::IsMember({"auto", "bdf", "erk", "both"}));
  cmd->add_option("--json", a->json, "Write the record as JSON to FILE ('-' = stdout)");
  cmd->callback([a, &g] { run(*a, g); });
}

const sift::cli::BenchRegistrar reg{"sim", 40, &setup};

}  // namespace
