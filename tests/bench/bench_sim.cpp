// SPDX-License-Identifier: GPL-2.0-or-later
// sim benchmarks. BM_Sim_Sweep30s is the figure of docs/performance.md: a 30 s engine sweep
// (1500 -> 4500 rpm, 2nd gear, absorber on J2 in the modified scheme, as `sift bench sim`)
// with output at 10 kHz; counters: real-time factor and RHS / Jacobian evaluations per
// simulated second. BM_Sim_SweepShort is a 0.25 s version cheap enough for the ctest smoke run.
#include <benchmark/benchmark.h>

#include "sift/sim/sim.hpp"

namespace {

using namespace sift::sim;

void run_sweep(benchmark::State& state, double seconds) {
  dual_clutch::Parameters p;
  p.absorber.node = "J2";
  p.absorber.tuning = {.scheme = TuningScheme::modified, .rpm_low = 1500.0, .rpm_high = 4500.0};
  const dual_clutch::Scenario s = dual_clutch::sweep(p, 2, 1500.0, 4500.0, seconds, 10000.0);
  SolverStats stats;
  for (auto _ : state) {
    SimResult r = simulate(s.network, s.drive, s.options);
    if (!r.ok()) state.SkipWithError(r.message.c_str());
    stats = r.stats;
    benchmark::DoNotOptimize(r.theta.data());
    benchmark::ClobberMemory();
  }
  const double sim_s = seconds;
  state.counters["realtime_factor"] = benchmark::Counter(
      sim_s * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["rhs_per_sim_s"] = static_cast<double>(stats.rhs_evals) / sim_s;
  state.counters["jac_per_sim_s"] = static_cast<double>(stats.jac_evals) / sim_s;
  state.counters["steps_per_sim_s"] = static_cast<double>(stats.steps) / sim_s;
}

void BM_Sim_Sweep30s(benchmark::State& state) { run_sweep(state, 30.0); }
void BM_Sim_SweepShort(benchmark::State& state) { run_sweep(state, 0.25); }

void BM_Sim_Modes(benchmark::State& state) {
  const Network net = dual_clutch::gear_network(dual_clutch::Parameters{}, 3);
  const LinearModel lin = assemble(net, {.variant = InertiaVariant::paper});
  for (auto _ : state) {
    auto m = modes(lin);
    benchmark::DoNotOptimize(m.data());
  }
}

// Arguments keep the 30 s sweep out of the smoke filter `.*/(1024|4096)$|^[^/]*$`.
BENCHMARK(BM_Sim_Sweep30s)->Arg(30)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Sim_SweepShort)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sim_Modes)->Unit(benchmark::kMicrosecond);

}  // namespace
