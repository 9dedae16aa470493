// SPDX-License-Identifier: GPL-2.0-or-later
// Sifting: one IMF out of a residue, and the plain EMD loop over IMFs, on a preallocated
// workspace (nothing is allocated once the workspace exists).
#pragma once

#include <cstddef>
#include <vector>

#include "boundary.hpp"
#include "extrema.hpp"
#include "sift/hht/decomposition.hpp"
#include "sift/hht/options.hpp"
#include "spline.hpp"

namespace sift::hht::detail {

/// Everything one sifting thread needs for signals of length n.
struct Workspace {
  Workspace(std::size_t n, const EmdOptions& opts);
  std::size_t n;
  std::vector<double> h0, h1;  ///< ping-pong buffers of the candidate IMF
  KnotBuffer upper, lower;
  PiecewiseCubic upper_env, lower_env;
};

/// Outcome of sifting one IMF.
struct SiftResult {
  bool extracted = false;  ///< false: the input had too few extrema; `imf` is untouched
  ImfStats stats;
};

/// Sifts r[0..n) into an IMF written to imf[0..n) (imf may not alias r).
SiftResult sift_imf(const double* r, double* imf, Workspace& ws, const EmdOptions& opts);

/// The automatic IMF count for n samples: floor(log2 n) - 1, 0 for n <= 3.
[[nodiscard]] std::size_t auto_imf_count(std::size_t n) noexcept;
/// max_imfs resolved for n samples (0 -> automatic; kUnlimitedImfs stays).
[[nodiscard]] std::size_t imf_cap(std::size_t n, std::size_t max_imfs) noexcept;

/// Plain EMD of x[0..n) into at most `cap` IMFs. `imfs` grows by n per IMF (column-major);
/// `residual` (n) receives the residue. Returns why it stopped.
DecompositionStop decompose(const double* x, std::size_t n, std::size_t cap, const EmdOptions& opts,
                            Workspace& ws, std::vector<double>& imfs, double* residual,
                            std::vector<ImfStats>& stats);

/// Whether the residue r[0..n) ends the decomposition before another IMF; `energy_x` is
/// sum x^2 of the input. Returns true and sets `why` when it does.
bool residue_ends(const double* r, std::size_t n, const EmdOptions& opts, double energy_x,
                  DecompositionStop& why) noexcept;

[[nodiscard]] double sum_squares(const double* x, std::size_t n) noexcept;

}  // namespace sift::hht::detail
