// SPDX-License-Identifier: GPL-2.0-or-later
// The compatibility presets reproduce their tools: the same IMF count, the same siftings per IMF
// and IMFs within 1e-9 of max|x| of what emd.m, PyEMD, libeemd and the emd package computed on
// white noise (where stopping decisions are most sensitive) and on a step with plateaus
// (tests/data/emd/README.md says where the files come from).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "npy.hpp"
#include "sift/hht/emd.hpp"
#include "sift/hht/presets.hpp"

namespace {

using sift::hht::Decomposition;
using sift::test::NpyArray;
using sift::test::read_npy;

NpyArray data(const std::string& file) {
  return read_npy(std::string(SIFT_TEST_DATA_DIR) + "/emd/" + file);
}

struct Case {
  const char* signal;
  const char* preset;
  const char* tool;
  std::vector<unsigned> siftings;  // empty: the tool does not report them
};

class ReferencePreset : public ::testing::TestWithParam<Case> {};

TEST_P(ReferencePreset, ReproducesTheTool) {
  const Case& c = GetParam();
  const NpyArray x = data(std::string(c.signal) + ".signal.npy");
  const NpyArray want = data(std::string(c.signal) + "." + c.tool + ".npy");
  const Decomposition d = sift::hht::emd(x.data, sift::hht::preset(c.preset));
  // The tool's columns: IMFs then the residue.
  ASSERT_EQ(d.size() + 1, want.cols) << c.preset << " on " << c.signal;
  double scale = 0.0;
  for (double v : x.data) scale = std::max(scale, std::abs(v));
  double worst = 0.0;
  for (std::size_t i = 0; i < x.rows; ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    for (std::size_t k = 0; k < d.size(); ++k) {
      worst = std::max(worst, std::abs(d.imfs(r, static_cast<Eigen::Index>(k)) - want.at(i, k)));
    }
    worst = std::max(worst, std::abs(d.residual(r) - want.at(i, d.size())));
  }
  EXPECT_LE(worst / scale, 1e-9) << c.preset << " on " << c.signal;
  if (!c.siftings.empty()) {
    std::vector<unsigned> got;
    for (const auto& s : d.stats) got.push_back(s.siftings);
    EXPECT_EQ(got, c.siftings) << c.preset << " on " << c.signal;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Tools, ReferencePreset,
    ::testing::Values(Case{"noise_s1", "rilling", "emdm", {24, 18, 10, 10, 7, 14, 7, 8, 4, 6, 4}},
                      Case{"noise_s1", "pyemd", "pyemd", {27, 12, 11, 4, 3, 3, 2, 2, 3}},
                      Case{
                          "noise_s1", "libeemd", "libeemd", {33, 38, 29, 10, 7, 10, 6, 4, 5, 5, 5}},
                      Case{"noise_s1", "emd", "quinn_sift", {}},
                      Case{"step_tone", "rilling", "emdm", {1, 22, 9, 2}},
                      Case{"step_tone", "pyemd", "pyemd", {2, 11, 11}},
                      Case{"step_tone", "libeemd", "libeemd", {5, 16, 4, 4, 5, 5, 5, 5, 5}},
                      Case{"step_tone", "emd", "quinn_sift", {}}),
    [](const ::testing::TestParamInfo<Case>& i) {
      return std::string(i.param.signal) + "_" + i.param.preset;
    });

TEST(ReferencePresetBits, LibeemdIsBitForBit) {
  // libeemd's own spline arithmetic is reproduced: not just close, equal.
  const NpyArray x = data("noise_s1.signal.npy");
  const NpyArray want = data("noise_s1.libeemd.npy");
  const Decomposition d = sift::hht::emd(x.data, sift::hht::preset("libeemd"));
  ASSERT_EQ(d.size() + 1, want.cols);
  for (std::size_t i = 0; i < x.rows; ++i) {
    for (std::size_t k = 0; k < d.size(); ++k) {
      ASSERT_EQ(d.imfs(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)), want.at(i, k))
          << "sample " << i << " IMF " << k + 1;
    }
  }
}

}  // namespace

namespace {

TEST(ReferenceMaskSift, IsTheEmdPackagesMaskSift) {
  // emd 0.4's mask_sift(x) with its defaults: the first mask from the unmasked first IMF's zero
  // crossings, then halving, four phases, amplitudes from std(x) and the previous IMF's std.
  for (const char* signal : {"noise_s1", "step_tone"}) {
    const NpyArray x = data(std::string(signal) + ".signal.npy");
    const NpyArray want = data(std::string(signal) + ".quinn_mask.npy");
    const Decomposition d = sift::hht::mask_emd(x.data, sift::hht::preset("emd"));
    ASSERT_EQ(d.size() + 1, want.cols) << signal;
    double scale = 0.0, worst = 0.0;
    for (double v : x.data) scale = std::max(scale, std::abs(v));
    for (std::size_t i = 0; i < x.rows; ++i) {
      for (std::size_t k = 0; k < d.size(); ++k) {
        worst = std::max(
            worst, std::abs(d.imfs(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) -
                            want.at(i, k)));
      }
    }
    EXPECT_LE(worst / scale, 1e-9) << signal;
  }
}

TEST(ReferenceMaskSift, ValidatesItsOptions) {
  const std::vector<double> x(100, 1.0);
  sift::hht::MaskOptions m;
  m.frequencies = {0.7};
  EXPECT_THROW((void)sift::hht::mask_emd(x, {}, m), std::invalid_argument);
  m.frequencies = {0.1};
  m.phases = 0;
  EXPECT_THROW((void)sift::hht::mask_emd(x, {}, m), std::invalid_argument);
}

}  // namespace
