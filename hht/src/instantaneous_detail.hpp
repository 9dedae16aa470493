// SPDX-License-Identifier: GPL-2.0-or-later
// Pieces shared by the instantaneous-frequency estimators: extrema refined by a local cosine,
// the envelope through the absolute extrema, zero crossings and the ordered critical points.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "sift/hht/options.hpp"

namespace sift::hht::detail {

/// An extremum or a zero crossing, at a fractional sample position.
struct CriticalPoint {
  double pos = 0.0;
  /// Quarter of the wave the point starts, with x ~ a cos(phase): 0 maximum (phase 0), 1 down
  /// crossing (pi/2), 2 minimum (pi), 3 up crossing (3 pi/2).
  int quarter = 0;
  double value = 0.0;  ///< the (refined) value at an extremum, 0 at a crossing
};

/// Extrema of x (maxima and minima merged in order, quarter 0 or 2). Strict extrema are moved
/// to the vertex of the cosine through the sample and its two neighbours (exact for a sampled
/// sinusoid); when no cosine fits (a maximum below zero, a cusp), to the parabola's vertex.
/// Plateaus stay at their middle.
[[nodiscard]] std::vector<CriticalPoint> refined_extrema(std::span<const double> x);

/// Zero crossings (quarter 1 down, 3 up), linearly interpolated between the samples of
/// opposite sign; a run of exact zeros between them crosses at its middle.
[[nodiscard]] std::vector<CriticalPoint> zero_crossings(std::span<const double> x);

/// Extrema and zero crossings merged by position.
[[nodiscard]] std::vector<CriticalPoint> critical_points(std::span<const double> x);

/// The envelope of |x|: the interpolant `kind` through (pos, |value|) of the extrema, with the
/// two extrema nearest each end mirrored about the end sample (zero slope there). No extrema:
/// the constant max |x|. Never below `floor` (> 0 when x is to be divided by it).
void abs_envelope(std::span<const double> x, const std::vector<CriticalPoint>& extrema, Spline kind,
                  double floor, std::vector<double>& out);

/// Wraps an angle into (-pi, pi].
[[nodiscard]] double wrap_angle(double a) noexcept;

}  // namespace sift::hht::detail
