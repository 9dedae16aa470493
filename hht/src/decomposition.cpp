// SPDX-License-Identifier: GPL-2.0-or-later
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "check.hpp"
#include "common.hpp"
#include "extrema.hpp"

namespace sift::hht {

namespace {
constexpr std::array kSiftStopNames{
    detail::Named<SiftStop>{"fixed", SiftStop::fixed},
    detail::Named<SiftStop>{"s_number", SiftStop::s_number},
    detail::Named<SiftStop>{"cauchy_sd", SiftStop::cauchy_sd},
    detail::Named<SiftStop>{"rilling", SiftStop::rilling},
    detail::Named<SiftStop>{"max_siftings", SiftStop::max_siftings},
    detail::Named<SiftStop>{"few_extrema", SiftStop::few_extrema},
    detail::Named<SiftStop>{"fix_h", SiftStop::fix_h},
    detail::Named<SiftStop>{"pyemd", SiftStop::pyemd},
};
static_assert(kSiftStopNames.size() == kSiftStopCount);
constexpr std::array kDecompositionStopNames{
    detail::Named<DecompositionStop>{"too_few_samples", DecompositionStop::too_few_samples},
    detail::Named<DecompositionStop>{"max_imfs", DecompositionStop::max_imfs},
    detail::Named<DecompositionStop>{"few_extrema", DecompositionStop::few_extrema},
    detail::Named<DecompositionStop>{"energy_ratio", DecompositionStop::energy_ratio},
    detail::Named<DecompositionStop>{"small_residue", DecompositionStop::small_residue},
};
static_assert(kDecompositionStopNames.size() == kDecompositionStopCount);
}  // namespace

std::string to_string(SiftStop s) { return detail::name_of(kSiftStopNames, s); }
SiftStop parse_sift_stop(std::string_view name) {
  return detail::value_of(kSiftStopNames, name, "hht::parse_sift_stop");
}
std::string to_string(DecompositionStop s) { return detail::name_of(kDecompositionStopNames, s); }
DecompositionStop parse_decomposition_stop(std::string_view name) {
  return detail::value_of(kDecompositionStopNames, name, "hht::parse_decomposition_stop");
}

std::span<const double> Decomposition::imf(std::size_t k) const {
  detail::require(k < size(), "hht::Decomposition::imf", "k", k,
                  "not in [0, " + detail::format_value(size()) + ")");
  return {imfs.col(static_cast<Eigen::Index>(k)).data(), static_cast<std::size_t>(imfs.rows())};
}

bool Decomposition::all_converged() const noexcept {
  for (const auto& s : stats) {
    if (!s.converged) return false;
  }
  return true;
}

namespace detail {

void check_finite(std::span<const double> x, std::string_view fn) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      fail(fn, "x[" + format_value(i) + "]", x[i], "is not finite (the input must be finite)");
    }
  }
}

double population_std(const double* x, std::size_t n) noexcept {
  if (n == 0) return 0.0;
  double mean = 0.0;
  for (std::size_t i = 0; i < n; ++i) mean += x[i];
  mean /= static_cast<double>(n);
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) s += (x[i] - mean) * (x[i] - mean);
  return std::sqrt(s / static_cast<double>(n));
}

namespace {

// Pairwise sums in two lanes (even and odd samples), the same on every path.
struct Lanes {
  double a = 0.0, b = 0.0;
  [[nodiscard]] double sum() const noexcept { return a + b; }
};

}  // namespace

// The diagnostics in one blocked pass over the components, O(K n): with s the sum of all
// components at a sample and q the sum of their squares, sum_{j != k} c_j c_k = s^2 - q there,
// so the orthogonality index needs no Gram matrix. (Its absolute rounding error is about
// 2 (K + 2) eps, ~5e-15 for K = 20: the per-sample cancellation is relative to s^2 + q.)
void diagnose(std::span<const double> x, Decomposition& d) {
  const std::size_t n = x.size();
  const auto kk = static_cast<std::size_t>(d.imfs.cols());
  constexpr std::size_t kBlock = 256;
  double s[kBlock], q[kBlock];
  std::vector<Lanes> energy(kk + 1);
  Lanes cross, err2, ex;
  for (std::size_t b0 = 0; b0 < n; b0 += kBlock) {
    const std::size_t len = std::min(n, b0 + kBlock) - b0;
    std::fill(s, s + len, 0.0);
    std::fill(q, q + len, 0.0);
    for (std::size_t k = 0; k <= kk; ++k) {
      const double* c =
          (k < kk ? d.imfs.col(static_cast<Eigen::Index>(k)).data() : d.residual.data()) + b0;
      Lanes e = energy[k];
      std::size_t r = 0;
      for (; r + 2 <= len; r += 2) {
        const double c0 = c[r], c1 = c[r + 1];
        const double t0 = c0 * c0, t1 = c1 * c1;
        s[r] += c0;
        s[r + 1] += c1;
        q[r] += t0;
        q[r + 1] += t1;
        e.a += t0;
        e.b += t1;
      }
      if (r < len) {
        const double t0 = c[r] * c[r];
        s[r] += c[r];
        q[r] += t0;
        e.a += t0;
      }
      energy[k] = e;
    }
    const double* xb = x.data() + b0;
    for (std::size_t r = 0; r < len; ++r) {
      const double dx = xb[r] - s[r];
      const double c2 = s[r] * s[r] - q[r], e2 = dx * dx, x2 = xb[r] * xb[r];
      double& ca = r % 2 == 0 ? cross.a : cross.b;
      double& ea = r % 2 == 0 ? err2.a : err2.b;
      double& xa = r % 2 == 0 ? ex.a : ex.b;
      ca += c2;
      ea += e2;
      xa += x2;
    }
  }
  double total = 0.0;
  for (const Lanes& e : energy) total += e.sum();
  for (std::size_t k = 0; k < kk; ++k) {
    d.stats[k].energy_share = total > 0.0 ? energy[k].sum() / total : 0.0;
  }
  const double exs = ex.sum();
  d.orthogonality_index = exs > 0.0 ? cross.sum() / exs : 0.0;
  d.energy_leak = exs > 0.0 ? total / exs : 0.0;
  // emd.m's io() needs each pair's |<c_j, c_k>|: the Gram matrix (one GEMM, K^2 n / 2).
  double pairs = 0.0;
  if (kk > 0 && exs > 0.0) {
    const Eigen::MatrixXd g = d.imfs.transpose() * d.imfs;
    const Eigen::VectorXd gr = d.imfs.transpose() * d.residual;
    for (Eigen::Index j = 0; j < g.cols(); ++j) {
      for (Eigen::Index k = 0; k < j; ++k) pairs += std::abs(g(k, j));
    }
    pairs += gr.cwiseAbs().sum();
  }
  d.orthogonality_emdm = exs > 0.0 ? pairs / exs : 0.0;  // 1/2 of the sum over ordered pairs
  d.non_imfs = 0;
  for (const ImfStats& st : d.stats) {
    const std::size_t e = st.maxima + st.minima, z = st.zero_crossings;
    d.non_imfs += static_cast<std::size_t>((e > z ? e - z : z - e) > 1);
  }
  const double err = std::sqrt(err2.sum());
  d.reconstruction_error = exs > 0.0 ? err / std::sqrt(exs) : err;
}

Decomposition assemble(std::span<const double> x, Eigen::MatrixXd&& imfs,
                       Eigen::VectorXd&& residual, std::vector<ImfStats> stats,
                       DecompositionStop stop) {
  Decomposition d;
  d.imfs = std::move(imfs);
  d.residual = std::move(residual);
  d.stats = std::move(stats);
  d.stop = stop;
  diagnose(x, d);
  return d;
}

Decomposition assemble(std::span<const double> x, const std::vector<double>& imfs, std::size_t k,
                       const std::vector<double>& residual, std::vector<ImfStats> stats,
                       DecompositionStop stop) {
  const auto n = static_cast<Eigen::Index>(x.size());
  const auto kk = static_cast<Eigen::Index>(k);
  return assemble(x, Eigen::MatrixXd(Eigen::Map<const Eigen::MatrixXd>(imfs.data(), n, kk)),
                  Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(residual.data(), n)),
                  std::move(stats), stop);
}

}  // namespace detail
}  // namespace sift::hht
