// SPDX-License-Identifier: GPL-2.0-or-later
// sift::hht: the EMD of two tones and the instantaneous frequency of each IMF.
//
//   x(t) = cos(2 pi 40 t) + 0.8 cos(2 pi 8 t),  fs = 1000 Hz, 2 s.
//
// EMD separates two tones only when they are far enough apart in frequency (docs/conventions-
// emd.md: the default separates 20 of the battery's 30 pairs at ratios 0.3-0.8); at a ratio of
// 0.2 the first IMF should be the 40 Hz tone and the second the 8 Hz one, each correlated with
// its tone to nearly 1, whatever small IMFs the sifting leaves after them. Their instantaneous
// frequency (analytic signal, central differences of the unwrapped phase), averaged over the
// samples the library flags reliable (away from the ends), should read 40 and 8 Hz. The IMFs and
// the residue add up to x to rounding (completeness).
#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string_view>

#include "sift/hht/emd.hpp"
#include "sift/hht/instantaneous.hpp"

namespace hht = sift::hht;

namespace {

/// Pearson correlation of two equally long vectors.
double correlation(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::VectorXd da = a.array() - a.mean();
  const Eigen::VectorXd db = b.array() - b.mean();
  return da.dot(db) / (da.norm() * db.norm());
}

}  // namespace

int main() {
  constexpr double fs = 1000.0;
  constexpr Eigen::Index n = 2000;
  const double tones[2] = {40.0, 8.0}, amplitudes[2] = {1.0, 0.8};
  Eigen::MatrixXd parts(n, 2);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double t = static_cast<double>(j) / fs;
    for (Eigen::Index k = 0; k < 2; ++k) {
      parts(j, k) = amplitudes[k] * std::cos(2.0 * std::numbers::pi * tones[k] * t);
    }
  }
  const Eigen::VectorXd x = parts.rowwise().sum();

  const hht::Decomposition d = hht::emd({x.data(), static_cast<std::size_t>(n)});
  const hht::Instantaneous inst = hht::instantaneous(d, {.sample_rate = fs});

  const std::string_view stop = hht::to_string(d.stop);
  std::printf("emd: %zu IMFs, stop: %.*s, completeness %s\n", d.size(),
              static_cast<int>(stop.size()), stop.data(),
              d.reconstruction_error < 1e-12 ? "ok" : "FAILED");
  std::printf("imf siftings mean_if_hz tone_hz correlation\n");
  bool ok = d.size() >= 2 && d.reconstruction_error < 1e-12;
  for (std::size_t k = 0; k < 2 && k < d.size(); ++k) {
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < inst.samples(); ++i) {
      if (!inst.reliable(i, k)) continue;
      sum += inst.frequency(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k));
      ++count;
    }
    const double mean_if = count > 0 ? sum / static_cast<double>(count) : 0.0;
    const auto col = static_cast<Eigen::Index>(k);
    const double r = correlation(d.imfs.col(col), parts.col(col));
    std::printf("%zu %u %.6f %.1f %.6f\n", k + 1, d.stats[k].siftings, mean_if, tones[k], r);
    ok = ok && r > 0.99 && std::abs(mean_if - tones[k]) < 0.01 * tones[k];
  }
  std::printf("two tones %s\n", ok ? "separated" : "NOT separated");
  return ok ? 0 : 1;
}
