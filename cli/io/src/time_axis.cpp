// SPDX-License-Identifier: GPL-2.0-or-later
#include "sift/io/time_axis.hpp"

#include <fmt/core.h>

#include <cmath>
#include <limits>

#include "sift/io/error.hpp"
#include "sift/io/quote.hpp"

namespace sift::io {

double time_step_tolerance(double step, double max_abs_t) noexcept {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  return 1e-6 * step + 4.0 * eps * max_abs_t;
}

TimeAxis check_time_axis(std::span<const double> t, std::string_view file, std::string_view column,
                         const std::function<std::string(std::size_t)>& row,
                         std::optional<double> fs) {
  const std::string where = printable(file);
  const std::string name = io::quoted(column);
  if (t.size() < 2) {
    throw Error(
        fmt::format("{}: one row only: a time column needs two rows to give a sample rate", where));
  }
  double max_abs = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i])) {
      throw Error(fmt::format("{}: {}: time column {} holds {}; times must be finite numbers",
                              where, row(i), name, t[i]));
    }
    max_abs = std::max(max_abs, std::abs(t[i]));
  }
  TimeAxis axis;
  axis.start = t.front();
  axis.step = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  if (!(axis.step > 0.0) || !std::isfinite(axis.step)) {
    throw Error(fmt::format("{}: time column {} does not increase", where, name));
  }
  axis.tolerance = time_step_tolerance(axis.step, max_abs);
  if (axis.tolerance >= 0.5 * axis.step) {
    throw Error(fmt::format(
        "{}: time column {}: times near {:.9g} s are stored with a rounding of about {:.2g} s, "
        "too coarse for steps of {:.9g} s; store times relative to the start",
        where, name, max_abs, std::numeric_limits<double>::epsilon() * max_abs, axis.step));
  }
  // The first step that goes backwards, else the step that departs most from the mean: one
  // late sample shifts the mean of a short record, so the first step out of tolerance may be
  // an innocent one.
  std::size_t worst = 0;
  double worst_departure = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double step = t[i] - t[i - 1];
    if (!(step > 0.0)) {
      throw Error(
          fmt::format("{}: {}: time column {} goes from {:.17g} to {:.17g} s; times must increase",
                      where, row(i), name, t[i - 1], t[i]));
    }
    const double departure = std::abs(step - axis.step);
    if (departure > axis.tolerance && departure > worst_departure) {
      worst = i;
      worst_departure = departure;
    }
  }
  if (worst > 0) {
    throw Error(fmt::format(
        "{}: {}: time step {:.9g} s differs from the mean step {:.9g} s by more than "
        "{:.2g} s (1e-6 relative, plus the rounding of times near {:.9g} s); the samples "
        "must be uniformly spaced (resample first)",
        where, row(worst), t[worst] - t[worst - 1], axis.step, axis.tolerance, max_abs));
  }
  axis.sample_rate = 1.0 / axis.step;
  // The mean step is known to within the rounding of the two end values over n - 1 steps.
  axis.rate_tolerance = time_step_tolerance(axis.step, max_abs / static_cast<double>(t.size() - 1));
  if (fs) {
    if (!(std::abs(1.0 / *fs - axis.step) <= axis.rate_tolerance)) {
      throw Error(
          fmt::format("{}: --fs {} Hz disagrees with the time column's {:.9g} Hz; drop --fs", where,
                      *fs, axis.sample_rate));
    }
  }
  return axis;
}

}  // namespace sift::io
