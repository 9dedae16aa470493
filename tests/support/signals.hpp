// SPDX-License-Identifier: GPL-2.0-or-later
// Test signals any suite may reuse: tones, linear chirps, seeded noise and their mix. The noise
// uses std::mt19937_64 (fully specified by the standard) and its own Box-Muller transform, so the
// samples are the same with every standard library (std::normal_distribution is not).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

namespace sift::test {

/// amplitude * cos(2 pi f t + phase) + offset, t = i / fs, i in [0, n).
inline std::vector<double> tone(std::size_t n, double fs, double f, double amplitude = 1.0,
                                double phase = 0.0, double offset = 0.0) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i)
    x[i] = offset +
           amplitude * std::cos(2.0 * std::numbers::pi * f * static_cast<double>(i) / fs + phase);
  return x;
}

/// amplitude * cos(phi(t)) with instantaneous frequency f0 + (f1 - f0) t / T, T = (n - 1)/fs.
inline std::vector<double> linear_chirp(std::size_t n, double fs, double f0, double f1,
                                        double amplitude = 1.0) {
  std::vector<double> x(n);
  const double duration = static_cast<double>(n > 1 ? n - 1 : 1) / fs;
  const double rate = (f1 - f0) / duration;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / fs;
    x[i] = amplitude * std::cos(2.0 * std::numbers::pi * (f0 * t + 0.5 * rate * t * t));
  }
  return x;
}

/// Uniform samples in [lo, hi) from mt19937_64(seed), 53-bit resolution.
inline std::vector<double> uniform_noise(std::size_t n, std::uint64_t seed, double lo = -1.0,
                                         double hi = 1.0) {
  std::mt19937_64 gen(seed);
  std::vector<double> x(n);
  for (auto& v : x) v = lo + (hi - lo) * static_cast<double>(gen() >> 11) * 0x1.0p-53;
  return x;
}

/// Gaussian samples N(0, sigma^2) from mt19937_64(seed) through Box-Muller.
inline std::vector<double> gaussian_noise(std::size_t n, std::uint64_t seed, double sigma = 1.0) {
  std::mt19937_64 gen(seed);
  const auto unit = [&gen] {  // (0, 1]: never 0, so the log is finite
    return (static_cast<double>(gen() >> 11) + 1.0) * 0x1.0p-53;
  };
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; i += 2) {
    const double r = sigma * std::sqrt(-2.0 * std::log(unit()));
    const double a = 2.0 * std::numbers::pi * unit();
    x[i] = r * std::cos(a);
    if (i + 1 < n) x[i + 1] = r * std::sin(a);
  }
  return x;
}

/// The long recording of docs/performance.md ("Long recordings"), n samples of it at fs: a
/// linear chirp 200 -> 2000 Hz over the n samples, tones at 50 Hz (amplitude 0.5) and 3500 Hz
/// (0.3), Gaussian noise of standard deviation 0.1 (seed 7).
inline std::vector<double> recording(std::size_t n, double fs) {
  std::vector<double> x = linear_chirp(n, fs, 200.0, 2000.0);
  const auto low = tone(n, fs, 50.0, 0.5);
  const auto high = tone(n, fs, 3500.0, 0.3);
  const auto noise = gaussian_noise(n, 7, 0.1);
  for (std::size_t i = 0; i < n; ++i) x[i] += low[i] + high[i] + noise[i];
  return x;
}

}  // namespace sift::test
