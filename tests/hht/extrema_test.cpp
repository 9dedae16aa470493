// SPDX-License-Identifier: GPL-2.0-or-later
#include "sift/hht/extrema.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "emd_signals.hpp"

namespace {

using sift::hht::find_extrema;
using ::testing::ElementsAre;
using ::testing::IsEmpty;

TEST(ExtremaTest, StrictExtremaAndZeroCrossings) {
  const std::vector<double> x = {0.0, 2.0, -1.0, 3.0, 1.0, -2.0, 0.5};
  const auto e = find_extrema(x);
  EXPECT_THAT(e.max_pos, ElementsAre(1.0, 3.0));
  EXPECT_THAT(e.max_val, ElementsAre(2.0, 3.0));
  EXPECT_THAT(e.min_pos, ElementsAre(2.0, 5.0));
  EXPECT_THAT(e.min_val, ElementsAre(-1.0, -2.0));
  // 0 -> 2 (zero start, no crossing), 2 -> -1, -1 -> 3, 1 -> -2, -2 -> 0.5: four crossings.
  EXPECT_EQ(e.zero_crossings, 4U);
}

TEST(ExtremaTest, PlateauCountsOnceAtItsMiddle) {
  // Even plateau of 2 at indices 1-2, odd plateau of 3 at 4-6, and a flat step (1, 1 between a
  // rise and a rise) at 8-9 which is no extremum.
  const std::vector<double> x = {0.0, 1.0, 1.0, 0.0, -1.0, -1.0, -1.0, 0.0, 0.5, 0.5, 2.0, 1.0};
  const auto e = find_extrema(x);
  EXPECT_THAT(e.max_pos, ElementsAre(1.5, 10.0));
  EXPECT_THAT(e.min_pos, ElementsAre(5.0));
  EXPECT_THAT(e.min_val, ElementsAre(-1.0));
}

TEST(ExtremaTest, EndsAndFlatSignalsHaveNoExtrema) {
  EXPECT_THAT(find_extrema(std::vector<double>{}).max_pos, IsEmpty());
  EXPECT_THAT(find_extrema(std::vector<double>{1.0}).max_pos, IsEmpty());
  const std::vector<double> flat(10, 3.0);
  const auto f = find_extrema(flat);
  EXPECT_THAT(f.max_pos, IsEmpty());
  EXPECT_THAT(f.min_pos, IsEmpty());
  EXPECT_EQ(f.zero_crossings, 0U);
  // A plateau touching the start is no extremum either.
  const auto s = find_extrema(std::vector<double>{1.0, 1.0, 0.0, 1.0});
  EXPECT_THAT(s.max_pos, IsEmpty());
  EXPECT_THAT(s.min_pos, ElementsAre(2.0));
}

TEST(ExtremaTest, ZeroTouchIsNoCrossing) {
  EXPECT_EQ(find_extrema(std::vector<double>{1.0, 0.0, 1.0, 0.0, -1.0}).zero_crossings, 1U);
}

TEST(ExtremaTest, AlternatingSignal) {
  std::vector<double> x(9);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = (i % 2 == 0) ? 1.0 : -1.0;
  const auto e = find_extrema(x);
  EXPECT_THAT(e.max_pos, ElementsAre(2.0, 4.0, 6.0));
  EXPECT_THAT(e.min_pos, ElementsAre(1.0, 3.0, 5.0, 7.0));
  EXPECT_EQ(e.zero_crossings, 8U);
}

TEST(ExtremaTest, ParabolicRefinementFindsTheVertexOfAParabola) {
  // Samples of -(i - 3.3)^2: the vertex of the parabola through any three samples is exact.
  std::vector<double> x(8);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double d = static_cast<double>(i) - 3.3;
    x[i] = -d * d;
  }
  const auto e = find_extrema(x, true);
  ASSERT_EQ(e.max_pos.size(), 1U);
  // Exact in exact arithmetic; a few ulps of the sample values (~10) in doubles.
  EXPECT_NEAR(e.max_pos[0], 3.3, 1e-13);
  EXPECT_NEAR(e.max_val[0], 0.0, 1e-13);
  // Plateaus are left at their middle.
  const auto p = find_extrema(std::vector<double>{0.0, 1.0, 1.0, 1.0, 0.0}, true);
  EXPECT_THAT(p.max_pos, ElementsAre(2.0));
}

TEST(ExtremaTest, WhiteNoiseHasAboutTwoThirdsExtrema) {
  // For i.i.d. continuous samples each interior point is a maximum with probability 1/3 and a
  // minimum with probability 1/3. n = 30000: the standard error of each share is ~0.3%.
  const auto x = sift::test::white_noise(30000, 7);
  const auto e = find_extrema(x);
  EXPECT_NEAR(static_cast<double>(e.max_pos.size()) / 30000.0, 1.0 / 3.0, 0.01);
  EXPECT_NEAR(static_cast<double>(e.min_pos.size()) / 30000.0, 1.0 / 3.0, 0.01);
  // Maxima and minima alternate.
  for (std::size_t k = 0; k + 1 < e.max_pos.size() && k + 1 < e.min_pos.size(); ++k) {
    const bool max_first = e.max_pos[0] < e.min_pos[0];
    if (max_first) {
      ASSERT_LT(e.max_pos[k], e.min_pos[k]);
      ASSERT_LT(e.min_pos[k], e.max_pos[k + 1]);
    } else {
      ASSERT_LT(e.min_pos[k], e.max_pos[k]);
      ASSERT_LT(e.max_pos[k], e.min_pos[k + 1]);
    }
  }
}

}  // namespace
