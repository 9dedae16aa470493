// SPDX-License-Identifier: GPL-2.0-or-later
// The integrator adapter's own vector kernels and dense LU (sim/src/cvode/vector_ops.cpp and
// dense_lu.cpp, used because Debian's SUNDIALS is built without optimisation) against SUNDIALS'
// serial vector and SUNLinSol_Dense: a forced, damped spring chain integrated both ways agrees
// to the tolerance, on the compile-time-sized path (2n = 14) and on the general one (2n = 40);
// and the dense output made from CVODE's Nordsieck vectors (dense_output.cpp) against
// CVodeGetDky itself, bit for bit. A build with SIFT_CVODE_WORKAROUNDS=OFF has none of the
// three, so there both runs of each comparison would be SUNDIALS' own: the tests are skipped.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "../../sim/src/cvode/erk_integrator.hpp"
#include "../../sim/src/cvode/integrator.hpp"

namespace sift::sim::detail {
namespace {

/// m q̈ = −K q − c q̇ + f(t) on a chain of n equal masses fixed at one end; y = [q; q̇].
class Chain final : public OdeSystem {
 public:
  explicit Chain(std::size_t n) : n_(n) {}
  void rhs(double t, std::span<const double> y, std::span<double> ydot) override {
    for (std::size_t i = 0; i < n_; ++i) {
      double f = -k_ * (2.0 * y[i] - (i > 0 ? y[i - 1] : 0.0) - (i + 1 < n_ ? y[i + 1] : 0.0));
      if (i + 1 == n_) f += k_ * y[i];  // free end: one spring only
      f -= c_ * y[n_ + i];
      if (i == 0) f += std::sin(40.0 * t);
      ydot[i] = y[n_ + i];
      ydot[n_ + i] = f / m_;
    }
  }
  void jacobian(double /*t*/, std::span<const double> /*y*/, std::span<double> jac) override {
    const std::size_t s = 2 * n_;
    std::fill(jac.begin(), jac.end(), 0.0);
    const auto at = [&](std::size_t r, std::size_t c) -> double& { return jac[c * s + r]; };
    for (std::size_t i = 0; i < n_; ++i) {
      at(i, n_ + i) = 1.0;
      at(n_ + i, i) = -(i + 1 == n_ ? 1.0 : 2.0) * k_ / m_;
      if (i > 0) at(n_ + i, i - 1) = k_ / m_;
      if (i + 1 < n_) at(n_ + i, i + 1) = k_ / m_;
      at(n_ + i, n_ + i) = -c_ / m_;
    }
  }
  void roots(double /*t*/, std::span<const double> /*y*/, std::span<double> /*g*/) override {}

 private:
  std::size_t n_;
  double m_ = 0.5, k_ = 2.0e4, c_ = 2.0;
};

std::vector<double> run(std::size_t n, bool fast, SolverStats& stats) {
  Chain sys(n);
  CvodeIntegrator cv(sys, 2 * n, {.rtol = 1e-10, .atol = 1e-12, .fast_kernels = fast});
  std::vector<double> y0(2 * n, 0.0);
  y0[n - 1] = 1e-3;
  cv.reset(0.0, y0);
  while (cv.step(0.5) == StepOutcome::step) {
  }
  EXPECT_NEAR(cv.time(), 0.5, 1e-12);
  std::vector<double> y(2 * n);
  const auto s = cv.state();
  std::copy(s.begin(), s.end(), y.begin());
  stats = cv.stats();
  return y;
}

void expect_agree(std::size_t n) {
  SolverStats fast_stats, own_stats;
  const std::vector<double> fast = run(n, true, fast_stats);
  const std::vector<double> own = run(n, false, own_stats);
  double scale = 0.0;
  for (double v : own) scale = std::max(scale, std::abs(v));
  ASSERT_GT(scale, 1e-6);
  for (std::size_t i = 0; i < fast.size(); ++i) EXPECT_NEAR(fast[i], own[i], 1e-7 * scale) << i;
  // Same algorithm: the step sequences differ only through rounding.
  EXPECT_NEAR(static_cast<double>(fast_stats.steps), static_cast<double>(own_stats.steps),
              0.02 * static_cast<double>(own_stats.steps));
}

/// Dense output at four points of every step (its two ends and two inside), with a restart
/// halfway, from an integrator with or without the Nordsieck path.
std::vector<double> dense_trace(std::size_t n, bool nordsieck, long& fallbacks, int& max_order) {
  Chain sys(n);
  CvodeIntegrator cv(sys, 2 * n,
                     {.rtol = 1e-9, .atol = 1e-11, .nordsieck_dense_output = nordsieck});
  std::vector<double> y0(2 * n, 0.0);
  y0[n - 1] = 1e-3;
  cv.reset(0.0, y0);
  std::vector<double> out(2 * n), trace;
  max_order = 0;
  for (const double stop : {0.1, 0.2}) {
    while (true) {
      const StepOutcome o = cv.step(stop);
      EXPECT_NE(o, StepOutcome::failure);
      if (o == StepOutcome::failure) break;
      const double tn = cv.time();
      const double h = cv.last_step();
      max_order = std::max(max_order, cv.last_order());
      for (const double f : {1.0, 0.7, 0.3, 0.0}) {
        cv.dense(tn - f * h, 0, out);
        trace.insert(trace.end(), out.begin(), out.end());
      }
      if (o == StepOutcome::stop) break;
    }
    const auto s = cv.state();
    cv.reset(cv.time(), std::vector<double>(s.begin(), s.end()));  // order 1 again
  }
  fallbacks = cv.dense_fallbacks();
  return trace;
}

void expect_nordsieck_is_get_dky(std::size_t n) {
  long fallbacks = -1, unused = 0;
  int order = 0, order_ref = 0;
  const std::vector<double> fast = dense_trace(n, true, fallbacks, order);
  const std::vector<double> ref = dense_trace(n, false, unused, order_ref);
  EXPECT_EQ(fallbacks, 0);
  EXPECT_EQ(order, 5) << "the run should reach BDF order 5, to cover every column";
  ASSERT_EQ(fast.size(), ref.size());
  ASSERT_GT(fast.size(), 1000U);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < fast.size(); ++i) differ += fast[i] != ref[i] ? 1U : 0U;
  EXPECT_EQ(differ, 0U) << "of " << fast.size() << " values";
}

constexpr const char* kNoWorkarounds =
    "built with SIFT_CVODE_WORKAROUNDS=OFF: SUNDIALS' own kernels only, nothing to compare";

TEST(CvodeSolverTest, NordsieckDenseOutputIsGetDkyBitForBitOnFixedSizePath) {
  if (!CvodeIntegrator::workarounds_built()) GTEST_SKIP() << kNoWorkarounds;
  expect_nordsieck_is_get_dky(7);
}

TEST(CvodeSolverTest, NordsieckDenseOutputIsGetDkyBitForBitOnGeneralPath) {
  if (!CvodeIntegrator::workarounds_built()) GTEST_SKIP() << kNoWorkarounds;
  expect_nordsieck_is_get_dky(20);
}

TEST(CvodeSolverTest, FastKernelsAgreeWithSundialsOwnOnFixedSizePath) {
  if (!CvodeIntegrator::workarounds_built()) GTEST_SKIP() << kNoWorkarounds;
  expect_agree(7);
}

TEST(CvodeSolverTest, FastKernelsAgreeWithSundialsOwnOnGeneralPath) {
  if (!CvodeIntegrator::workarounds_built()) GTEST_SKIP() << kNoWorkarounds;
  expect_agree(20);
}

/// The chain integrated to t = 0.5 by `integ`.
std::vector<double> final_state(OdeIntegrator& integ, std::size_t n) {
  std::vector<double> y0(2 * n, 0.0);
  y0[n - 1] = 1e-3;
  integ.reset(0.0, y0);
  while (integ.step(0.5) == StepOutcome::step) {
  }
  EXPECT_NEAR(integ.time(), 0.5, 1e-12);
  const auto s = integ.state();
  return {s.begin(), s.end()};
}

TEST(CvodeSolverTest, EveryErkTableAgreesWithBdf) {
  // ErkIntegrator (ARKODE's ERKStep, erk_integrator.cpp) on each table it offers, with Sift's
  // kernels and without, against CVODE at the same tight tolerances.
  constexpr std::size_t n = 7;
  Chain sys(n);
  CvodeIntegrator cv(sys, 2 * n, {.rtol = 1e-10, .atol = 1e-12});
  const std::vector<double> ref = final_state(cv, n);
  double scale = 0.0;
  for (double v : ref) scale = std::max(scale, std::abs(v));
  ASSERT_GT(scale, 1e-6);
  for (const ErkTable t : {ErkTable::ark436_4, ErkTable::dormand_prince_5, ErkTable::cash_karp_5,
                           ErkTable::verner_6, ErkTable::fehlberg_8}) {
    for (const bool fast : {true, false}) {
      ErkIntegrator erk(sys, 2 * n,
                        {.rtol = 1e-10, .atol = 1e-12, .fast_kernels = fast, .erk_table = t});
      const std::vector<double> y = final_state(erk, n);
      for (std::size_t i = 0; i < y.size(); ++i) {
        // Global errors of both over ~50 periods of the top mode at rtol 1e-10: some 1e-6.
        EXPECT_NEAR(y[i], ref[i], 1e-5 * scale) << static_cast<int>(t) << " " << i;
      }
      EXPECT_GT(erk.stats().steps, 0);
      EXPECT_EQ(erk.stats().jac_evals, 0);
    }
  }
}

}  // namespace
}  // namespace sift::sim::detail
