// SPDX-License-Identifier: GPL-2.0-or-later
// Extrema search on raw buffers, the inner stage of sifting: one branch-free pass that finds
// maxima, minima (plateaus at their middle) and zero crossings.
#pragma once

#include <cstddef>

namespace sift::hht::detail {

struct ExtremaCounts {
  std::size_t maxima = 0;
  std::size_t minima = 0;
  std::size_t zero_crossings = 0;
  [[nodiscard]] std::size_t extrema() const noexcept { return maxima + minima; }
  /// Enough extrema for both envelopes: at least one of each kind and three in all.
  [[nodiscard]] bool siftable() const noexcept {
    return maxima >= 1 && minima >= 1 && maxima + minima >= 3;
  }
};

/// Output arrays for find_extrema. Each must hold n / 2 + 2 entries: the search writes one
/// slot past the last extremum it keeps.
struct ExtremaOut {
  double* max_t;
  double* max_v;
  double* min_t;
  double* min_v;
};

/// Extrema and zero crossings of x[0..n). Positions in samples.
ExtremaCounts find_extrema(const double* x, std::size_t n, const ExtremaOut& out) noexcept;

/// Counts only (no output arrays).
ExtremaCounts count_extrema(const double* x, std::size_t n) noexcept;

/// Moves each strict extremum at an integer position to the vertex of the parabola through it
/// and its neighbours; plateau middles are left alone.
void refine_parabolic(const double* x, std::size_t n, double* t, double* v,
                      std::size_t count) noexcept;

}  // namespace sift::hht::detail
