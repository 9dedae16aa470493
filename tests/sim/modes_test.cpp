// SPDX-License-Identifier: GPL-2.0-or-later
// Modal analysis: the paper's Table 2 (paper variant, 3rd gear), the consistent variant's
// regression file, a closed-form two-inertia case, sensitivities against finite differences.
#include "sift/sim/modes.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "sift/sim/dual_clutch.hpp"

namespace sift::sim {
namespace {

std::vector<Mode> dual_clutch_modes(int gear, InertiaVariant v) {
  const auto net = dual_clutch::gear_network(dual_clutch::Parameters{}, gear);
  return modes(assemble(net, {.variant = v}));
}

TEST(ModesTest, PaperVariantThirdGearReproducesTable2) {
  const auto m = dual_clutch_modes(3, InertiaVariant::paper);
  ASSERT_EQ(m.size(), 6U);
  EXPECT_TRUE(m[0].rigid);
  EXPECT_NEAR(m[0].frequency, 0.0, 1e-9);
  // Table 2: modes 3-6 within 0.05 %, damping ratios of modes 2-5 within 0.05 points.
  const double f[] = {33.21, 84.20, 356.81, 522.57};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(m[static_cast<std::size_t>(i + 2)].frequency, f[i], 5e-4 * f[i])
        << "mode " << i + 3;
  }
  const double z[] = {12.50, 22.03, 3.12, 0.12};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(100.0 * m[static_cast<std::size_t>(i + 1)].damping_paper, z[i], 0.05)
        << "mode " << i + 2;
  }
  // Mode 2 is printed as 1.60 Hz; the model gives 1.575 Hz (docs/model.md).
  EXPECT_NEAR(m[1].frequency, 1.575, 0.001);
}

TEST(ModesTest, ConsistentVariantMatchesRegressionFile) {
  std::ifstream in(std::string(SIFT_TEST_DATA_DIR) + "/sim/consistent_modes.csv");
  ASSERT_TRUE(in) << "tests/data/sim/consistent_modes.csv missing";
  std::string line;
  int rows = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("gear", 0) == 0) continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ss(line);
    int gear = 0;
    ss >> gear;
    const auto m = dual_clutch_modes(gear, InertiaVariant::consistent);
    for (std::size_t k = 1; k < 6; ++k) {
      double f = 0.0, z = 0.0;
      ss >> f >> z;
      EXPECT_NEAR(m[k].frequency, f, 1e-6 * f) << "gear " << gear << " mode " << k + 1;
      EXPECT_NEAR(100.0 * m[k].damping_paper, z, 1e-6) << "gear " << gear << " mode " << k + 1;
    }
    ++rows;
  }
  EXPECT_EQ(rows, 6);
}

TEST(ModesTest, TwoInertiasGiveClosedFormFrequency) {
  const double j1 = 0.3, j2 = 0.7, k = 5.0e4;
  Network net;
  net.nodes = {{"A", j1}, {"B", j2}};
  net.shafts = {{"S", "A", "B", k, 0.0, 1.0, 1.0}};
  const auto m = modes(assemble(net));
  ASSERT_EQ(m.size(), 2U);
  EXPECT_TRUE(m[0].rigid);
  const double expected = std::sqrt(k * (j1 + j2) / (j1 * j2)) / (2.0 * std::numbers::pi);
  EXPECT_NEAR(m[1].frequency, expected, 1e-9 * expected);
  EXPECT_NEAR(m[1].damping, 0.0, 1e-12);
  // Opposite motion, amplitude ratio −J1/J2.
  EXPECT_NEAR((m[1].shape(0) / m[1].shape(1)).real(), -j2 / j1, 1e-9);
}

TEST(ModesTest, GearRatioAtShaftEndEqualsMeshReduction) {
  // A shaft with ratio 3 at its far end is the same system as a mesh onto a reflected node.
  Network a;
  a.nodes = {{"A", 0.5}, {"B", 0.02}};
  a.shafts = {{"S", "A", "B", 1e4, 5.0, 1.0, 3.0}};
  Network b;
  b.nodes = {{"A", 0.5}, {"G", 0.02}, {"B", 1e-3}};
  b.meshes = {{"G", "B", 3.0, false}};
  b.shafts = {{"S", "A", "G", 1e4, 5.0, 1.0, 1.0}};
  const auto ma = assemble(a);
  const auto mb = assemble(b);
  EXPECT_NEAR(mb.M(1, 1), 1e-3 + 9.0 * 0.02, 1e-15);
  EXPECT_NEAR(mb.K(1, 1), 9.0 * 1e4, 1e-9);
  EXPECT_NEAR(ma.K(1, 1), 9.0 * 1e4, 1e-9);
  EXPECT_NEAR(ma.K(0, 1), -3.0 * 1e4, 1e-9);
  EXPECT_NEAR(mb.C(0, 1), -15.0, 1e-12);
}

TEST(ModesTest, DampingDefinitionsAgreeWhenLight) {
  const auto m = dual_clutch_modes(3, InertiaVariant::paper);
  for (std::size_t k = 1; k < m.size(); ++k) {
    const double zp = m[k].damping_paper;
    // ζ_usual = ζ_paper / sqrt(1 + ζ_paper²)
    EXPECT_NEAR(m[k].damping, zp / std::sqrt(1.0 + zp * zp), 1e-12);
  }
}

TEST(ModesTest, SensitivitiesMatchFiniteDifferences) {
  for (const auto v : {InertiaVariant::consistent, InertiaVariant::paper}) {
    const dual_clutch::Parameters p;
    const Network net = dual_clutch::gear_network(p, 2);
    const LinearModel lin = assemble(net, {.variant = v});
    const auto m = modes(lin);
    const Eigen::MatrixXcd s = inertia_sensitivities(net, lin, m, v);
    for (std::size_t j = 0; j < net.nodes.size(); ++j) {
      const double J = net.nodes[j].inertia;
      const double h = 1e-4 * J;
      Network up = net, dn = net;
      up.nodes[j].inertia += h;
      dn.nodes[j].inertia -= h;
      const auto mu = modes(assemble(up, {.variant = v}));
      const auto md = modes(assemble(dn, {.variant = v}));
      for (std::size_t r = 1; r < m.size(); ++r) {
        const std::complex<double> fd = (mu[r].eigenvalue - md[r].eigenvalue) / (2.0 * h);
        const auto an = s(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(j));
        const double scale = std::max(std::abs(fd), 1e-6 * std::abs(m[r].eigenvalue) / J);
        EXPECT_LT(std::abs(an - fd), 1e-4 * scale)
            << "mode " << r + 1 << " node " << net.nodes[j].name << " an " << an << " fd " << fd;
      }
    }
  }
}

TEST(ModesTest, RejectsBadNetworksNamingTheField) {
  Network net;
  net.nodes = {{"A", 1.0}, {"B", -2.0}};
  EXPECT_THAT([&] { (void)assemble(net); }, testing::ThrowsMessage<std::invalid_argument>(
                                                testing::HasSubstr("nodes[1] (B): inertia")));
  net.nodes[1].inertia = 2.0;
  net.shafts = {{"S", "A", "C", 1.0, 0.0, 1.0, 1.0}};
  EXPECT_THAT([&] { (void)assemble(net); }, testing::ThrowsMessage<std::invalid_argument>(
                                                testing::HasSubstr("shafts[0] (S): to = 'C'")));
  net.shafts = {{"S", "A", "B", 1.0, 0.0, 0.0, 1.0}};
  EXPECT_THAT([&] { (void)assemble(net); },
              testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("ratio_from")));
  net.shafts.clear();
  net.meshes = {{"A", "B", 2.0, false}, {"B", "A", 0.5, false}};
  EXPECT_THAT([&] { (void)assemble(net); },
              testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("cycle")));
  EXPECT_THAT([] { (void)dual_clutch::gear_network(dual_clutch::Parameters{}, 7); },
              testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("gear = 7")));
}

}  // namespace
}  // namespace sift::sim
