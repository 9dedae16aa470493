// SPDX-License-Identifier: GPL-2.0-or-later
#include "sift/sim/road_load.hpp"

#include <cmath>
#include <numbers>

#include "check.hpp"

namespace sift::sim {

void RoadLoad::validate() const {
  constexpr const char* where = "sim::RoadLoad";
  detail::require(rolling_coefficient >= 0.0 && rolling_coefficient < 1.0, where,
                  "rolling_coefficient", rolling_coefficient, "not in [0, 1)");
  detail::require(vehicle_mass > 0.0 && std::isfinite(vehicle_mass), where, "vehicle_mass",
                  vehicle_mass, "not in (0, inf)");
  detail::require(gravity > 0.0 && std::isfinite(gravity), where, "gravity", gravity,
                  "not in (0, inf)");
  detail::require(std::abs(slope) < std::numbers::pi / 2, where, "slope", slope,
                  "not in (-pi/2, pi/2)");
  detail::require(drag_coefficient >= 0.0 && std::isfinite(drag_coefficient), where,
                  "drag_coefficient", drag_coefficient, "not in [0, inf)");
  detail::require(air_density >= 0.0 && std::isfinite(air_density), where, "air_density",
                  air_density, "not in [0, inf)");
  detail::require(frontal_area >= 0.0 && std::isfinite(frontal_area), where, "frontal_area",
                  frontal_area, "not in [0, inf)");
  detail::require(rolling_radius > 0.0 && std::isfinite(rolling_radius), where, "rolling_radius",
                  rolling_radius, "not in (0, inf)");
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
