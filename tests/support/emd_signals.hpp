// SPDX-License-Identifier: GPL-2.0-or-later
// Signal generators and measures for the EMD tests. Noise comes from std::mt19937_64, whose
// output is fully specified by the standard, mapped to uniforms by its top 53 bits and to
// normals by Box-Muller, so the test signals are the same everywhere.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <random>
#include <span>
#include <vector>

namespace sift::test {

/// amp * sin(2 pi f i + phase), f in cycles per sample.
inline std::vector<double> tone(std::size_t n, double f, double amp = 1.0, double phase = 0.0) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = amp * std::sin(2.0 * std::numbers::pi * f * static_cast<double>(i) + phase);
  }
  return x;
}

inline std::vector<double> white_noise(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  auto uniform = [&] { return static_cast<double>(g() >> 11) * 0x1.0p-53; };
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double u1 = 1.0 - uniform();
    const double u2 = uniform();
    x[i] = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
  return x;
}

inline std::vector<double> add(std::vector<double> a, std::span<const double> b) {
  for (std::size_t i = 0; i < a.size(); ++i) a[i] += b[i];
  return a;
}

/// Pearson correlation of a and b over [from, to).
inline double correlation(std::span<const double> a, std::span<const double> b, std::size_t from,
                          std::size_t to) {
  double ma = 0.0, mb = 0.0;
  for (std::size_t i = from; i < to; ++i) {
    ma += a[i];
    mb += b[i];
  }
  const auto m = static_cast<double>(to - from);
  ma /= m;
  mb /= m;
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (std::size_t i = from; i < to; ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

/// ||a - b||_2 / ||b||_2 over [from, to).
inline double relative_error(std::span<const double> a, std::span<const double> b, std::size_t from,
                             std::size_t to) {
  double e = 0.0, s = 0.0;
  for (std::size_t i = from; i < to; ++i) {
    e += (a[i] - b[i]) * (a[i] - b[i]);
    s += b[i] * b[i];
  }
  return std::sqrt(e / s);
}

}  // namespace sift::test
