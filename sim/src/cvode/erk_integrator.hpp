// SPDX-License-Identifier: GPL-2.0-or-later
// A thin RAII adapter over ARKODE's ERKStep (explicit Runge-Kutta, adaptive step, root finding,
// Hermite dense output) with the OdeIntegrator contract of CvodeIntegrator (integrator.hpp).
//
// Why a second integrator: on a lightly damped, non-stiff sweep CVODE's BDF5 is held at its
// stability edge by the least damped mode (h·ω < 0.72, about 4.9 k steps per simulated
// second), while an explicit method's stability interval on the imaginary axis is several
// times wider and it needs no Jacobian and no linear solve. It is no use where the problem is
// stiff: simulate() chooses (sim::Integrator, docs/performance.md). No SUNDIALS type appears
// here; erk_integrator.cpp is the only file that calls ARKODE. With SIFT_CVODE_WORKAROUNDS the
// vectors carry Sift's kernels (vector_ops.hpp), as CVODE's do.
#pragma once

#include <cstddef>
#include <memory>
#include <span>

#include "integrator.hpp"

namespace sift::sim::detail {

/// Uses opts.rtol, atol, max_step, max_steps, roots, fast_kernels and erk_table; the Jacobian
/// and linear-solver options are CVODE's and ignored here.
class ErkIntegrator final : public SundialsIntegrator {
 public:
  ErkIntegrator(OdeSystem& sys, std::size_t size, const IntegratorOptions& opts);
  ErkIntegrator(const ErkIntegrator&) = delete;
  ErkIntegrator& operator=(const ErkIntegrator&) = delete;
  ~ErkIntegrator() override;

  void reset(double t0, std::span<const double> y0) override;
  StepOutcome step(double tstop) override;
  /// ERKStepGetDky: ARKODE's Hermite interpolant over the last step.
  void dense(double t, int k, std::span<double> out) override;
  [[nodiscard]] double last_step() const override;

 private:
  struct Impl;
  [[nodiscard]] Impl& impl() const noexcept;
};

}  // namespace sift::sim::detail
