// SPDX-License-Identifier: GPL-2.0-or-later
#include "sift/sim/drive.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "check.hpp"
#include "check_text.hpp"

namespace sift::sim {

using detail::format_value;
using detail::require;
using detail::require_text;

namespace {

constexpr double kRpmToRad = 2.0 * std::numbers::pi / 60.0;

}  // namespace

void EngineSpeed::validate() const {
  constexpr const char* where = "sim::EngineSpeed";
  require(std::isfinite(rpm), where, "rpm", rpm, "is not finite");
  if (mode == SpeedMode::ramp) {
    require(std::isfinite(rpm_end), where, "rpm_end", rpm_end, "is not finite");
    require(ramp_end > ramp_start && std::isfinite(ramp_end) && std::isfinite(ramp_start), where,
            "ramp_end", ramp_end, "must exceed ramp_start = " + format_value(ramp_start));
  }
  if (mode == SpeedMode::table) {
    require_text(!table.empty(), "sim::EngineSpeed: table is empty");
    for (std::size_t i = 0; i < table.size(); ++i) {
      require_text(std::isfinite(table[i].first) && std::isfinite(table[i].second),
                   "sim::EngineSpeed: table[" + format_value(i) + "] is not finite");
      if (i > 0) {
        require(table[i].first > table[i - 1].first, where, "table[" + format_value(i) + "].time",
                table[i].first, "must increase");
      }
    }
  }
}

double EngineSpeed::omega(double t) const noexcept {
  switch (mode) {
    case SpeedMode::constant:
    case SpeedMode::state:
      return rpm * kRpmToRad;
    case SpeedMode::ramp: {
      if (t <= ramp_start) return rpm * kRpmToRad;
      if (t >= ramp_end) return rpm_end * kRpmToRad;
      return (rpm + (rpm_end - rpm) * (t - ramp_start) / (ramp_end - ramp_start)) * kRpmToRad;
    }
    case SpeedMode::table: {
      if (t <= table.front().first) return table.front().second * kRpmToRad;
      for (std::size_t i = 1; i < table.size(); ++i) {
        if (t < table[i].first) {
          const auto& [t0, r0] = table[i - 1];
          const auto& [t1, r1] = table[i];
          return (r0 + (r1 - r0) * (t - t0) / (t1 - t0)) * kRpmToRad;
        }
      }
      return table.back().second * kRpmToRad;
    }
  }
  return 0.0;
}

double EngineSpeed::alpha(double t) const noexcept {
  if (mode == SpeedMode::ramp) {
    if (t < ramp_start || t >= ramp_end) return 0.0;  // right limit at the corners
    return (rpm_end - rpm) * kRpmToRad / (ramp_end - ramp_start);
  }
  if (mode == SpeedMode::table) {
    for (std::size_t i = 1; i < table.size(); ++i) {
      if (t >= table[i - 1].first && t < table[i].first) {  // right limit at the corners
        return (table[i].second - table[i - 1].second) * kRpmToRad /
               (table[i].first - table[i - 1].first);
      }
    }
  }
  return 0.0;
}

double EngineSpeed::angle(double t) const noexcept {
  const double w0 = rpm * kRpmToRad;
  switch (mode) {
    case SpeedMode::constant:
    case SpeedMode::state:
      return w0 * t;
    case SpeedMode::ramp: {
      const double w1 = rpm_end * kRpmToRad;
      // ∫0^t ω: piecewise constant / linear / constant, valid for t < 0 too.
      if (t <= ramp_start) return w0 * t;
      const double tr = std::min(t, ramp_end) - ramp_start;
      const double alpha_r = (w1 - w0) / (ramp_end - ramp_start);
      double a = w0 * ramp_start + w0 * tr + 0.5 * alpha_r * tr * tr;
      if (t > ramp_end) a += w1 * (t - ramp_end);
      return a;
    }
    case SpeedMode::table: {
      // Integral from t = 0 of the piecewise linear table (constant beyond its ends).
      const auto integral_to = [&](double x) {
        double a = 0.0;
        double prev_t = std::min(x, table.front().first);
        a += table.front().second * kRpmToRad * prev_t;  // constant part before the table
        for (std::size_t i = 1; i < table.size() && table[i - 1].first < x; ++i) {
          const double t0 = table[i - 1].first;
          const double t1 = std::min(table[i].first, x);
          const double w_a = table[i - 1].second * kRpmToRad;
          const double w_t1 = omega(t1);
          a += 0.5 * (w_a + w_t1) * (t1 - t0);
        }
        if (x > table.back().first) a += table.back().second * kRpmToRad * (x - table.back().first);
        return a;
      };
      return integral_to(t) - integral_to(0.0);
    }
  }
  return 0.0;
}

void Drive::validate() const {
  constexpr const char* where = "sim::Drive";
  require_text(!engine_node.empty(), "sim::Drive: engine_node is empty");
  speed.validate();
  require(std::isfinite(torque.mean), where, "torque.mean", torque.mean, "is not finite");
  for (std::size_t i = 0; i < torque.harmonics.size(); ++i) {
    const auto& h = torque.harmonics[i];
    const std::string harmonic = "torque.harmonics[" + format_value(i) + "]";
    require(h.order > 0.0 && std::isfinite(h.order), where, harmonic + ".order", h.order,
            "not in (0, inf)");
    require(h.amplitude >= 0.0 && std::isfinite(h.amplitude), where, harmonic + ".amplitude",
            h.amplitude, "not in [0, inf)");
  }
  if (road_mode != RoadLoadMode::none) {
    require_text(!wheel_node.empty(), "sim::Drive: wheel_node is empty");
    road.validate();
  }
}

}  // namespace sift::sim
