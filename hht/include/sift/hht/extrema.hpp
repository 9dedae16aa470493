// SPDX-License-Identifier: GPL-2.0-or-later
// Local extrema and zero crossings, the first stage of sifting, exposed to be tested alone.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace sift::hht {

/// Strict local maxima and minima of a sampled signal. A flat run (plateau) between a rise and
/// a fall counts once, at its middle (a half-integer position for an even run). The first and
/// last samples are never extrema. Positions are in samples.
struct Extrema {
  std::vector<double> max_pos, max_val;
  std::vector<double> min_pos, min_val;
  std::size_t zero_crossings = 0;  ///< sign changes, zeros skipped (+0+ is none, +0- is one)
};

/// With `parabolic`, each strict extremum moves to the vertex of the parabola through it and
/// its two neighbours (|shift| <= 1/2 sample); plateaus are not refined.
[[nodiscard]] Extrema find_extrema(std::span<const double> x, bool parabolic = false);

}  // namespace sift::hht
