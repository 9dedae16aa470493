// SPDX-License-Identifier: GPL-2.0-or-later
// The equations of motion of a Network under a Drive, as a first-order system for CVODE, in
// pure C++ (no SUNDIALS): right-hand side, analytic Jacobian and clutch event functions.
//
// State y = [x; ω] over the n DOFs. Angles are carried relative to a moving reference,
// θ = x + ρ·φ(t) + o, where ρ and o lie in the null space of K and C (rigid motions), so that
// K θ = K x and C ρ = 0: x stays of the size of the deflections however far the shafts turn,
// and the error control acts on what matters. ω is absolute.
//
//   ẋ = ω − ρ φ̇(t)
//   ω̇ = P M⁻¹ (T_ext(t, θ, ω) − Σ_slipping b_c s_c T_cap,c(t) − K(t) x − C ω) − Q ω
//
// where stuck clutches add Lagrange multipliers: P = I − M⁻¹B S⁻¹Bᵀ, S = BᵀM⁻¹B,
// Q = β M⁻¹B S⁻¹Bᵀ (Baumgarte term pulling a stuck clutch's slip bᵀω to zero).
#pragma once

#include <Eigen/Dense>
#include <cstddef>
#include <span>
#include <vector>

#include "sift/sim/drive.hpp"
#include "sift/sim/network.hpp"
#include "sift/sim/simulate.hpp"

namespace sift::sim::detail {

using LinearForcesFn = void (*)(const double* k0, const double* c0, const double* x,
                                const double* w, double* f, Eigen::Index n);

class Model {
 public:
  Model(const Network& net, const Drive& drive, const SolverOptions& opts);

  [[nodiscard]] std::size_t dofs() const noexcept { return n_; }
  [[nodiscard]] std::size_t clutches() const noexcept { return clutch_.size(); }
  [[nodiscard]] const LinearModel& linear() const noexcept { return lin_; }

  /// dy/dt; y and ydot have 2n entries.
  void rhs(double t, std::span<const double> y, std::span<double> ydot);
  /// ∂(dy/dt)/∂y, column-major 2n × 2n into `jac`.
  void jacobian(double t, std::span<const double> y, std::span<double> jac);
  /// One event function per clutch (falls through zero at a stick/slip change).
  void roots(double t, std::span<const double> y, std::span<double> g);

  /// Accelerations and clutch torques (N·m, from -> to) at a state.
  void evaluate(double t, std::span<const double> y, Eigen::Ref<Eigen::VectorXd> accel,
                Eigen::Ref<Eigen::VectorXd> clutch_torque);

  // --- discrete state and reference frame (changed only between CVODE calls) ---
  /// Sets stick/slip modes consistently for state y at t: stuck clutches whose torque exceeds
  /// the capacity slip, slipping ones at zero slip that can hold stick. `hit` marks clutches
  /// whose event function crossed zero. Returns the changes made.
  std::vector<ClutchEvent> settle(double t, std::span<double> y, std::span<const int> hit);
  /// Re-expresses y in a new reference fitted to the current motion (same θ, ω).
  void rebase(double t, std::span<double> y);
  /// Absolute θ of every DOF from y.
  void absolute_angles(double t, std::span<const double> y,
                       Eigen::Ref<Eigen::VectorXd> theta) const;
  /// Initial state: absolute θ, ω given, or the quasi-static state when `initial` is empty.
  void initial_state(double t, const State& initial, std::span<double> y);
  /// Engine speed in rpm at a state (prescribed or the state's).
  [[nodiscard]] double rpm(double t, std::span<const double> y) const;
  [[nodiscard]] bool stuck(std::size_t c) const { return stuck_[c] != 0; }
  /// Shaft twists from y (ratio_to θ_to − ratio_from θ_from).
  void twists(std::span<const double> y, Eigen::Ref<Eigen::VectorXd> out) const;
  [[nodiscard]] std::size_t shafts() const noexcept { return shaft_v_.size(); }
  [[nodiscard]] double slip(std::size_t c, std::span<const double> y) const;
  [[nodiscard]] bool needs_rebase() const noexcept { return rebase_useful_; }

 private:
  struct AbsorberLink {
    Eigen::Index dof, base;
    double factor;
    const Absorber* absorber;
  };
  void update_modes();
  void forces(double t, const double* x, const double* w);
  void free_accel(double t, const double* x, const double* w);
  /// Σ amplitude·T_E0·sin(order·arg) over the engine harmonics.
  [[nodiscard]] double harmonic_sum(double arg) const noexcept;
  [[nodiscard]] double reference_omega(double t) const noexcept;
  [[nodiscard]] double reference_angle(double t) const noexcept;
  [[nodiscard]] double reference_alpha(double t) const noexcept;
  [[nodiscard]] double engine_rpm(double t, const double* w) const noexcept;
  [[nodiscard]] Eigen::VectorXd fit_rigid(const Eigen::VectorXd& speeds) const;

  const Network& net_;
  const Drive& drive_;
  const SolverOptions& opts_;
  LinearModel lin_;
  std::size_t n_ = 0;
  Eigen::Index ne_ = 0, nw_ = -1;  // engine and wheel DOFs
  double fe_ = 1.0, fw_ = 1.0;     // their factors
  Eigen::VectorXd ginv_;           // M⁻¹ (M is diagonal)
  Eigen::MatrixXd K0_, C_;         // K without absorbers, C with
  std::vector<AbsorberLink> abs_;
  std::vector<Eigen::VectorXd> clutch_;  // b_c: slip = b_cᵀ ω
  std::vector<Eigen::VectorXd> shaft_v_;
  struct ShaftTerms {
    std::size_t to, from;  // DOFs: twist = c_to·x[to] + c_from·x[from]
    double c_to, c_from;
  };
  std::vector<ShaftTerms> shaft_terms_;
  bool integer_orders_ = false;             // every harmonic order a whole number <= 16
  LinearForcesFn linear_forces_ = nullptr;  // F = −K0 x − C w, sized for this network
  Eigen::MatrixXd null_;                    // basis of rigid motions (n × r)
  // discrete state
  std::vector<char> stuck_;
  std::vector<double> sign_;
  bool any_stuck_ = false;
  Eigen::MatrixXd P_, Q_, R_;  // see the file comment; R = S⁻¹Bᵀ (nc × n)
  // frame θ = x + ρ φ + o
  Eigen::VectorXd rho_, off_;
  double phi_base_t_ = 0.0, phi_base_ = 0.0, omega_base_ = 0.0;  // SpeedMode::state
  double rho_mass_ = 0.0;                                        // ρᵀMρ
  bool rebase_useful_ = false;
  // scratch (no allocation in rhs/jacobian)
  Eigen::VectorXd F_, a_, T_, tmp_;
  Eigen::MatrixXd Jx_, Jw_;
};

}  // namespace sift::sim::detail
