// SPDX-License-Identifier: GPL-2.0-or-later
// Each envelope interpolant alone, through hht::interpolate.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "sift/hht/interpolation.hpp"

namespace {

using sift::hht::interpolate;
using sift::hht::Spline;

std::vector<double> grid(double a, double b, std::size_t m) {
  std::vector<double> g(m);
  for (std::size_t i = 0; i < m; ++i) {
    g[i] = a + (b - a) * static_cast<double>(i) / static_cast<double>(m - 1);
  }
  return g;
}

double cubic(double x) { return 0.5 * x * x * x - 2.0 * x * x + x - 3.0; }

const std::vector<double> kT = {-1.0, -0.3, 0.4, 1.7, 2.2, 3.9, 5.0};

TEST(SplineTest, NotAKnotReproducesACubic) {
  std::vector<double> v;
  for (double t : kT) v.push_back(cubic(t));
  const auto q = grid(-2.0, 6.0, 161);  // also outside the knots: the end pieces extend
  const auto y = interpolate(Spline::not_a_knot, kT, v, q);
  // |cubic| <= ~60 on [-2, 6]; the Thomas solve loses a few digits to the spread of spacings:
  // 1e-11 absolute is ~100 ulps of the values.
  for (std::size_t i = 0; i < q.size(); ++i) EXPECT_NEAR(y[i], cubic(q[i]), 1e-11) << q[i];
}

TEST(SplineTest, NotAKnotOnFourKnotsIsTheirCubic) {
  const std::vector<double> t = {0.0, 1.0, 2.5, 3.0};
  std::vector<double> v;
  for (double s : t) v.push_back(cubic(s));
  const auto q = grid(0.0, 3.0, 31);
  const auto y = interpolate(Spline::not_a_knot, t, v, q);
  for (std::size_t i = 0; i < q.size(); ++i) EXPECT_NEAR(y[i], cubic(q[i]), 1e-12);
}

TEST(SplineTest, NotAKnotOnThreeKnotsIsTheirParabola) {
  const std::vector<double> t = {0.0, 1.0, 3.0};
  const std::vector<double> v = {1.0, 0.0, 4.0};  // p(x) = 1 - 7/3 x + 4/3 x^2 ... checked below
  const auto q = grid(-1.0, 4.0, 21);
  const auto y = interpolate(Spline::not_a_knot, t, v, q);
  // Lagrange form of the parabola through the three knots.
  for (std::size_t i = 0; i < q.size(); ++i) {
    const double x = q[i];
    const double p = 1.0 * (x - 1.0) * (x - 3.0) / 3.0 + 0.0 + 4.0 * (x - 0.0) * (x - 1.0) / 6.0;
    EXPECT_NEAR(y[i], p, 1e-13);
  }
}

TEST(SplineTest, OneAndTwoKnots) {
  EXPECT_THAT(interpolate(Spline::not_a_knot, std::vector<double>{2.0}, std::vector<double>{5.0},
                          std::vector<double>{-1.0, 2.0, 9.0}),
              ::testing::ElementsAre(5.0, 5.0, 5.0));
  for (Spline k : {Spline::not_a_knot, Spline::natural, Spline::pchip, Spline::akima}) {
    const auto y = interpolate(k, std::vector<double>{0.0, 2.0}, std::vector<double>{1.0, 3.0},
                               std::vector<double>{-1.0, 1.0, 4.0});
    EXPECT_THAT(y, ::testing::ElementsAre(0.0, 2.0, 5.0));
  }
}

TEST(SplineTest, NaturalHasZeroSecondDerivativeAtTheEnds) {
  const std::vector<double> v = {0.3, -1.0, 2.0, 0.5, 1.5, -0.7, 0.2};
  const double h = 1e-3;
  for (double end : {kT.front(), kT.back()}) {
    const auto y = interpolate(Spline::natural, kT, v, std::vector<double>{end - h, end, end + h});
    // The end piece is one cubic on both sides of the end knot, so the central second
    // difference is exactly p''(end) up to rounding: ~eps * |v| / h^2 = 2e-10.
    EXPECT_NEAR((y[0] - 2.0 * y[1] + y[2]) / (h * h), 0.0, 1e-8) << end;
  }
  // And it still interpolates.
  EXPECT_NEAR(interpolate(Spline::natural, kT, v, std::vector<double>{kT[3]})[0], v[3], 1e-14);
}

TEST(SplineTest, PchipKeepsMonotoneDataMonotone) {
  const std::vector<double> t = {0.0, 1.0, 2.0, 2.5, 4.0, 6.0, 6.2};
  const std::vector<double> v = {0.0, 0.1, 0.2, 5.0, 5.1, 5.1, 10.0};
  const auto q = grid(0.0, 6.2, 2000);
  const auto y = interpolate(Spline::pchip, t, v, q);
  for (std::size_t i = 1; i < q.size(); ++i) ASSERT_GE(y[i], y[i - 1]) << q[i];
  // On the flat piece [4, 6] it is exactly flat.
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (q[i] >= 4.0 && q[i] <= 6.0) {
      ASSERT_EQ(y[i], 5.1) << q[i];
    }
  }
  // The not-a-knot spline overshoots on the same data: the property is not trivially true.
  const auto s = interpolate(Spline::not_a_knot, t, v, q);
  bool overshoot = false;
  for (std::size_t i = 1; i < q.size(); ++i) overshoot = overshoot || s[i] < s[i - 1];
  EXPECT_TRUE(overshoot);
}

TEST(SplineTest, AkimaReproducesLinearData) {
  std::vector<double> v;
  for (double t : kT) v.push_back(2.5 * t - 1.0);
  const auto q = grid(-2.0, 6.0, 81);
  const auto y = interpolate(Spline::akima, kT, v, q);
  for (std::size_t i = 0; i < q.size(); ++i) EXPECT_NEAR(y[i], 2.5 * q[i] - 1.0, 1e-13);
}

TEST(SplineTest, AllInterpolate) {
  const std::vector<double> v = {0.3, -1.0, 2.0, 0.5, 1.5, -0.7, 0.2};
  for (Spline k : {Spline::not_a_knot, Spline::natural, Spline::pchip, Spline::akima}) {
    const auto y = interpolate(k, kT, v, kT);
    for (std::size_t i = 0; i < kT.size(); ++i) EXPECT_NEAR(y[i], v[i], 1e-14);
  }
}

TEST(SplineTest, RejectsBadKnots) {
  EXPECT_THROW((void)interpolate(Spline::pchip, std::vector<double>{0.0, 0.0},
                                 std::vector<double>{1.0, 2.0}, std::vector<double>{}),
               std::invalid_argument);
  EXPECT_THROW((void)interpolate(Spline::pchip, std::vector<double>{}, std::vector<double>{},
                                 std::vector<double>{}),
               std::invalid_argument);
}

}  // namespace
