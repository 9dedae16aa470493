// SPDX-License-Identifier: GPL-2.0-or-later
// Benchmarks of sift::hht. EMD of white noise with 10 fixed siftings per IMF (the issue's
// measure): `ns_per_sample_sift` = time / (n * total siftings); BM_Hht_FftR2c is FFTW's r2c
// (FFTW_ESTIMATE) on the same signal, for the ratio. Setup stays outside the timed loops.
#include <benchmark/benchmark.h>

#include <complex>
#include <random>
#include <vector>

#include "sift/fft/plan.hpp"
#include "sift/hht/emd.hpp"
#include "sift/hht/extrema.hpp"
#include "sift/hht/interpolation.hpp"

namespace {

using namespace sift::hht;

std::vector<double> noise(std::size_t n) {
  std::mt19937_64 g(12345);
  std::normal_distribution<double> d;  // benchmark input only: its exact values do not matter
  std::vector<double> x(n);
  for (auto& v : x) v = d(g);
  return x;
}

const EmdOptions kFixed10{.sifting = {.rule = StopRule::fixed, .fixed_siftings = 10}};

void BM_Hht_Emd(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto x = noise(n);
  std::size_t siftings = 0;
  for (const auto& s : emd(x, kFixed10).stats) siftings += s.siftings;
  for (auto _ : state) {
    Decomposition d = emd(x, kFixed10);
    benchmark::DoNotOptimize(d.imfs.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
  state.counters["siftings"] = static_cast<double>(siftings);
  state.counters["ns_per_sample_sift"] = benchmark::Counter(
      1e-9 * static_cast<double>(n * siftings) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetComplexityN(static_cast<benchmark::IterationCount>(n));
}
BENCHMARK(BM_Hht_Emd)
    ->RangeMultiplier(4)
    ->Range(1 << 10, 1 << 18)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);

void BM_Hht_FftR2c(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto x = noise(n);
  const sift::fft::RealPlan plan(n);
  std::vector<std::complex<double>> out(plan.spectrum_size());
  for (auto _ : state) {
    plan.forward(x, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
}
BENCHMARK(BM_Hht_FftR2c)
    ->RangeMultiplier(4)
    ->Range(1 << 10, 1 << 18)
    ->Arg(1000000)
    ->Unit(benchmark::kMicrosecond);

void BM_Hht_EmdSNumber(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto x = noise(n);
  for (auto _ : state) {
    Decomposition d = emd(x);
    benchmark::DoNotOptimize(d.imfs.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
}
BENCHMARK(BM_Hht_EmdSNumber)->Arg(1024)->Arg(4096)->Arg(10000)->Unit(benchmark::kMillisecond);

// Ensembles: range(0) = n, range(1) = members, range(2) = threads.
void BM_Hht_Eemd(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto x = noise(n);
  const EnsembleOptions o{.emd = kFixed10,
                          .ensemble_size = static_cast<std::size_t>(state.range(1)),
                          .threads = static_cast<std::size_t>(state.range(2))};
  for (auto _ : state) {
    Decomposition d = eemd(x, o);
    benchmark::DoNotOptimize(d.imfs.data());
  }
}
BENCHMARK(BM_Hht_Eemd)
    ->Args({10000, 100, 1})
    ->Args({10000, 100, 2})
    ->Args({4096, 8, 1})
    ->Unit(benchmark::kMillisecond);

void BM_Hht_Ceemdan(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto x = noise(n);
  const EnsembleOptions o{.ensemble_size = static_cast<std::size_t>(state.range(1)),
                          .threads = static_cast<std::size_t>(state.range(2))};
  for (auto _ : state) {
    Decomposition d = ceemdan(x, o);
    benchmark::DoNotOptimize(d.imfs.data());
  }
}
BENCHMARK(BM_Hht_Ceemdan)->Args({10000, 100, 2})->Args({4096, 4, 1})->Unit(benchmark::kMillisecond);

void BM_Hht_Extrema(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto x = noise(n);
  for (auto _ : state) {
    Extrema e = find_extrema(x);
    benchmark::DoNotOptimize(e.max_pos.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
}
BENCHMARK(BM_Hht_Extrema)->Arg(4096)->Arg(1 << 16);

void BM_Hht_Spline(benchmark::State& state) {
  const auto m = static_cast<std::size_t>(state.range(0));
  std::vector<double> t(m), v = noise(m), q(4 * m);
  for (std::size_t i = 0; i < m; ++i) t[i] = 4.0 * static_cast<double>(i);
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = static_cast<double>(i);
  for (auto _ : state) {
    auto y = interpolate(Spline::not_a_knot, t, v, q);
    benchmark::DoNotOptimize(y.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(m));
}
BENCHMARK(BM_Hht_Spline)->Arg(1024)->Arg(4096);

}  // namespace
