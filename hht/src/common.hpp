// SPDX-License-Identifier: GPL-2.0-or-later
// Pieces shared by the public entry points: input checks and the final diagnostics.
#pragma once

#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include "sift/hht/decomposition.hpp"

namespace sift::hht::detail {

/// Throws std::invalid_argument "<fn>: x[i] = nan is not finite" for the first bad sample.
void check_finite(std::span<const double> x, std::string_view fn);

/// Moves `imfs` (k columns of n, column-major) and `residual` into a Decomposition and fills
/// the per-IMF energy shares and the global diagnostics against the input x.
[[nodiscard]] Decomposition assemble(std::span<const double> x, const std::vector<double>& imfs,
                                     std::size_t k, const std::vector<double>& residual,
                                     std::vector<ImfStats> stats, DecompositionStop stop);

/// The same with the IMFs (n x k) and the residue moved in, without copies.
[[nodiscard]] Decomposition assemble(std::span<const double> x, Eigen::MatrixXd&& imfs,
                                     Eigen::VectorXd&& residual, std::vector<ImfStats> stats,
                                     DecompositionStop stop);

/// Fills the per-IMF energy shares, the orthogonality index and the reconstruction error of
/// d against the input x, in one O(K n) pass.
void diagnose(std::span<const double> x, Decomposition& d);

/// Population standard deviation (divides by n); 0 for n == 0.
[[nodiscard]] double population_std(const double* x, std::size_t n) noexcept;

}  // namespace sift::hht::detail
