// SPDX-License-Identifier: GPL-2.0-or-later
// The envelope interpolants, exposed to be tested and used alone.
#pragma once

#include <span>
#include <vector>

#include "sift/hht/options.hpp"

namespace sift::hht {

/// Values at `query` of the interpolant of kind `kind` through the knots (t, v). t must be
/// strictly increasing and finite, t and v of equal size >= 1 (std::invalid_argument
/// otherwise). Outside [t.front(), t.back()] the end pieces are extended. With 1 knot the
/// interpolant is constant, with 2 linear; not-a-knot through 3 knots is their parabola.
[[nodiscard]] std::vector<double> interpolate(Spline kind, std::span<const double> t,
                                              std::span<const double> v,
                                              std::span<const double> query);

}  // namespace sift::hht
