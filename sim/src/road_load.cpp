// SPDX-License-Identifier: GPL-2.0-or-later
#include "sift/sim/road_load.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace sift::sim {
namespace {

void require(bool ok, const char* field, double value, const char* range) {
  if (!ok) {
    throw std::invalid_argument(std::string("sim::RoadLoad: ") + field + " = " +
                                std::to_string(value) + " not in " + range);
  }
}

}  // namespace

void RoadLoad::validate() const {
  require(rolling_coefficient >= 0.0 && rolling_coefficient < 1.0, "rolling_coefficient",
          rolling_coefficient, "[0, 1)");
  require(vehicle_mass > 0.0 && std::isfinite(vehicle_mass), "vehicle_mass", vehicle_mass,
          "(0, inf)");
  require(gravity > 0.0 && std::isfinite(gravity), "gravity", gravity, "(0, inf)");
  require(std::abs(slope) < std::numbers::pi / 2, "slope", slope, "(-pi/2, pi/2)");
  require(drag_coefficient >= 0.0 && std::isfinite(drag_coefficient), "drag_coefficient",
          drag_coefficient, "[0, inf)");
  require(air_density >= 0.0 && std::isfinite(air_density), "air_density", air_density, "[0, inf)");
  require(frontal_area >= 0.0 && std::isfinite(frontal_area), "frontal_area", frontal_area,
          "[0, inf)");
  require(rolling_radius > 0.0 && std::isfinite(rolling_radius), "rolling_radius", rolling_radius,
          "(0, inf)");
}

double RoadLoad::torque(double wheel_speed) const noexcept {
  const double grade =
      vehicle_mass * gravity * (rolling_coefficient * std::cos(slope) + std::sin(slope));
  const double v = wheel_speed * rolling_radius;
  const double aero = 0.5 * drag_coefficient * air_density * frontal_area * v * std::abs(v);
  return (grade + aero) * rolling_radius;
}

double RoadLoad::dtorque_dspeed(double wheel_speed) const noexcept {
  const double r = rolling_radius;
  return drag_coefficient * air_density * frontal_area * std::abs(wheel_speed) * r * r * r;
}

}  // namespace sift::sim
