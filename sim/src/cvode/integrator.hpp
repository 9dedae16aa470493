// SPDX-License-Identifier: GPL-2.0-or-later
// Thin RAII adapters over SUNDIALS behind one interface (OdeIntegrator): CVODE (BDF, dense
// direct linear solver, optional analytic Jacobian, root finding; CvodeIntegrator, here) and
// ARKODE's explicit Runge-Kutta ERKStep (ErkIntegrator, erk_integrator.hpp). No SUNDIALS type
// appears here. SUNDIALS headers appear only in this folder (sim/src/cvode/); integrator.cpp is
// the only file that calls CVODE, erk_integrator.cpp the only one that calls ARKODE. Built with
// SIFT_CVODE_WORKAROUNDS (the default), the integrator hands CVODE Sift's own vector
// operations (vector_ops.hpp), dense LU (dense_lu.hpp) and dense output (dense_output.hpp), for
// Debian's SUNDIALS is built without optimisation; without it, SUNDIALS' own throughout.
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "sift/sim/simulate.hpp"

namespace sift::sim::detail {

/// The problem the integrators solve. Callbacks may throw: the adapter catches, makes CVODE stop
/// and rethrows from step().
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual void rhs(double t, std::span<const double> y, std::span<double> ydot) = 0;
  /// Column-major size × size Jacobian.
  virtual void jacobian(double t, std::span<const double> y, std::span<double> jac) = 0;
  virtual void roots(double t, std::span<const double> y, std::span<double> g) = 0;
};

/// ARKODE's explicit Butcher tables that ErkIntegrator offers: order of the method (of its
/// embedded error estimate), stages. Measured on the sweep of `sift bench sim` at rtol 1e-8
/// (docs/performance.md): ark436_4 takes 2.1-2.5 k steps and 5 RHS per step and is
/// as accurate as BDF; the fifth-order tables take as many steps but twice the RHS (7 stages,
/// and ARKODE's quintic Hermite dense output adds evaluations), verner_6 and fehlberg_8 more
/// still. The step is set by accuracy, not stability: h·|λ|max ≈ 4.8e-4 s · 3252 /s = 1.6,
/// inside every table's stability region.
enum class ErkTable {
  ark436_4,          ///< 4(3), 6 stages, the explicit table of ARK4(3)6L[2]SA (Kennedy-Carpenter)
  dormand_prince_5,  ///< 5(4), 7 stages
  cash_karp_5,       ///< 5(4), 6 stages
  verner_6,          ///< 6(5), 8 stages
  fehlberg_8         ///< 8(7), 13 stages
};

struct IntegratorOptions {
  double rtol = 1e-8, atol = 1e-10, max_step = 0.0;
  long max_steps = 50'000'000;
  bool analytic_jacobian = true;
  /// CVODE's BDF stability-limit detection. Off by default: on the DCT sweep it halves the
  /// step size (4.9 k -> 9.0 k steps per simulated second at rtol 1e-7, 10x the error-test
  /// failures) for no gain in accuracy; see docs/performance.md.
  bool stability_limit_detection = false;
  std::size_t roots = 0;  ///< number of event functions (all fall-through-zero only)
  /// Sift's own vector kernels and dense LU (partial pivoting, as SUNLinSol_Dense) in place of
  /// SUNDIALS' serial ones, which Debian builds without optimisation; false = SUNDIALS' own.
  /// Without effect in a build with SIFT_CVODE_WORKAROUNDS=OFF (SUNDIALS' own always).
  bool fast_kernels = true;
  /// Dense output evaluated here from CVODE's own Nordsieck history (the vectors its
  /// CVodeGetDky combines, captured once), in the same operations, so the values are the
  /// same bits as CVodeGetDky's; it only skips that function's -O0 overhead at every output
  /// row. Needs fast_kernels; checked against CVodeGetDky regularly (see dense()). Without
  /// effect in a build with SIFT_CVODE_WORKAROUNDS=OFF (CVodeGetDky always).
  bool nordsieck_dense_output = true;
  /// Steps between linear-solver setups (CVodeSetLSetupFrequency; CVODE's default is 20).
  /// On this problem the Newton matrix I − γJ barely changes between setups (constant h at
  /// the stability edge, a slowly varying absorber stiffness), Newton converges in one
  /// iteration either way, and each setup is a 14×14 LU: 100 saves 15 % of the run.
  long lsetup_frequency = 100;
  /// ErkIntegrator only: the Butcher table.
  ErkTable erk_table = ErkTable::ark436_4;
};

enum class StepOutcome { step, root, stop, failure };

/// What simulate() needs of an integrator: one internal step at a time, dense output within the
/// last step, restarts after events, root finding (falls through zero only).
class OdeIntegrator {
 public:
  virtual ~OdeIntegrator() = default;
  /// (Re)starts at t0 from y0 (after an event changed the discrete state or the frame).
  virtual void reset(double t0, std::span<const double> y0) = 0;
  /// One internal step, not past tstop. On `root` the state is at the root.
  virtual StepOutcome step(double tstop) = 0;
  [[nodiscard]] virtual double time() const noexcept = 0;
  /// Current state (after step()).
  [[nodiscard]] virtual std::span<const double> state() const noexcept = 0;
  /// Interpolated k-th derivative of the state at t within the last step.
  virtual void dense(double t, int k, std::span<double> out) = 0;
  /// Which event functions crossed zero at the last `root` outcome.
  [[nodiscard]] virtual std::span<const int> roots_found() const noexcept = 0;
  /// Counters accumulated over all resets.
  [[nodiscard]] virtual SolverStats stats() const = 0;
  /// Size of the last internal step (diagnostics).
  [[nodiscard]] virtual double last_step() const = 0;
  [[nodiscard]] virtual Status status() const noexcept = 0;
  [[nodiscard]] virtual const std::string& message() const noexcept = 0;

 protected:
  OdeIntegrator() = default;
  OdeIntegrator(const OdeIntegrator&) = default;
  OdeIntegrator& operator=(const OdeIntegrator&) = default;
};

struct AdapterCore;  // sundials_support.hpp

/// What the two SUNDIALS adapters have in common (state, counters, callbacks: AdapterCore);
/// the integrator-specific parts are CvodeIntegrator's and ErkIntegrator's.
class SundialsIntegrator : public OdeIntegrator {
 public:
  SundialsIntegrator(const SundialsIntegrator&) = delete;
  SundialsIntegrator& operator=(const SundialsIntegrator&) = delete;
  ~SundialsIntegrator() override;

  [[nodiscard]] double time() const noexcept final;
  [[nodiscard]] std::span<const double> state() const noexcept final;
  [[nodiscard]] std::span<const int> roots_found() const noexcept final;
  [[nodiscard]] SolverStats stats() const final;
  [[nodiscard]] Status status() const noexcept final;
  [[nodiscard]] const std::string& message() const noexcept final;

 protected:
  explicit SundialsIntegrator(std::unique_ptr<AdapterCore> core);
  std::unique_ptr<AdapterCore> core_;  // NOLINT(*-non-private-member-variables-in-classes)
};

class CvodeIntegrator final : public SundialsIntegrator {
 public:
  CvodeIntegrator(OdeSystem& sys, std::size_t size, const IntegratorOptions& opts);
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;
  ~CvodeIntegrator() override;

  void reset(double t0, std::span<const double> y0) override;
  StepOutcome step(double tstop) override;
  /// Interpolated k-th derivative of the state at t within the last step. k = 0 takes the
  /// Nordsieck path when enabled; every 256th call there is also computed by CVodeGetDky and
  /// compared bit for bit: a mismatch (a SUNDIALS whose internals differ) switches the path
  /// off for good and is counted in dense_fallbacks().
  void dense(double t, int k, std::span<double> out) override;
  /// How often the Nordsieck dense output disagreed with CVodeGetDky (0 when all is well).
  [[nodiscard]] long dense_fallbacks() const noexcept;
  /// The same, summed over every integrator of the process so far (for tests of code that
  /// keeps its integrator to itself, such as simulate()).
  [[nodiscard]] static long total_dense_fallbacks() noexcept;
  /// Whether this build has the workarounds for an unoptimised SUNDIALS
  /// (SIFT_CVODE_WORKAROUNDS): Sift's vector ops, dense LU and Nordsieck dense output.
  [[nodiscard]] static bool workarounds_built() noexcept;
  [[nodiscard]] double last_step() const override;
  /// BDF order of the last internal step (diagnostics).
  [[nodiscard]] int last_order() const;

 private:
  struct Impl;
  [[nodiscard]] Impl& impl() const noexcept;
};

}  // namespace sift::sim::detail
