// SPDX-License-Identifier: GPL-2.0-or-later
// The extrema rules of the tools the presets reproduce, on hand-made signals whose answer is
// read off the tools' code (emd.m's extr, PyEMD's _find_extrema_simple, scipy's argrelextrema).
#include <gtest/gtest.h>

#include <vector>

#include "../../hht/src/extrema.hpp"

namespace {

namespace d = sift::hht::detail;
using d::ExtremaRule;

struct Found {
  d::ExtremaCounts c;
  std::vector<double> max_t, min_t;
};

Found find(const std::vector<double>& x, ExtremaRule rule) {
  const std::size_t cap = x.size() / 2 + 2;
  std::vector<double> mt(cap), mv(cap), nt(cap), nv(cap);
  const d::ExtremaOut out{mt.data(), mv.data(), nt.data(), nv.data()};
  Found f;
  f.c = d::find_extrema_general(x.data(), x.size(), &out, rule);
  f.max_t.assign(mt.begin(), mt.begin() + static_cast<std::ptrdiff_t>(f.c.maxima));
  f.min_t.assign(nt.begin(), nt.begin() + static_cast<std::ptrdiff_t>(f.c.minima));
  return f;
}

TEST(ExtremaRules, TwoSamplePlateau) {
  // Samples 2 and 3 tie at the top: Sift puts the maximum between them, emd.m on the second
  // (round of the 1-based middle 3.5 -> 4), PyEMD on the even one of 2.5 (2), scipy nowhere.
  const std::vector<double> x = {0.0, 1.0, 2.0, 2.0, 1.0, 0.5, 0.7};
  EXPECT_EQ(find(x, ExtremaRule::sift).max_t, std::vector<double>{2.5});
  EXPECT_EQ(find(x, ExtremaRule::emdm).max_t, std::vector<double>{3.0});
  EXPECT_EQ(find(x, ExtremaRule::pyemd).max_t, std::vector<double>{2.0});
  EXPECT_TRUE(find(x, ExtremaRule::strict).max_t.empty());
  // A plateau at 4..5 gives PyEMD 4 (4.5 to even), emd.m 5.
  const std::vector<double> y = {0.0, 1.0, 0.5, 1.0, 3.0, 3.0, 1.0, 2.0};
  EXPECT_EQ(find(y, ExtremaRule::pyemd).max_t, (std::vector<double>{1.0, 4.0}));
  EXPECT_EQ(find(y, ExtremaRule::emdm).max_t, (std::vector<double>{1.0, 5.0}));
}

TEST(ExtremaRules, PyemdIgnoresAFirstPlateauAtSampleOne) {
  // debs[0] == 1 drops the first flat run when it starts at sample 1 (the port of emd.m's
  // 1-based test); emd.m and Sift keep that plateau's minimum.
  const std::vector<double> x = {1.0, 0.0, 0.0, 1.0, 0.5, 2.0};
  EXPECT_EQ(find(x, ExtremaRule::pyemd).min_t, std::vector<double>{4.0});
  EXPECT_EQ(find(x, ExtremaRule::emdm).min_t, (std::vector<double>{2.0, 4.0}));
  EXPECT_EQ(find(x, ExtremaRule::sift).min_t, (std::vector<double>{1.5, 4.0}));
}

TEST(ExtremaRules, PyemdJudgesAPlateauAtSampleZeroByTheLastDifference) {
  // A flat start is no extremum for emd.m and Sift; PyEMD reads d[-1] (the last difference,
  // here rising) as the slope before it, so the start becomes a maximum at round(1 / 2) = 0.
  const std::vector<double> x = {2.0, 2.0, 1.0, 0.0, 1.0};
  EXPECT_EQ(find(x, ExtremaRule::pyemd).max_t, std::vector<double>{0.0});
  EXPECT_TRUE(find(x, ExtremaRule::emdm).max_t.empty());
  EXPECT_TRUE(find(x, ExtremaRule::sift).max_t.empty());
}

TEST(ExtremaRules, ZeroCrossings) {
  // Sift and libeemd count sign changes with zeros skipped; emd.m and PyEMD count products
  // x[i] x[i+1] < 0 plus one per run of exact zeros.
  const std::vector<double> x = {0.0, 1.0, 0.0, 1.0, -1.0, 0.0, 0.0, -1.0, 1.0};
  EXPECT_EQ(find(x, ExtremaRule::sift).c.zero_crossings, 2U);  // 1 -> -1, -1 -> 1
  EXPECT_EQ(find(x, ExtremaRule::emdm).c.zero_crossings, 5U);  // 2 products + 3 zero runs
  EXPECT_EQ(find(x, ExtremaRule::pyemd).c.zero_crossings, 5U);
}

}  // namespace
