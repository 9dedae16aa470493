// SPDX-License-Identifier: GPL-2.0-or-later
#pragma once

namespace sift::sim {

/// Vehicle resistance of the paper's Eq. 14 (Table 3 defaults), referred to the wheel axle.
///
///   T_V = (C_R m g cos(phi) + m g sin(phi) + 0.5 C_D rho A_V (omega6 r_T)^2) r_T
///
/// The print has the wheel *angle* theta6 in the aerodynamic term; the physically meaningful
/// quantity is the wheel speed omega6 = dtheta6/dt (vehicle speed v = omega6 r_T), used here.
struct RoadLoad {
  double rolling_coefficient = 0.018;  ///< C_R, [0, 1)
  double vehicle_mass = 1780.0;        ///< m_V, kg, (0, inf)
  double gravity = 9.8;                ///< g, m/s^2, (0, inf)
  double slope = 0.0;                  ///< phi, rad, (-pi/2, pi/2)
  double drag_coefficient = 0.3;       ///< C_D, [0, inf)
  double air_density = 1.29;           ///< rho, kg/m^3, [0, inf)
  double frontal_area = 2.53;          ///< A_V, m^2, [0, inf)
  double rolling_radius = 0.317;       ///< r_T, m, (0, inf)

  /// Throws std::invalid_argument naming the first field out of its range.
  void validate() const;
  /// Resisting torque at the wheel, N·m, for wheel speed omega6 (rad/s). The aerodynamic
  /// term opposes motion in either direction: it is taken as omega6·|omega6|.
  [[nodiscard]] double torque(double wheel_speed) const noexcept;
  /// d torque / d omega6, for the analytic Jacobian.
  [[nodiscard]] double dtorque_dspeed(double wheel_speed) const noexcept;
};

}  // namespace sift::sim
