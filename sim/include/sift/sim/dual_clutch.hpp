// SPDX-License-Identifier: GPL-2.0-or-later
// The paper's dual lay-shaft DCT powertrain (Gao, Walker, Liu, Zhou, Xiang: Table 1-3) built
// on the general network: the six-DOF model per gear (Eq. 1) and the dual-clutch network used
// for shifts, plus the scenarios (steady, sweep, single shift, sequence 1 -> 6).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sift/sim/drive.hpp"
#include "sift/sim/network.hpp"
#include "sift/sim/simulate.hpp"

namespace sift::sim::dual_clutch {

/// i1 (gearbox), i2 (active lay shaft to differential), i3 (idle lay shaft to differential).
struct GearRatios {
  double i1 = 1.0, i2 = 1.0, i3 = 1.0;
};

/// Friction data shared by both clutches and the pressure levels of a shift (Fig. 10).
struct ClutchData {
  double friction_coefficient = 0.30;  ///< μ (dry)
  double area = 0.0251;                ///< m², π(0.12² − 0.08²)
  double mean_radius = 0.10;           ///< m
  int surfaces = 2;
  double hub_inertia = 0.005;    ///< kg·m², each clutch hub/input shaft end
  double pressure_full = 5.0e5;  ///< Pa, clamp pressure of an engaged clutch (753 N·m)
  double pressure_fill = 1.5e5;  ///< Pa, on-coming level at the end of the torque phase
  double torque_phase = 0.3;     ///< s, off-going falls to 0 while on-coming rises to fill
  double inertia_phase = 0.5;    ///< s, on-coming held at fill (slip closes)
  double apply_ramp = 0.3;       ///< s, on-coming then ramps to full
};

struct Parameters {
  // Table 1
  double J1 = 0.40, J2 = 0.40, J3A = 0.0145, J3B = 0.0075, J4 = 0.01, J5A = 0.03, J5B = 1.2,
         J5C = 0.01, J6 = 100.0;
  double K1 = 1.0e4, K2 = 2.0e4, K3 = 1.0e5, K4 = 1.0e5, K5 = 2.0e3;
  double C1 = 20.0, C2 = 50.0;
  std::vector<GearRatios> gears{{3.46, 4.12, 3.04}, {2.05, 4.12, 3.04}, {1.30, 4.12, 3.04},
                                {0.90, 4.12, 3.04}, {0.91, 3.04, 4.12}, {0.76, 3.04, 4.12}};
  ClutchData clutch;
  EngineTorque engine;  ///< T_E0 = 100 N·m, orders 2 and 4 at 1.8 and 0.7
  RoadLoad road;        ///< Table 3
  Absorber absorber;    ///< J_A = 0.08, c_A = 1.23; node empty = no absorber
  void validate() const;
  /// 1-based gear; throws std::invalid_argument when out of range.
  [[nodiscard]] const GearRatios& gear(int g) const;
};

/// The six-DOF model of Eq. 1 in gear g: nodes J1, J2, J3A (meshed to J3B by i1), J3B, J4,
/// J5A (meshed to J5B by i2, `paper_linear`), J5B, J5C (meshed by i3), J6; shafts K1..K5 with
/// C1 on K1 and C2 on K5; plus `absorber` if its node is set.
[[nodiscard]] Network gear_network(const Parameters& p, int gear);

/// The dual-clutch network for a shift between `from` and `to` (one odd, one even gear):
/// J1 –K1,C1– J2 ⇒ clutch_odd ⇒ H_odd –K2– J3A_odd ≡(i1) lay shaft, and likewise for the even
/// side; gears 1-4 sit on lay shaft J3B (–K3– J5A ≡ 4.12 J5B), gears 5-6 on lay shaft J4
/// (–K4– J5C ≡ 3.04 J5B); J5B –K5,C2– J6. The clutch of `from` is locked with full pressure;
/// `shift_time` starts the torque phase (Fig. 10 profiles); no shift if it is empty.
[[nodiscard]] Network shift_network(const Parameters& p, int from, int to,
                                    std::optional<double> shift_time);

/// A Drive from the configuration: p.engine's torque on J1, p.road's coefficients with the
/// balancing road load on J6, the engine speed constant at `rpm`.
[[nodiscard]] Drive drive(const Parameters& p, double rpm);

/// What simulate() needs for one run.
struct Scenario {
  Network network;
  Drive drive;
  SolverOptions options;
};

/// An engine sweep in one gear (section 5): the prescribed engine speed ramps linearly from
/// `rpm_from` at t = 0 to `rpm_to` at t = duration; output at `output_rate`; p.absorber is on
/// when its node is set.
[[nodiscard]] Scenario sweep(const Parameters& p, int gear, double rpm_from, double rpm_to,
                             double duration, double output_rate);

/// Total duration of one shift (torque phase + inertia phase + apply ramp), s.
[[nodiscard]] double shift_duration(const Parameters& p) noexcept;

/// A shift sequence through `gears` (consecutive entries one odd, one even): shift k starts at
/// shift_times[k] (one per shift, increasing, at least shift_duration() apart). Between shifts
/// the idle side pre-selects the next gear: its synchroniser sets the idle hub to the speed and
/// angle of zero input-shaft twist. Runs from opts.t_start to opts.t_end and returns the
/// concatenated result (same DOFs throughout).
[[nodiscard]] SimResult simulate_sequence(const Parameters& p, const std::vector<int>& gears,
                                          const std::vector<double>& shift_times,
                                          const Drive& drive, const SolverOptions& opts);

}  // namespace sift::sim::dual_clutch
