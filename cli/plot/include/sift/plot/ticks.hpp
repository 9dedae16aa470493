// SPDX-License-Identifier: GPL-2.0-or-later
// Axis ticks: "nice" values in 1-2-5 steps for linear axes, decades (with 2 and 5 between
// them when the axis spans few decades) for log axes, and their labels.
#pragma once

#include <string>
#include <vector>

namespace sift::plot {

enum class AxisScale { linear, log };

/// The smallest step of the form {1, 2, 5} x 10^k that is >= `raw` (> 0).
[[nodiscard]] double nice_step(double raw);

/// Major ticks on a linear axis [lo, hi]: multiples of nice_step((hi - lo) / target) inside
/// the range (ends included to a relative 1e-9). `target` in [1, inf) is the wanted count.
[[nodiscard]] std::vector<double> linear_ticks(double lo, double hi, double target);

/// Major ticks on a log axis [lo, hi] (0 < lo < hi): every decade, or every 2nd, 3rd ...
/// decade when there are more than `target`; with 2 and 5 added when fewer than 3 decades
/// are visible; linear_ticks when the range is under one decade.
[[nodiscard]] std::vector<double> log_ticks(double lo, double hi, double target);

/// Minor ticks of a log axis: 2..9 x 10^k inside [lo, hi] that are not major ticks.
[[nodiscard]] std::vector<double> log_minor_ticks(double lo, double hi,
                                                  const std::vector<double>& major);

/// Labels for a set of ticks, all with the same number of decimals (enough to tell
/// neighbours apart), a true minus sign, and powers of ten as "1e+06" when the values are
/// huge or tiny.
[[nodiscard]] std::vector<std::string> tick_labels(const std::vector<double>& ticks);

/// Ticks for either scale.
[[nodiscard]] std::vector<double> axis_ticks(AxisScale scale, double lo, double hi, double target);

}  // namespace sift::plot
