// SPDX-License-Identifier: GPL-2.0-or-later
// sim::Integrator: ARKODE's explicit Runge-Kutta (erk) against CVODE's BDF on the sweep of
// `sift bench sim`, both at the default tolerances, measured against a BDF reference at
// tolerances 100x tighter (the forced steady state against the FRF with either:
// SimulateTest.SteadyStateAmplitudeEqualsFrf); the automatic choice (erk without clutches, bdf
// with them) and a shift, whose clutch events erk also finds.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "sift/sim/dual_clutch.hpp"
#include "sift/sim/modes.hpp"
#include "sift/sim/simulate.hpp"

namespace sift::sim {
namespace {

/// Largest |a − b| over all rows of θ2 − θ1 (the K1 twist the paper plots), relative to the
/// peak-to-peak of b's.
double twist_error(const SimResult& a, const SimResult& b) {
  const Eigen::VectorXd ta = a.theta.col(1) - a.theta.col(0);
  const Eigen::VectorXd tb = b.theta.col(1) - b.theta.col(0);
  return (ta - tb).cwiseAbs().maxCoeff() / (tb.maxCoeff() - tb.minCoeff());
}

/// The same for the absorber's acceleration, the channel with the most high-frequency content.
double accel_error(const SimResult& a, const SimResult& b, Eigen::Index col) {
  const auto ea = a.accel.col(col), eb = b.accel.col(col);
  return (ea - eb).cwiseAbs().maxCoeff() / (eb.maxCoeff() - eb.minCoeff());
}

dual_clutch::Scenario bench_sweep(double duration) {
  dual_clutch::Parameters p;
  p.absorber.node = "J2";
  p.absorber.tuning = {.scheme = TuningScheme::modified, .rpm_low = 1500.0, .rpm_high = 4500.0};
  return dual_clutch::sweep(p, 2, 1500.0, 4500.0, duration, 10000.0);
}

SimResult run(const dual_clutch::Scenario& s, Integrator i, double tighten = 1.0) {
  SolverOptions o = s.options;
  o.integrator = i;
  o.rtol /= tighten;
  o.atol /= tighten;
  SimResult r = simulate(s.network, s.drive, o);
  EXPECT_TRUE(r.ok()) << r.message;
  return r;
}

TEST(IntegratorChoiceTest, ErkAgreesWithBdfOnTheSweep) {
  const dual_clutch::Scenario s = bench_sweep(3.0);
  const SimResult ref = run(s, Integrator::bdf, 100.0);
  const SimResult bdf = run(s, Integrator::bdf);
  const SimResult erk = run(s, Integrator::erk);
  const SimResult def = run(s, Integrator::automatic);
  EXPECT_EQ(bdf.integrator, Integrator::bdf);
  EXPECT_EQ(erk.integrator, Integrator::erk);
  EXPECT_EQ(def.integrator, Integrator::erk);  // no clutch: no events, not stiff
  ASSERT_EQ(erk.rows(), ref.rows());
  const auto ja = static_cast<Eigen::Index>(std::find(ref.dofs.begin(), ref.dofs.end(), "JA") -
                                            ref.dofs.begin());
  ASSERT_LT(ja, static_cast<Eigen::Index>(ref.dofs.size()));
  std::printf(
      "twist error: bdf %.3g erk %.3g; absorber accel error: bdf %.3g erk %.3g; "
      "steps %ld / %ld\n",
      twist_error(bdf, ref), twist_error(erk, ref), accel_error(bdf, ref, ja),
      accel_error(erk, ref, ja), bdf.stats.steps, erk.stats.steps);
  EXPECT_LT(twist_error(erk, ref), 1e-4);
  EXPECT_LT(accel_error(erk, ref, ja), 1e-3);
}

TEST(IntegratorChoiceTest, ShiftGoesToBdfAndErkFindsTheSameEvents) {
  // A 2 -> 3 shift at a fill pressure whose capacity holds the drive: two events (off-going
  // clutch releases, on-coming one locks). auto takes BDF (clutches: events and stiff
  // slipping friction); erk named explicitly locates the same events by its own root finding.
  dual_clutch::Parameters p;
  p.clutch.pressure_fill = 3.0e5;
  const Network net = dual_clutch::shift_network(p, 2, 3, 0.5);
  const Drive d = dual_clutch::drive(p, 100.0 * 30.0 / std::numbers::pi);
  const auto run_shift = [&](Integrator i) {
    const SolverOptions o{.t_end = 3.0, .output_rate = 2000.0, .integrator = i};
    SimResult r = simulate(net, d, o);
    EXPECT_TRUE(r.ok()) << r.message;
    return r;
  };
  const SimResult a = run_shift(Integrator::automatic);
  const SimResult e = run_shift(Integrator::erk);
  EXPECT_EQ(a.integrator, Integrator::bdf);
  EXPECT_EQ(e.integrator, Integrator::erk);
  ASSERT_EQ(a.events.size(), 2U);
  ASSERT_EQ(e.events.size(), a.events.size());
  for (std::size_t k = 0; k < a.events.size(); ++k) {
    EXPECT_EQ(e.events[k].clutch, a.events[k].clutch) << k;
    EXPECT_EQ(e.events[k].locked, a.events[k].locked) << k;
    EXPECT_NEAR(e.events[k].time, a.events[k].time, 1e-4) << k;
  }
  std::printf("shift: bdf %ld steps %ld rhs, erk %ld steps %ld rhs\n", a.stats.steps,
              a.stats.rhs_evals, e.stats.steps, e.stats.rhs_evals);
  EXPECT_LT(twist_error(e, a), 1e-3);
}

}  // namespace
}  // namespace sift::sim
