// SPDX-License-Identifier: GPL-2.0-or-later
#include "sift/plot/ticks.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sift::plot {

double nice_step(double raw) {
  if (!(raw > 0.0) || !std::isfinite(raw)) {
    throw std::invalid_argument(fmt::format("plot::nice_step: raw = {} not in (0, inf)", raw));
  }
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / decade;  // in [1, 10)
  // A little tolerance so that raw = 0.2 (m = 1.9999999) gives 0.2, not 0.5.
  constexpr double kTol = 1e-9;
  if (m <= 1.0 + kTol) return decade;
  if (m <= 2.0 + kTol) return 2.0 * decade;
  if (m <= 5.0 + kTol) return 5.0 * decade;
  return 10.0 * decade;
}

std::vector<double> linear_ticks(double lo, double hi, double target) {
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) {
    throw std::invalid_argument(
        fmt::format("plot::linear_ticks: range [{}, {}] is empty or not finite", lo, hi));
  }
  // The 1-2-5 step at or above the raw step, or the one below it, whichever gives a tick
  // count closer to the target (on a ratio scale).
  const double want = std::max(target, 1.0);
  const double up = nice_step((hi - lo) / want);
  const double mant = up / std::pow(10.0, std::floor(std::log10(up) + 1e-9));
  const double down = mant < 3.0 ? up / 2.0 : up * 0.4;  // 1 -> 0.5, 2 -> 1, 5 -> 2
  const double n_up = std::floor((hi - lo) / up);
  const double n_down = std::floor((hi - lo) / down);
  const double step = std::abs(std::log(std::max(n_down, 1.0) / want)) <
                              std::abs(std::log(std::max(n_up, 1.0) / want))
                          ? down
                          : up;
  const double eps = 1e-9 * (hi - lo);
  std::vector<double> ticks;
  const double first = std::ceil((lo - eps) / step);
  for (double k = first;; k += 1.0) {
    double v = k * step;
    if (v > hi + eps) break;
    if (std::abs(v) < 1e-12 * step) v = 0.0;  // no "-0"
    ticks.push_back(v);
    if (ticks.size() > 1000) break;  // cannot happen with target <= 1000; a guard
  }
  return ticks;
}

std::vector<double> log_ticks(double lo, double hi, double target) {
  if (!(lo > 0.0) || !(hi > lo) || !std::isfinite(hi)) {
    throw std::invalid_argument(
        fmt::format("plot::log_ticks: range [{}, {}] must satisfy 0 < lo < hi", lo, hi));
  }
  const double llo = std::log10(lo);
  const double lhi = std::log10(hi);
  constexpr double kEps = 1e-9;
  const double first = std::ceil(llo - kEps);
  const double last = std::floor(lhi + kEps);
  const double decades = last - first + 1.0;  // decade ticks inside the range
  if (decades < 1.0 || lhi - llo < 1.0) return linear_ticks(lo, hi, target);
  const double every = std::max(1.0, std::ceil(decades / std::max(target, 1.0)));
  std::vector<double> ticks;
  for (double e = first; e <= last; e += every) {
    const double d = std::pow(10.0, e);
    ticks.push_back(d);
    if (decades < 3.0 && target >= 2.0 * decades) {
      for (double m : {2.0, 5.0}) {
        const double v = m * d;
        if (v <= hi * (1.0 + kEps)) ticks.push_back(v);
      }
    }
  }
  if (decades < 3.0 && target >= 2.0 * decades) {
    // 2 and 5 below the first decade tick
    for (double m : {2.0, 5.0}) {
      const double v = m * std::pow(10.0, first - 1.0);
      if (v >= lo * (1.0 - kEps)) ticks.push_back(v);
    }
  }
  std::sort(ticks.begin(), ticks.end());
  return ticks;
}

std::vector<double> log_minor_ticks(double lo, double hi, const std::vector<double>& major) {
  std::vector<double> minor;
  if (!(lo > 0.0) || !(hi > lo)) return minor;
  const double first = std::floor(std::log10(lo));
  const double last = std::ceil(std::log10(hi));
  if (last - first > 12.0) return minor;  // too dense to be useful
  for (double e = first; e <= last; e += 1.0) {
    const double d = std::pow(10.0, e);
    for (int m = 1; m <= 9; ++m) {
      const double v = m * d;
      if (v < lo || v > hi) continue;
      const bool is_major = std::any_of(major.begin(), major.end(),
                                        [&](double t) { return std::abs(t - v) <= 1e-9 * v; });
      if (!is_major) minor.push_back(v);
    }
  }
  return minor;
}

std::vector<std::string> tick_labels(const std::vector<double>& ticks) {
  std::vector<std::string> labels;
  labels.reserve(ticks.size());
  if (ticks.empty()) return labels;
  double max_abs = 0.0;
  for (double t : ticks) max_abs = std::max(max_abs, std::abs(t));
  // Smallest spacing decides the decimals; a single tick uses its own magnitude.
  double spacing = 0.0;
  for (std::size_t i = 1; i < ticks.size(); ++i) {
    const double d = ticks[i] - ticks[i - 1];
    if (d > 0.0 && (spacing == 0.0 || d < spacing)) spacing = d;
  }
  if (spacing == 0.0) spacing = max_abs > 0.0 ? max_abs : 1.0;
  const bool scientific = max_abs >= 1e6 || (max_abs > 0.0 && max_abs < 1e-3);
  int decimals = 0;
  if (!scientific) {
    // Decimals so that every tick prints exactly: each must be a whole multiple of 10^-d.
    for (decimals = 0; decimals < 6; ++decimals) {
      const double scale = std::pow(10.0, decimals);
      const bool exact = std::all_of(ticks.begin(), ticks.end(), [&](double t) {
        const double s = t * scale;
        return std::abs(s - std::round(s)) <= 1e-6 * std::max(1.0, std::abs(s));
      });
      if (exact && std::pow(10.0, -decimals) <= spacing * (1.0 + 1e-9)) break;
    }
  }
  for (double t : ticks) {
    std::string s = scientific ? fmt::format("{:.0e}", t) : fmt::format("{:.{}f}", t, decimals);
    if (scientific) {
      // Keep the mantissa exact when it is not a single digit (2.5e-04).
      const std::string two = fmt::format("{:.1e}", t);
      if (std::abs(std::stod(s) - t) > 1e-9 * std::abs(t)) s = two;
    }
    if (!s.empty() && s[0] == '-') s = "\u2212" + s.substr(1);  // U+2212 MINUS SIGN
    labels.push_back(std::move(s));
  }
  return labels;
}

std::vector<double> axis_ticks(AxisScale scale, double lo, double hi, double target) {
  return scale == AxisScale::log ? log_ticks(lo, hi, target) : linear_ticks(lo, hi, target);
}

}  // namespace sift::plot
