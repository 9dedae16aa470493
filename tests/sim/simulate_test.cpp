// SPDX-License-Identifier: GPL-2.0-or-later
// Time simulation: energy conservation, the default integrator against an independent RK4,
// steady-state amplitude against the FRF (BDF and explicit RK), a 2 -> 3 shift, the sweep's output
// layout and contract checks.
#include "sift/sim/simulate.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "../../sim/src/cvode/integrator.hpp"
#include "sift/sim/dual_clutch.hpp"
#include "sift/sim/modes.hpp"

namespace sift::sim {
namespace {

Drive free_drive(const char* engine) {
  Drive d;
  d.engine_node = engine;
  d.torque.mean = 0.0;
  d.torque.harmonics.clear();
  d.road_mode = RoadLoadMode::none;
  d.speed.rpm = 0.0;
  return d;
}

Network three_mass(double damping) {
  Network net;
  net.nodes = {{"A", 0.4}, {"B", 0.2}, {"C", 0.05}};
  net.shafts = {{"S1", "A", "B", 1e4, damping, 1.0, 1.0}, {"S2", "B", "C", 2e4, damping, 1.0, 2.5}};
  return net;
}

TEST(SimulateTest, UndampedEnergyIsConserved) {
  const Network net = three_mass(0.0);
  const LinearModel lin = assemble(net);
  State s;
  s.theta = Eigen::Vector3d(0.0, 0.01, -0.004);
  s.omega = Eigen::Vector3d(30.0, 25.0, 5.0);
  for (const Integrator i : {Integrator::bdf, Integrator::erk}) {
    SolverOptions o{
        .t_end = 0.5, .output_rate = 2000.0, .rtol = 1e-10, .atol = 1e-12, .integrator = i};
    const SimResult r = simulate(net, free_drive("A"), o, s);
    ASSERT_TRUE(r.ok()) << r.message;
    const auto energy = [&](Eigen::Index k) {
      const Eigen::VectorXd th = r.theta.row(k).transpose();
      const Eigen::VectorXd w = r.omega.row(k).transpose();
      return 0.5 * w.dot(lin.M * w) + 0.5 * th.dot(lin.K * th);
    };
    const double e0 = energy(0);
    double worst = 0.0;
    for (Eigen::Index k = 0; k < r.theta.rows(); ++k)
      worst = std::max(worst, std::abs(energy(k) - e0));
    // The methods' numerical dissipation at rtol = 1e-10 (and the dense output's error).
    EXPECT_LT(worst / e0, 1e-6) << to_string(i);
    EXPECT_GT(e0, 1.0);
  }
}

/// Independent reference: fixed-step classical RK4 on M θ̈ + C θ̇ + K θ = 0.
Eigen::VectorXd rk4(const LinearModel& m, Eigen::VectorXd th, Eigen::VectorXd w, double t_end,
                    int steps) {
  const Eigen::MatrixXd G = m.M.inverse();
  const double h = t_end / steps;
  const auto acc = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) -> Eigen::VectorXd {
    return -G * (m.K * a + m.C * b);
  };
  for (int i = 0; i < steps; ++i) {
    const Eigen::VectorXd k1x = w, k1v = acc(th, w);
    const Eigen::VectorXd k2x = w + 0.5 * h * k1v, k2v = acc(th + 0.5 * h * k1x, w + 0.5 * h * k1v);
    const Eigen::VectorXd k3x = w + 0.5 * h * k2v, k3v = acc(th + 0.5 * h * k2x, w + 0.5 * h * k2v);
    const Eigen::VectorXd k4x = w + h * k3v, k4v = acc(th + h * k3x, w + h * k3v);
    th += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    w += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
  }
  Eigen::VectorXd out(2 * th.size());
  out << th, w;
  return out;
}

TEST(SimulateTest, CvodeAndErkAgreeWithFixedStepRk4) {
  const Network net = three_mass(3.0);
  const LinearModel lin = assemble(net);
  State s;
  s.theta = Eigen::Vector3d(0.0, 0.02, 0.0);
  s.omega = Eigen::Vector3d(10.0, 10.0, 4.0);
  const Eigen::VectorXd ref = rk4(lin, s.theta, s.omega, 0.2, 40000);
  for (const Integrator i : {Integrator::bdf, Integrator::erk}) {
    SolverOptions o{
        .t_end = 0.2, .output_rate = 1000.0, .rtol = 1e-10, .atol = 1e-12, .integrator = i};
    const SimResult r = simulate(net, free_drive("A"), o, s);
    ASSERT_TRUE(r.ok()) << r.message;
    const Eigen::Index last = r.theta.rows() - 1;
    for (Eigen::Index d = 0; d < 3; ++d) {
      EXPECT_NEAR(r.theta(last, d), ref(d), 1e-7) << to_string(i) << " " << d;
      EXPECT_NEAR(r.omega(last, d), ref(3 + d), 1e-5) << to_string(i) << " " << d;
    }
  }
}

TEST(SimulateTest, SteadyStateAmplitudeEqualsFrf) {
  // DCT gear 3 at a prescribed 1800 rpm: one harmonic (order 2, 60 Hz). After the transient
  // has decayed, the amplitude of θ2 − θ1 equals |FRF| · amplitude · T_E0, with either
  // integrator (auto takes erk here: no clutch).
  const dual_clutch::Parameters p;
  const Network net = dual_clutch::gear_network(p, 3);
  Drive d;
  d.torque.mean = 100.0;
  d.torque.harmonics = {{2.0, 0.1}};
  d.speed.rpm = 1800.0;
  d.road_mode = RoadLoadMode::balance;
  const double f = 2.0 * 1800.0 / 60.0;
  const double freq[] = {f};
  const auto h = frf(assemble(net), "J1", {"J2", "J1"}, freq);
  const double expected = std::abs(h[0]) * 0.1 * 100.0;
  double amp_bdf = 0.0;
  for (const Integrator i : {Integrator::bdf, Integrator::erk}) {
    // At the default tolerances (rtol 1e-7 used to give 1.7 % too little with BDF:
    // docs/performance.md).
    const SolverOptions o{.t_end = 6.0, .output_rate = 6000.0, .integrator = i};
    const SimResult r = simulate(net, d, o);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(r.integrator, i);
    // Amplitude over the last second (whole periods): sqrt(2)·RMS about the mean.
    const auto rows = r.theta.rows();
    const Eigen::Index n = 6000;
    const Eigen::VectorXd rel = r.theta.col(1).tail(n) - r.theta.col(0).tail(n);
    const double mean = rel.mean();
    const double amp = std::sqrt(2.0 * (rel.array() - mean).square().mean());
    EXPECT_NEAR(amp, expected, 0.005 * expected) << to_string(i);
    EXPECT_GT(rows, n);
    // The static twist of K1 carries the mean torque (J1 leads J2).
    EXPECT_NEAR(mean, -100.0 / p.K1, 1e-3 * 100.0 / p.K1) << to_string(i);
    if (i == Integrator::bdf) amp_bdf = amp;
    // The two agree far better than either matches the FRF's 0.5 %.
    if (i == Integrator::erk) {
      EXPECT_NEAR(amp, amp_bdf, 1e-4 * expected);
    }
  }
}

TEST(SimulateTest, SweepOutputsOnAnExactGrid) {
  // The sweep of docs/performance.md (`sift bench sim`, BM_Sim_Sweep*), 1 s of it.
  dual_clutch::Parameters p;
  p.absorber.node = "J2";
  p.absorber.tuning = {.scheme = TuningScheme::modified, .rpm_low = 1500.0, .rpm_high = 4500.0};
  const dual_clutch::Scenario s = dual_clutch::sweep(p, 2, 1500.0, 4500.0, 1.0, 10000.0);
  EXPECT_EQ(s.network.absorbers.size(), 1U);
  const long fallbacks_before = detail::CvodeIntegrator::total_dense_fallbacks();
  const SimResult r = simulate(s.network, s.drive, s.options);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.rows(), 10001U);
  for (std::size_t k = 0; k < r.rows(); ++k) ASSERT_DOUBLE_EQ(r.t[k], static_cast<double>(k) / 1e4);
  EXPECT_NEAR(r.rpm.front(), 1500.0, 1e-9);
  EXPECT_NEAR(r.rpm.back(), 4500.0, 1e-9);
  // Balanced road load: the engine follows the prescribed speed on average.
  EXPECT_NEAR(r.omega(r.omega.rows() - 1, 0), 4500.0 * std::numbers::pi / 30.0, 5.0);
  EXPECT_TRUE(r.theta.allFinite() && r.accel.allFinite());
  // The rows came from CVODE's Nordsieck vectors, checked against CVodeGetDky on the way.
  EXPECT_EQ(detail::CvodeIntegrator::total_dense_fallbacks() - fallbacks_before, 0);
  const Channels ch = channels(r);
  EXPECT_EQ(ch.names.front(), "time_s");
  EXPECT_EQ(ch.names[1], "theta_J1");
  EXPECT_EQ(ch.names[2], "omega_J1");
  EXPECT_EQ(ch.names[3], "accel_J1");
  EXPECT_THAT(ch.names, testing::Contains("theta_J2-theta_J1"));
  EXPECT_THAT(ch.names, testing::Contains("theta_JA"));
  EXPECT_EQ(ch.names.back(), "rpm");
  for (const auto& c : ch.columns) EXPECT_EQ(c.size(), r.rows());
}

TEST(SimulateTest, TwoToThreeShiftLocksUpWithBoundedTorque) {
  const dual_clutch::Parameters p;
  const double ts = 0.5;
  const Network net = dual_clutch::shift_network(p, 2, 3, ts);
  Drive d;
  d.speed.rpm = 100.0 * 30.0 / std::numbers::pi;  // the paper's 100 rad/s
  SolverOptions o{.t_end = 2.5, .output_rate = 5000.0, .rtol = 1e-7, .atol = 1e-9};
  const SimResult r = simulate(net, d, o);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(r.theta.allFinite() && r.omega.allFinite() && r.accel.allFinite());
  EXPECT_TRUE(r.clutch_torque.allFinite());
  for (std::size_t k = 1; k < r.rows(); ++k) {
    ASSERT_NEAR(r.t[k] - r.t[k - 1], 2e-4, 1e-12);
  }
  // The on-coming odd clutch ends locked, the even one slipping (released).
  bool odd_locked = false, even_released = false;
  for (const auto& e : r.events) {
    if (e.clutch == "clutch_odd" && e.locked) odd_locked = true;
    if (e.clutch == "clutch_even" && !e.locked) even_released = true;
  }
  EXPECT_TRUE(odd_locked);
  EXPECT_TRUE(even_released);
  const Eigen::Index last = r.clutch_slip.rows() - 1;
  EXPECT_NEAR(r.clutch_slip(last, 0), 0.0, 1e-3);  // odd locked
  // Transmitted torque never exceeds the capacity at full pressure.
  const double cap = p.clutch.friction_coefficient * p.clutch.pressure_full * p.clutch.area *
                     p.clutch.mean_radius * p.clutch.surfaces;
  EXPECT_LE(r.clutch_torque.cwiseAbs().maxCoeff(), cap * (1.0 + 1e-6));
  // After lock-up the engine turns i1(3rd) times faster than the lay shaft J3B, on average
  // over the last 0.5 s (the shift shock rings in the 1.6 Hz mode).
  const auto j3b = std::find(r.dofs.begin(), r.dofs.end(), "J3B") - r.dofs.begin();
  const Eigen::Index tail = 2500;
  const double ratio = r.omega.col(0).tail(tail).mean() / r.omega.col(j3b).tail(tail).mean();
  EXPECT_NEAR(ratio, p.gear(3).i1, 0.005 * ratio);
}

TEST(SimulateTest, OnComingClutchLocksOnceWhenItsFillCapacityHoldsTheDrive) {
  // At a fill pressure whose capacity (452 N·m) exceeds the peak torque the clutch has to pass
  // (engine pulsation plus the lock-up shock), a 2 -> 3 shift is exactly two events: the
  // off-going clutch releases, the on-coming one locks and stays locked.
  dual_clutch::Parameters p;
  p.clutch.pressure_fill = 3.0e5;
  const Network net = dual_clutch::shift_network(p, 2, 3, 0.5);
  const Drive d = dual_clutch::drive(p, 100.0 * 30.0 / std::numbers::pi);
  const SolverOptions o{.t_end = 3.0, .output_rate = 2000.0};
  const SimResult r = simulate(net, d, o);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.events.size(), 2U);
  EXPECT_EQ(r.events[0].clutch, "clutch_even");
  EXPECT_FALSE(r.events[0].locked);
  EXPECT_EQ(r.events[1].clutch, "clutch_odd");
  EXPECT_TRUE(r.events[1].locked);
  const auto lock = static_cast<Eigen::Index>(std::ceil(r.events[1].time * o.output_rate));
  EXPECT_LT(r.clutch_slip.col(0).tail(r.clutch_slip.rows() - lock).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(SimulateTest, StickSlipAtFillPressureIsPhysicalNotNumerical) {
  // With the default fill pressure the on-coming clutch (capacity 226 N·m) cannot hold the
  // lock-up shock and the firing pulses (100 N·m mean, 180 and 70 N·m harmonics): it sticks
  // and slips a dozen times before holding. The sequence is the model's, not the solver's:
  // the same events at the same times whatever the Baumgarte rate and the tolerances.
  const dual_clutch::Parameters p;
  const Network net = dual_clutch::shift_network(p, 2, 3, 0.5);
  const Drive d = dual_clutch::drive(p, 100.0 * 30.0 / std::numbers::pi);
  const auto run = [&](double beta, double rtol) {
    const SolverOptions o{.t_end = 2.0,
                          .output_rate = 2000.0,
                          .rtol = rtol,
                          .atol = rtol * 1e-2,
                          .stick_stabilisation = beta};
    SimResult r = simulate(net, d, o);
    EXPECT_TRUE(r.ok()) << r.message;
    return r;
  };
  const SimResult a = run(200.0, 1e-8);
  const SimResult b = run(20.0, 1e-9);
  const SimResult c = run(2000.0, 1e-7);
  ASSERT_GT(a.events.size(), 4U);
  ASSERT_EQ(a.events.size(), b.events.size());
  ASSERT_EQ(a.events.size(), c.events.size());
  for (std::size_t k = 0; k < a.events.size(); ++k) {
    EXPECT_EQ(a.events[k].clutch, b.events[k].clutch) << k;
    EXPECT_EQ(a.events[k].locked, b.events[k].locked) << k;
    EXPECT_NEAR(a.events[k].time, b.events[k].time, 1e-4) << k;
    EXPECT_NEAR(a.events[k].time, c.events[k].time, 1e-4) << k;
  }
  // It ends locked, and every re-slip happens at the capacity.
  EXPECT_EQ(a.events.back().clutch, "clutch_odd");
  EXPECT_TRUE(a.events.back().locked);
  const double cap_fill = p.clutch.friction_coefficient * p.clutch.pressure_fill * p.clutch.area *
                          p.clutch.mean_radius * p.clutch.surfaces;
  EXPECT_LE(a.clutch_torque.col(0).head(2000).cwiseAbs().maxCoeff(), cap_fill * (1.0 + 1e-6));
}

TEST(SimulateTest, ContractViolationsNameTheField) {
  const Network net = three_mass(0.0);
  EXPECT_THAT([&] { (void)simulate(net, free_drive("A"), {.t_end = -1.0}); },
              testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("t_end")));
  EXPECT_THAT([&] { (void)simulate(net, free_drive("A"), {.output_rate = 0.0}); },
              testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("output_rate")));
  EXPECT_THAT([&] { (void)simulate(net, free_drive("Z"), {}); },
              testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("'Z'")));
  Drive d = free_drive("A");
  d.torque.harmonics = {{-2.0, 1.0}};
  EXPECT_THAT([&] { (void)simulate(net, d, {}); }, testing::ThrowsMessage<std::invalid_argument>(
                                                       testing::HasSubstr("harmonics[0].order")));
}

}  // namespace
}  // namespace sift::sim
