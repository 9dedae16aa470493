// SPDX-License-Identifier: GPL-2.0-or-later
// What drives a network in time: the engine torque (Eq. 13), the engine speed used for the
// excitation, and the road load (Eq. 14).
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sift/sim/road_load.hpp"

namespace sift::sim {

/// One engine harmonic: amplitude·T_E0·sin(order·phase).
struct Harmonic {
  double order = 2.0;      ///< (0, inf)
  double amplitude = 1.8;  ///< fraction of the mean torque, [0, inf)
};

/// Phase of the harmonics. `physical`: order × the integrated engine angle. `paper_literal`:
/// sin(order·ω(t)·t) as Eq. 13 is printed (wrong when the speed varies: its instantaneous
/// frequency is order·(ω + t·dω/dt)).
enum class ExcitationPhase { physical, paper_literal };

/// "physical", "paper_literal" (also parsed: "paper-literal"); parse_excitation_phase() is its
/// inverse and throws std::invalid_argument listing the names.
[[nodiscard]] std::string to_string(ExcitationPhase v);
[[nodiscard]] ExcitationPhase parse_excitation_phase(std::string_view name);

struct EngineTorque {
  double mean = 100.0;  ///< T_E0, N·m
  std::vector<Harmonic> harmonics{{2.0, 1.8}, {4.0, 0.7}};
  ExcitationPhase phase = ExcitationPhase::physical;
};

/// How the engine speed is known. `constant`, `ramp` and `table` prescribe the speed that sets
/// the excitation phase, the absorber tuning and the balancing road load (the engine inertia
/// still moves freely under the torques, as in the paper); `state` takes the engine DOF's own
/// angle and speed.
enum class SpeedMode { constant, ramp, table, state };

/// "constant", "ramp", "table", "state"; parse_speed_mode() is its inverse and throws
/// std::invalid_argument listing the names.
[[nodiscard]] std::string to_string(SpeedMode v);
[[nodiscard]] SpeedMode parse_speed_mode(std::string_view name);

struct EngineSpeed {
  SpeedMode mode = SpeedMode::constant;
  double rpm = 1500.0;      ///< constant speed, start of the ramp, initial speed of `state`
  double rpm_end = 4500.0;  ///< end of the ramp
  double ramp_start = 0.0;  ///< s
  double ramp_end = 30.0;   ///< s, > ramp_start
  std::vector<std::pair<double, double>> table{};  ///< (t s, rpm), t increasing
  void validate() const;
  /// Prescribed speed (rad/s), its angle ∫ω dt from t = 0 (rad) and its derivative (rad/s²).
  [[nodiscard]] double omega(double t) const noexcept;
  [[nodiscard]] double angle(double t) const noexcept;
  [[nodiscard]] double alpha(double t) const noexcept;
};

/// Road load: none; Eq. 14 with the wheel speed; or `balance`, a torque that makes the rigid
/// drivetrain follow the prescribed engine speed exactly under the mean engine torque (the
/// paper's "vehicle resistance ... to balance the mean output torque").
enum class RoadLoadMode { none, eq14, balance };

/// "none", "eq14", "balance"; parse_road_load_mode() is its inverse and throws
/// std::invalid_argument listing the names.
[[nodiscard]] std::string to_string(RoadLoadMode v);
[[nodiscard]] RoadLoadMode parse_road_load_mode(std::string_view name);

struct Drive {
  std::string engine_node = "J1";
  std::string wheel_node = "J6";
  EngineTorque torque;
  EngineSpeed speed;
  RoadLoadMode road_mode = RoadLoadMode::balance;
  RoadLoad road;
  void validate() const;
};

}  // namespace sift::sim
