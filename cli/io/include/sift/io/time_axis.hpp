// SPDX-License-Identifier: GPL-2.0-or-later
// The one check of a time column (CSV and NPY alike): it must increase with uniform steps, and
// a --fs given with it must agree with the rate it states.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace sift::io {

/// What a time column states.
struct TimeAxis {
  double step = 0.0;         ///< s, (t_last - t_first) / (n - 1)
  double sample_rate = 0.0;  ///< Hz, 1 / step
  double start = 0.0;        ///< s, t_first
  double tolerance = 0.0;    ///< s, what one step may differ from `step` by
  /// s, what another statement of the rate (--fs, a side file) may differ from `step` by, as
  /// 1/rate: 1e-6 relative plus the rounding of the two end values spread over n - 1 steps.
  double rate_tolerance = 0.0;
};

/// The tolerance on one step of a time column whose values reach `max_abs_t` seconds:
/// 1e-6 relative to `step`, plus 4 ulps of max_abs_t. A time stored as a double carries up to
/// half an ulp of rounding (a second half ulp if the writer computed it as t0 + k*step), so a
/// step between two such values is uncertain by up to 2 ulps of |t|; Unix-epoch times
/// (1.7e9 s, ulp 2.4e-7 s) at 1 kHz need this, a relative tolerance alone refuses them.
[[nodiscard]] double time_step_tolerance(double step, double max_abs_t) noexcept;

/// Checks the time column `t` of `file` (named `column` in messages): at least two values, all
/// finite, strictly increasing, every step within time_step_tolerance() of the mean step
/// (t_last - t_first) / (n - 1), and time values fine enough to resolve a step. `row(i)` names
/// value i in messages ("line 17" for a CSV, "row 16" for an NPY). When `fs` is given it must
/// agree with the column's rate (the same tolerance, spread over the n - 1 steps). Throws Error
/// with a one-line message naming the file and the row of the first step that goes backwards,
/// else of the step that departs most from the mean.
[[nodiscard]] TimeAxis check_time_axis(std::span<const double> t, std::string_view file,
                                       std::string_view column,
                                       const std::function<std::string(std::size_t)>& row,
                                       std::optional<double> fs = std::nullopt);

}  // namespace sift::io
