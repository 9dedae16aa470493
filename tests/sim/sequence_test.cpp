// SPDX-License-Identifier: GPL-2.0-or-later
// A shift sequence 1 -> 6 through dual_clutch::simulate_sequence: every shift completes (the
// on-coming clutch locks, the off-going one releases, inside the shift window) and after each
// lock-up the engine turns i1·i2 of the new gear times faster than the differential.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <numbers>

#include "sift/sim/dual_clutch.hpp"

namespace sift::sim {
namespace {

TEST(SequenceTest, OneToSixLocksEveryGearWithTheRightRatio) {
  const dual_clutch::Parameters p;
  const std::vector<int> gears = {1, 2, 3, 4, 5, 6};
  const double len = dual_clutch::shift_duration(p);
  std::vector<double> starts;
  for (std::size_t k = 0; k + 1 < gears.size(); ++k) {
    starts.push_back(0.5 + static_cast<double>(k) * (len + 0.9));
  }
  const Drive d = dual_clutch::drive(p, 1500.0);
  SolverOptions o{.t_end = starts.back() + len + 0.9, .output_rate = 1000.0};
  const SimResult r = dual_clutch::simulate_sequence(p, gears, starts, d, o);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.rows(), static_cast<std::size_t>(std::round(o.t_end * 1000.0)) + 1);
  for (std::size_t k = 1; k < r.rows(); ++k) ASSERT_NEAR(r.t[k] - r.t[k - 1], 1e-3, 1e-12);
  EXPECT_TRUE(r.theta.allFinite() && r.omega.allFinite() && r.accel.allFinite());
  const auto col = [&](const char* name) {
    const auto it = std::find(r.dofs.begin(), r.dofs.end(), name);
    EXPECT_NE(it, r.dofs.end()) << name;
    return static_cast<Eigen::Index>(it - r.dofs.begin());
  };
  const Eigen::Index j1 = col("J1"), j5b = col("J5B");
  for (std::size_t k = 0; k < starts.size(); ++k) {
    const int to = gears[k + 1];
    const std::string on = to % 2 == 1 ? "clutch_odd" : "clutch_even";
    const std::string off = to % 2 == 1 ? "clutch_even" : "clutch_odd";
    const double t0 = starts[k], t1 = starts[k] + len;
    double locked_at = -1.0;
    bool released = false;
    for (const auto& e : r.events) {
      if (e.time < t0 || e.time > t1) continue;
      if (e.clutch == on && e.locked) locked_at = e.time;
      if (e.clutch == off && !e.locked) released = true;
    }
    EXPECT_GT(locked_at, t0) << "shift " << gears[k] << " -> " << to << ": no lock-up";
    EXPECT_TRUE(released) << "shift " << gears[k] << " -> " << to << ": no release";
    // Mean speed ratio engine / differential from the end of the shift to the next one.
    const auto a = static_cast<Eigen::Index>(std::round((t1 + 0.1) * 1000.0));
    const auto b = static_cast<Eigen::Index>(
        std::round(((k + 1 < starts.size() ? starts[k + 1] : o.t_end) - 0.05) * 1000.0));
    ASSERT_GT(b, a);
    const double ratio =
        r.omega.col(j1).segment(a, b - a).mean() / r.omega.col(j5b).segment(a, b - a).mean();
    const double expected = p.gear(to).i1 * p.gear(to).i2;
    EXPECT_NEAR(ratio, expected, 0.005 * expected) << "gear " << to;
  }
}

}  // namespace
}  // namespace sift::sim
