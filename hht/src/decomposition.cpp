// SPDX-License-Identifier: GPL-2.0-or-later
#include <cmath>
#include <stdexcept>
#include <string>

#include "common.hpp"
#include "extrema.hpp"

namespace sift::hht {

std::string_view to_string(SiftStop s) noexcept {
  switch (s) {
    case SiftStop::fixed:
      return "fixed";
    case SiftStop::s_number:
      return "s_number";
    case SiftStop::cauchy_sd:
      return "cauchy_sd";
    case SiftStop::rilling:
      return "rilling";
    case SiftStop::max_siftings:
      return "max_siftings";
    case SiftStop::few_extrema:
      return "few_extrema";
  }
  return "unknown";
}

std::string_view to_string(DecompositionStop s) noexcept {
  switch (s) {
    case DecompositionStop::too_few_samples:
      return "too_few_samples";
    case DecompositionStop::max_imfs:
      return "max_imfs";
    case DecompositionStop::few_extrema:
      return "few_extrema";
    case DecompositionStop::energy_ratio:
      return "energy_ratio";
  }
  return "unknown";
}

std::span<const double> Decomposition::imf(std::size_t k) const {
  if (k >= size()) {
    throw std::invalid_argument("hht::Decomposition::imf: k = " + std::to_string(k) +
                                " not in [0, " + std::to_string(size()) + ")");
  }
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
      throw std::invalid_argument(std::string(fn) + ": x[" + std::to_string(i) + "] = " +
                                  (std::isnan(x[i]) ? "nan" : (x[i] > 0 ? "inf" : "-inf")) +
                                  " is not finite (the input must be finite)");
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

Decomposition assemble(std::span<const double> x, const std::vector<double>& imfs, std::size_t k,
                       const std::vector<double>& residual, std::vector<ImfStats> stats,
                       DecompositionStop stop) {
  const auto n = static_cast<Eigen::Index>(x.size());
  const auto kk = static_cast<Eigen::Index>(k);
  Decomposition d;
  d.imfs = Eigen::Map<const Eigen::MatrixXd>(imfs.data(), n, kk);
  d.residual = Eigen::Map<const Eigen::VectorXd>(residual.data(), n);
  d.stats = std::move(stats);
  d.stop = stop;
  // Gram matrix of [imfs, residual]: energies on the diagonal, cross terms off it.
  Eigen::MatrixXd all(n, kk + 1);
  all.leftCols(kk) = d.imfs;
  all.col(kk) = d.residual;
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(kk + 1, kk + 1);
  gram.selfadjointView<Eigen::Lower>().rankUpdate(all.transpose());
  gram = gram.selfadjointView<Eigen::Lower>();
  const double total = gram.trace();
  const Eigen::Map<const Eigen::VectorXd> xv(x.data(), n);
  const double ex = xv.squaredNorm();
  for (Eigen::Index j = 0; j < kk; ++j) {
    ImfStats& s = d.stats[static_cast<std::size_t>(j)];
    s.energy_share = total > 0.0 ? gram(j, j) / total : 0.0;
  }
  d.orthogonality_index = ex > 0.0 ? (gram.sum() - total) / ex : 0.0;
  const double err = (xv - all.rowwise().sum()).norm();
  d.reconstruction_error = ex > 0.0 ? err / std::sqrt(ex) : err;
  return d;
}

}  // namespace detail
}  // namespace sift::hht
