// SPDX-License-Identifier: GPL-2.0-or-later
// Time simulation of a network under a Drive with CVODE (BDF, dense direct solver, analytic
// Jacobian) or ARKODE's explicit Runge-Kutta (ERKStep), chosen per run (Integrator). Clutch
// stick/slip changes are events located by the integrator's root finding.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "sift/sim/drive.hpp"
#include "sift/sim/network.hpp"

namespace sift::sim {

/// The time integrator. `automatic` picks by measurement (docs/performance.md): BDF for a
/// network with clutches (shifts: slipping friction is stiff, and events restart the
/// integrator often), the explicit Runge-Kutta method otherwise (sweeps and steady states,
/// non-stiff and lightly damped, where BDF5 is held at its stability limit).
enum class Integrator {
  automatic,
  bdf,  ///< CVODE, variable-order BDF with the analytic (or difference-quotient) Jacobian
  erk   ///< ARKODE ERKStep, ARK4(3)6L explicit table, cubic Hermite dense output; no Jacobian
};

/// "auto", "bdf", "erk" ("automatic" also parses); parse_integrator() is its inverse and throws
/// std::invalid_argument listing the names.
[[nodiscard]] std::string to_string(Integrator v);
[[nodiscard]] Integrator parse_integrator(std::string_view name);

struct SolverOptions {
  double t_start = 0.0;         ///< s
  double t_end = 1.0;           ///< s, (t_start, inf)
  double output_rate = 1000.0;  ///< Hz, (0, inf): outputs at t_start + k / output_rate
  /// (0, 1). 1e-8 with atol 1e-10 (and no stability-limit detection) is both faster and more
  /// accurate than 1e-7/1e-9 was: the forced steady state at 1e-7 came out 1.7 % low (BDF's
  /// numerical damping of a small ripple on a large static twist); docs/performance.md.
  double rtol = 1e-8;
  double atol = 1e-10;            ///< (0, inf), on deflections (rad) and speeds (rad/s)
  double max_step = 0.0;          ///< s, 0 = no limit
  long max_steps = 50'000'000;    ///< internal steps in total, [1, inf)
  bool analytic_jacobian = true;  ///< false: CVODE difference quotients (BDF only)
  Integrator integrator = Integrator::automatic;
  double stick_stabilisation = 200.0;  ///< 1/s, Baumgarte rate pulling a stuck clutch's slip to 0
  InertiaVariant variant = InertiaVariant::consistent;
  /// Called now and then with the fraction of the interval done, [0, 1]. Never from a SUNDIALS
  /// callback; may be empty.
  std::function<void(double)> progress{};
  void validate() const;
};

enum class Status {
  success,
  too_much_work,
  too_much_accuracy,
  error_test_failure,
  convergence_failure,
  rhs_failure,
  other_failure
};

/// "success", "too_much_work", "too_much_accuracy", "error_test_failure", "convergence_failure",
/// "rhs_failure", "other_failure"; parse_status() is its inverse and throws std::invalid_argument
/// listing the names.
[[nodiscard]] std::string to_string(Status v);
[[nodiscard]] Status parse_status(std::string_view name);

struct SolverStats {
  long steps = 0, rhs_evals = 0, jac_evals = 0, error_test_fails = 0, nonlinear_iters = 0,
       root_evals = 0, events = 0, reinits = 0;
};

/// A clutch stick/slip change.
struct ClutchEvent {
  double time = 0.0;
  std::string clutch;
  bool locked = false;  ///< true: began to stick; false: began to slip
};

/// Absolute state of every DOF (LinearModel::dofs order), to start a simulation or continue one.
struct State {
  Eigen::VectorXd theta, omega;
};

struct SimResult {
  std::vector<std::string> dofs;    ///< DOF names (columns of theta/omega/accel)
  std::vector<std::string> shafts;  ///< shaft names (columns of twist)
  std::vector<std::string> clutches;
  std::vector<double> t;                ///< output times reached
  Eigen::MatrixXd theta, omega, accel;  ///< rows = t, cols = DOF; rad, rad/s, rad/s²
  Eigen::MatrixXd twist;  ///< rows = t, cols = shaft: ratio_to·θ_to − ratio_from·θ_from
  Eigen::MatrixXd clutch_torque;  ///< rows = t, cols = clutch, N·m passed from `from` to `to`
  Eigen::MatrixXd clutch_slip;    ///< rows = t, cols = clutch, rad/s
  std::vector<double> rpm;        ///< engine speed: prescribed (constant/ramp/table) or the state
  std::vector<ClutchEvent> events;
  State final_state;  ///< at the last time reached
  Status status = Status::success;
  std::string message;  ///< the integrator's flag name, time and handler message on failure
  SolverStats stats;
  Integrator integrator = Integrator::bdf;  ///< the one that ran (never `automatic`)
  [[nodiscard]] bool ok() const noexcept { return status == Status::success; }
  [[nodiscard]] std::size_t rows() const noexcept { return t.size(); }
};

/// Simulates from `initial` (absolute θ, ω per DOF) or, when it is empty, from the
/// quasi-static state of the network spinning rigidly at the initial engine speed (stuck
/// clutches as rigid, the static deflection under the mean torques). Throws
/// std::invalid_argument for bad inputs; numerical failures come back in SimResult::status.
[[nodiscard]] SimResult simulate(const Network& net, const Drive& drive, const SolverOptions& opts,
                                 const State& initial = {});

/// Output channel names and values, in the order of the trace columns: `time_s`, then per DOF
/// `theta_<d>`, `omega_<d>`, `accel_<d>`, then relative `theta_<d2>-theta_<d1>`,
/// `omega_...`, `accel_...` for consecutive DOFs, `twist_<shaft>` per shaft,
/// `torque_<clutch>` and `slip_<clutch>` per clutch, and `rpm`.
struct Channels {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
};
[[nodiscard]] Channels channels(const SimResult& r);

/// Appends `more` (a continuation starting where `r` ended) to `r`, dropping a repeated first row.
void append(SimResult& r, const SimResult& more);

}  // namespace sift::sim
