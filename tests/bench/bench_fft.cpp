// SPDX-License-Identifier: GPL-2.0-or-later
// Google Benchmark for sift::fft. Plans, buffers and signals are made before the timed loop;
// planning has its own benchmark. Items are samples, so "items_per_second" is samples/s.
//   bench_fft --benchmark_filter=BM_Fft_Stft --benchmark_format=json
#include <benchmark/benchmark.h>

#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "sift/fft/fft.hpp"

namespace {

using cplx = std::complex<double>;

std::vector<double> noise(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  std::vector<double> x(n);
  for (auto& v : x) v = static_cast<double>(gen() >> 11) * 0x1.0p-53 - 0.5;
  return x;
}

std::size_t arg(const benchmark::State& state) { return static_cast<std::size_t>(state.range(0)); }

void BM_Fft_RealForward(benchmark::State& state) {
  const std::size_t n = arg(state);
  const auto plan = sift::fft::cached_real_plan(n);
  const auto x = noise(n, 1);
  std::vector<cplx> out(plan->spectrum_size());
  for (auto _ : state) {
    plan->forward(x, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_Fft_RealForward)
    ->RangeMultiplier(2)
    ->Range(1 << 8, 1 << 16)
    ->Complexity(benchmark::oNLogN);

void BM_Fft_RealInverse(benchmark::State& state) {
  const std::size_t n = arg(state);
  const auto plan = sift::fft::cached_real_plan(n);
  std::vector<cplx> spec(plan->spectrum_size());
  plan->forward(noise(n, 2), spec);
  std::vector<double> out(n);
  plan->inverse(spec, out);  // makes the lazily planned inverse outside the loop
  for (auto _ : state) {
    plan->inverse(spec, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_Fft_RealInverse)
    ->RangeMultiplier(4)
    ->Range(1 << 8, 1 << 16)
    ->Complexity(benchmark::oNLogN);

void BM_Fft_ComplexForward(benchmark::State& state) {
  const std::size_t n = arg(state);
  const auto plan = sift::fft::cached_complex_plan(n);
  const auto re = noise(n, 3);
  std::vector<cplx> in(re.begin(), re.end()), out(n);
  for (auto _ : state) {
    plan->forward(in, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_Fft_ComplexForward)
    ->RangeMultiplier(4)
    ->Range(1 << 8, 1 << 16)
    ->Complexity(benchmark::oNLogN);

// Planning cost alone (FFTW_ESTIMATE), outside any cache.
void BM_Fft_PlanEstimate(benchmark::State& state) {
  const std::size_t n = arg(state);
  for (auto _ : state) {
    sift::fft::RealPlan plan(n);
    benchmark::DoNotOptimize(&plan);
  }
}
BENCHMARK(BM_Fft_PlanEstimate)->RangeMultiplier(4)->Range(1 << 8, 1 << 16);

void BM_Fft_AnalyticSignal(benchmark::State& state) {
  const std::size_t n = arg(state);
  const auto x = noise(n, 4);
  std::vector<cplx> z(n);
  sift::fft::analytic_signal(x, z);  // plans into the cache
  for (auto _ : state) {
    sift::fft::analytic_signal(x, z);
    benchmark::DoNotOptimize(z.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_Fft_AnalyticSignal)
    ->RangeMultiplier(4)
    ->Range(1 << 8, 1 << 16)
    ->Complexity(benchmark::oNLogN);

// STFT of 2^18 samples with frame = range, hop = frame/4, into a reused Spectrogram.
constexpr std::size_t kStftSamples = 1 << 18;

void BM_Fft_Stft(benchmark::State& state) {
  const std::size_t frame = arg(state);
  const auto x = noise(kStftSamples, 5);
  const sift::fft::StftOptions opts{.frame_size = frame, .hop_size = frame / 4};
  sift::fft::Spectrogram s;
  sift::fft::stft(x, opts, s);  // sizes the output and plans
  for (auto _ : state) {
    sift::fft::stft(x, opts, s);
    benchmark::DoNotOptimize(s.values.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kStftSamples));
  state.counters["frames"] = static_cast<double>(s.frames());
}
BENCHMARK(BM_Fft_Stft)->RangeMultiplier(4)->Range(1 << 8, 1 << 12);

// The floor for BM_Fft_Stft: the same number of raw forward FFTs of the same size, executed
// straight on the signal (no window, no padding), into the same output layout.
void BM_Fft_StftRawFrames(benchmark::State& state) {
  const std::size_t frame = arg(state), hop = frame / 4;
  const auto x = noise(kStftSamples + frame, 5);
  const sift::fft::StftOptions opts{.frame_size = frame, .hop_size = hop};
  const std::size_t frames = sift::fft::frame_count(kStftSamples, opts);
  const auto plan = sift::fft::cached_real_plan(frame);
  std::vector<cplx> out(frames * plan->spectrum_size());
  for (auto _ : state) {
    for (std::size_t k = 0; k < frames; ++k)
      plan->forward(std::span(x).subspan(k * hop, frame),
                    std::span(out).subspan(k * plan->spectrum_size(), plan->spectrum_size()));
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kStftSamples));
}
BENCHMARK(BM_Fft_StftRawFrames)->RangeMultiplier(4)->Range(1 << 8, 1 << 12);

void BM_Fft_SpectrogramPeak(benchmark::State& state) {
  const std::size_t frame = arg(state);
  const auto x = noise(kStftSamples, 6);
  const sift::fft::StftOptions opts{.frame_size = frame, .hop_size = frame / 4};
  for (auto _ : state) {
    auto m = sift::fft::spectrogram(x, opts, sift::fft::SpectrumScaling::peak);
    benchmark::DoNotOptimize(m.values.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kStftSamples));
}
BENCHMARK(BM_Fft_SpectrogramPeak)->RangeMultiplier(4)->Range(1 << 8, 1 << 12);

void BM_Fft_Istft(benchmark::State& state) {
  const std::size_t frame = arg(state);
  const auto x = noise(kStftSamples, 7);
  const sift::fft::StftOptions opts{.frame_size = frame, .hop_size = frame / 4};
  const auto s = sift::fft::stft(x, opts);
  for (auto _ : state) {
    auto y = sift::fft::istft(s, opts, kStftSamples);
    benchmark::DoNotOptimize(y.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kStftSamples));
}
BENCHMARK(BM_Fft_Istft)->RangeMultiplier(4)->Range(1 << 8, 1 << 12);

void BM_Fft_Welch(benchmark::State& state) {
  const std::size_t seg = arg(state);
  const auto x = noise(kStftSamples, 8);
  const sift::fft::WelchOptions opts{.segment_size = seg};
  for (auto _ : state) {
    auto p = sift::fft::welch(x, opts);
    benchmark::DoNotOptimize(p.values.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kStftSamples));
}
BENCHMARK(BM_Fft_Welch)->RangeMultiplier(4)->Range(1 << 8, 1 << 12);

}  // namespace
