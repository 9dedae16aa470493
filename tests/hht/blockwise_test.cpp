// SPDX-License-Identifier: GPL-2.0-or-later
// The block-wise Hilbert spectrum (sift/hht/blockwise.hpp) against the whole signal's, and the
// piecewise spectrum builder it rests on (HilbertSpectrumBuilder).
#include "sift/hht/blockwise.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "sift/hht/emd.hpp"
#include "signals.hpp"

namespace {

using namespace sift::hht;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr double kFs = 20000.0;

// Fixed siftings: a local stop rule, the same decision whatever span is decomposed.
EmdOptions fixed_siftings() {
  EmdOptions o;
  o.sifting.rule = StopRule::fixed;
  o.sifting.fixed_siftings = 10;
  return o;
}

// sum_b |a_b - b_b| / sum_b |b_b|: the relative L1 distance of two marginal spectra.
double relative_l1(const std::vector<double>& a, const std::vector<double>& b) {
  double diff = 0.0, norm = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    diff += std::abs(a[i] - b[i]);
    norm += std::abs(b[i]);
  }
  return diff / norm;
}

// The median over steps of |f_a - f_b| / f_b, steps with a frequency in both.
double median_relative_deviation(const RidgeTrack& a, const RidgeTrack& b) {
  std::vector<double> d;
  for (std::size_t j = 0; j < a.freqs.size(); ++j) {
    if (std::isfinite(a.freqs[j]) && std::isfinite(b.freqs[j]) && b.freqs[j] > 0.0) {
      d.push_back(std::abs(a.freqs[j] - b.freqs[j]) / b.freqs[j]);
    }
  }
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

TEST(HilbertSpectrumBuilder, PiecesGiveTheWholeSpectrum) {
  const std::vector<double> x = sift::test::recording(10000, kFs);
  const Decomposition d = emd(x, fixed_siftings());
  const Instantaneous inst = instantaneous(d, {.sample_rate = kFs});
  // Steps cut by the pieces (64), and steps longer than a piece (2500).
  for (const auto& [decimation, spread] :
       {std::pair{64, false}, std::pair{64, true}, std::pair{2500, false}}) {
    HilbertSpectrumOptions o;
    o.decimation = static_cast<std::size_t>(decimation);
    o.spread = spread;
    const HilbertSpectrum whole = hilbert_spectrum(inst, o);
    HilbertSpectrumBuilder b(inst.samples(), inst.imfs(), kFs, o);
    for (std::size_t first = 0; first < inst.samples(); first += 1000) {
      b.add(inst, first, std::min(inst.samples(), first + 1000));
    }
    const HilbertSpectrum pieces = b.finish();
    ASSERT_EQ(pieces.steps(), whole.steps());
    EXPECT_EQ(pieces.times, whole.times);
    EXPECT_EQ(pieces.offsets, whole.offsets);
    EXPECT_NEAR(pieces.total(), whole.total(), 1e-12 * whole.total());
    EXPECT_LT((pieces.dense() - whole.dense()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(HilbertSpectrumBuilder, RefusesTooManySamplesAndAnEarlyFinish) {
  const std::vector<double> x = sift::test::recording(2000, kFs);
  const Instantaneous inst = instantaneous(emd(x, fixed_siftings()), {.sample_rate = kFs});
  HilbertSpectrumBuilder b(1500, inst.imfs(), kFs, {});
  b.add(inst, 0, 1000);
  EXPECT_THAT([&] { b.add(inst, 1000, 2000); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("exceeds the samples still to add")));
  EXPECT_THAT([&] { (void)b.finish(); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("must be 1500")));
}

TEST(Blockwise, AutomaticImfCountGrowsWithTheOverlap) {
  EXPECT_EQ(blockwise_imfs(1), 1u);
  EXPECT_EQ(blockwise_imfs(4096), 12u);
  EXPECT_EQ(blockwise_imfs(16384), 14u);
  EXPECT_EQ(blockwise_imfs(20000), 14u);
}

TEST(Blockwise, OptionsAreValidated) {
  EXPECT_THAT(([] { BlockwiseOptions{.block = 0, .progress = {}}.validate(); }),
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("hht::BlockwiseOptions: block = 0 not in [1, inf)")));
  EXPECT_THAT(([] { BlockwiseOptions{.overlap = 0, .progress = {}}.validate(); }),
              ThrowsMessage<std::invalid_argument>(HasSubstr("overlap = 0")));
  EXPECT_THAT(([] { BlockwiseOptions{.imfs = 65, .progress = {}}.validate(); }),
              ThrowsMessage<std::invalid_argument>(HasSubstr("imfs = 65 not in [0, 64]")));
}

// The agreement docs/conventions-hht.md states, on 2^17 samples in 8 blocks (the documented
// figure is for 10^6 samples with the command's default blocks).
TEST(Blockwise, MarginalAndDominantTrackAgreeWithTheWholeSignalWithinOnePercent) {
  const std::size_t n = std::size_t{1} << 17;
  const std::vector<double> x = sift::test::recording(n, kFs);
  const InstantaneousOptions io{.sample_rate = kFs};
  HilbertSpectrumOptions so;
  so.decimation = 64;
  const HilbertSpectrum whole = hilbert_spectrum(instantaneous(emd(x, fixed_siftings()), io), so);
  std::size_t reads = 0, blocks = 0;
  const BlockwiseOptions bo{
      .block = 16384, .overlap = 4096, .progress = [&](std::size_t done, std::size_t total) {
        blocks = done;
        EXPECT_EQ(total, 8u);
      }};
  const HilbertSpectrum parts = blockwise_hilbert_spectrum(
      n,
      [&](std::size_t first, std::span<double> out) {
        ++reads;
        std::copy_n(x.begin() + static_cast<std::ptrdiff_t>(first), out.size(), out.begin());
      },
      fixed_siftings(), io, so, bo);
  EXPECT_EQ(reads, 8u);
  EXPECT_EQ(blocks, 8u);
  EXPECT_EQ(parts.imfs, 12u);
  ASSERT_EQ(parts.steps(), whole.steps());
  const double l1 = relative_l1(marginal_spectrum(parts).values, marginal_spectrum(whole).values);
  EXPECT_LT(l1, 0.01);
  const double dev = median_relative_deviation(dominant_track(parts), dominant_track(whole));
  EXPECT_LT(dev, 0.01);
  std::printf("block-wise against whole: marginal relative L1 %.4g, dominant median %.4g\n", l1,
              dev);
}

TEST(Blockwise, DecomposerGetsTheBlockPositionAndTheImfCount) {
  const std::size_t n = 5000;
  const std::vector<double> x = sift::test::recording(n, kFs);
  std::vector<std::pair<std::size_t, std::size_t>> spans;
  const auto s = blockwise_hilbert_spectrum(
      n,
      [&](std::size_t first, std::span<double> out) {
        std::copy_n(x.begin() + static_cast<std::ptrdiff_t>(first), out.size(), out.begin());
      },
      [&](std::span<const double> y, std::size_t first, std::size_t imfs) {
        spans.emplace_back(first, y.size());
        EXPECT_EQ(imfs, 3u);
        EmdOptions o = fixed_siftings();
        o.max_imfs = 5;  // more than asked: the extra ones are left out
        return emd(y, o);
      },
      {.sample_rate = kFs}, {}, {.block = 2000, .overlap = 300, .imfs = 3, .progress = {}});
  EXPECT_EQ(spans, (std::vector<std::pair<std::size_t, std::size_t>>{
                       {0, 2300}, {1700, 2600}, {3700, 1300}}));
  EXPECT_EQ(s.imfs, 3u);
  for (const auto& e : s.entries) EXPECT_LT(e.imf, 3u);
}

}  // namespace
