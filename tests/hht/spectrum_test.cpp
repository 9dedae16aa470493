// SPDX-License-Identifier: GPL-2.0-or-later
// The Hilbert spectrum and what is read from it (sift/hht/spectrum.hpp): energy balance, bin
// assignment, the marginal spectrum, band energies, the dominant track and the order view.
#include "sift/hht/spectrum.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "sift/hht/emd.hpp"
#include "signals.hpp"

namespace {

using namespace sift::hht;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr double kPi = std::numbers::pi;
constexpr double kFs = 1000.0;
constexpr std::size_t kN = 4000;

// Columns of whole-period tones: their FFT analytic signal is exact (cos -> cos + i sin), so
// the instantaneous attributes are exact and every identity below holds to rounding.
Eigen::MatrixXd whole_period_tones(const std::vector<std::pair<double, double>>& freq_amp) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(kN), static_cast<Eigen::Index>(freq_amp.size()));
  for (std::size_t k = 0; k < freq_amp.size(); ++k) {
    const auto x = sift::test::tone(kN, kFs, freq_amp[k].first, freq_amp[k].second, 0.7);
    for (std::size_t i = 0; i < kN; ++i)
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = x[i];
  }
  return m;
}

Instantaneous analytic(const Eigen::MatrixXd& imfs, EndTreatment ends = EndTreatment::none) {
  InstantaneousOptions o;
  o.sample_rate = kFs;
  o.end_treatment = ends;
  return instantaneous(Eigen::Ref<const Eigen::MatrixXd>(imfs), o);
}

double sum_of_squares(const Eigen::MatrixXd& m) { return m.array().square().sum(); }

TEST(SpectrumTest, EnergyEqualsTheImfEnergyUnderTheHalfSquareScaling) {
  // Cells hold a^2 / 2; for a whole-period tone a is constant and sum a^2/2 = sum c^2 exactly.
  const auto imfs = whole_period_tones({{50.0, 1.0}, {120.0, 0.5}, {7.25, 2.0}});
  const auto inst = analytic(imfs);
  HilbertSpectrumOptions so;
  so.exclude = 0;  // every sample counts
  const auto s = hilbert_spectrum(inst, so);
  const double want = sum_of_squares(imfs);
  std::printf("[ measured ] exact case: total %.15g vs sum c^2 %.15g\n", s.total(), want);
  EXPECT_NEAR(s.total(), want, 1e-9 * want);
  // The dense view holds the same energy (times the block size, 1 here).
  EXPECT_NEAR(s.dense().sum(), want, 1e-9 * want);
  // Decimation averages over blocks: the total (sum of block_size x column) is unchanged,
  // also with a last block shorter than the others (4000 = 571 * 7 + 3).
  so.decimation = 7;
  const auto d = hilbert_spectrum(inst, so);
  EXPECT_EQ(d.steps(), 572u);
  EXPECT_EQ(d.block_size(571), 3u);
  EXPECT_NEAR(d.total(), want, 1e-9 * want);
}

TEST(SpectrumTest, EnergyBalanceHoldsForAnEmdOfTwoTones) {
  // A real decomposition: sum a^2/2 differs from sum c^2 by (1/2) sum a^2 cos(2 phi), which
  // averages out over the ~200 periods here, and by the end treatment; IMFs mixing modes
  // near the ends add a little. Measured: below 0.5 %; required: 2 %.
  std::vector<double> x(kN);
  for (std::size_t i = 0; i < kN; ++i) {
    const double t = static_cast<double>(i) / kFs;
    x[i] = std::cos(2.0 * kPi * 53.0 * t + 0.3) + 0.6 * std::cos(2.0 * kPi * 9.1 * t);
  }
  const auto dec = emd(x);
  ASSERT_GE(dec.size(), 2u);
  InstantaneousOptions io;
  io.sample_rate = kFs;
  const auto inst = instantaneous(dec, io);
  HilbertSpectrumOptions so;
  so.exclude = 0;
  const auto s = hilbert_spectrum(inst, so);
  const double want = sum_of_squares(dec.imfs);
  const double rel = std::abs(s.total() - want) / want;
  std::printf("[ measured ] EMD case: total vs sum c^2 rel. error %.3g\n", rel);
  EXPECT_LT(rel, 2e-2);
}

TEST(SpectrumTest, BinsAreAssignedByEdgesOnLinearAndLogGrids) {
  const FrequencyGrid lin{0.0, 500.0, 50, FrequencyScale::linear};
  EXPECT_EQ(lin.bin_of(0.0), 0);
  EXPECT_EQ(lin.bin_of(105.0), 10);
  EXPECT_EQ(lin.bin_of(110.0), 11);  // a lower edge belongs to its bin
  EXPECT_EQ(lin.bin_of(500.0), 49);  // fmax itself: the last bin
  EXPECT_EQ(lin.bin_of(500.1), -1);
  EXPECT_EQ(lin.bin_of(-1.0), -1);
  EXPECT_EQ(lin.bin_of(std::nan("")), -1);
  EXPECT_DOUBLE_EQ(lin.centres()[10], 105.0);
  const FrequencyGrid lg{10.0, 1000.0, 20, FrequencyScale::log};
  // log10(105 / 10) / 2 * 20 = 10.21 -> bin 10, whose edges are 100 and 125.9.
  EXPECT_EQ(lg.bin_of(105.0), 10);
  EXPECT_NEAR(lg.edges()[10], 100.0, 1e-9);
  EXPECT_NEAR(lg.centres()[10], std::sqrt(100.0 * 100.0 * std::pow(10.0, 0.1)), 1e-9);
  EXPECT_EQ(lg.bin_of(9.99), -1);

  // A 105 Hz tone lands in bin 10 of the linear grid at every sample.
  const auto inst = analytic(whole_period_tones({{105.0, 1.0}}));
  HilbertSpectrumOptions so;
  so.grid = lin;
  so.exclude = 0;
  const auto s = hilbert_spectrum(inst, so);
  ASSERT_EQ(s.steps(), kN);
  for (std::size_t j = 0; j < s.steps(); ++j) {
    ASSERT_EQ(s.step(j).size(), 1u);
    EXPECT_EQ(s.step(j)[0].bin, 10u);
    EXPECT_NEAR(s.step(j)[0].frequency, 105.0, 1e-9);
    EXPECT_NEAR(s.step(j)[0].value, 0.5, 1e-12);  // a^2 / 2, a = 1
  }
  // The same entries on the log grid through dense(grid).
  const auto dl = s.dense(lg);
  EXPECT_NEAR(dl.col(10).sum(), 0.5 * static_cast<double>(kN), 1e-9);
  EXPECT_NEAR(dl.sum(), dl.col(10).sum(), 1e-12);
}

TEST(SpectrumTest, StorageIsSparseWithAtMostKEntriesPerStep) {
  const auto imfs = whole_period_tones({{50.0, 1.0}, {50.0, 0.5}, {220.0, 0.2}});
  const auto s = hilbert_spectrum(analytic(imfs), {});
  std::size_t most = 0;
  for (std::size_t j = 0; j < s.steps(); ++j) most = std::max(most, s.step(j).size());
  EXPECT_LE(most, 3u);
  EXPECT_LE(s.entries.size(), 3 * kN);
  // Two IMFs in one bin stay two entries (so the dominant track can name the IMF), sorted by
  // (bin, imf).
  const auto st = s.step(kN / 2);
  ASSERT_EQ(st.size(), 3u);
  EXPECT_EQ(st[0].bin, st[1].bin);
  EXPECT_EQ(st[0].imf, 0u);
  EXPECT_EQ(st[1].imf, 1u);
}

TEST(SpectrumTest, AmplitudeValueAndExcludedSamples) {
  const auto imfs = whole_period_tones({{50.0, 2.0}});
  auto inst = analytic(imfs);
  HilbertSpectrumOptions so;
  so.value = SpectrumValue::amplitude;
  so.exclude = 0;
  EXPECT_NEAR(hilbert_spectrum(inst, so).total(), 2.0 * static_cast<double>(kN), 1e-8);
  // Flag 100 samples unreliable (and no others): with the default exclusion they no longer
  // count.
  inst.flags.setZero();
  for (Eigen::Index i = 0; i < 100; ++i) inst.flags(i, 0) = kLowAmplitude;
  so.exclude = kUnreliable;
  EXPECT_NEAR(hilbert_spectrum(inst, so).total(), 2.0 * static_cast<double>(kN - 100), 1e-8);
}

TEST(SpectrumTest, MarginalSpectrumAndBandEnergy) {
  // Tones on bin centres, so that rounding cannot move them across an edge.
  const auto imfs = whole_period_tones({{52.5, 1.0}, {122.5, 0.5}});
  HilbertSpectrumOptions so;
  so.grid = {0.0, 200.0, 40, FrequencyScale::linear};  // 5 Hz bins: 52.5 -> 10, 122.5 -> 24
  so.exclude = 0;
  so.decimation = 10;
  const auto s = hilbert_spectrum(analytic(imfs), so);
  const auto m = marginal_spectrum(s);
  ASSERT_EQ(m.values.size(), 40u);
  // Time mean of a^2/2: 0.5 and 0.125.
  EXPECT_NEAR(m.values[10], 0.5, 1e-12);
  EXPECT_NEAR(m.values[24], 0.125, 1e-12);
  EXPECT_NEAR(m.freqs[10], 52.5, 1e-12);
  double rest = 0.0;
  for (std::size_t b = 0; b < 40; ++b) rest += (b == 10 || b == 24) ? 0.0 : m.values[b];
  EXPECT_EQ(rest, 0.0);
  const auto low = band_energy(s, {40.0, 60.0});
  const auto all = instantaneous_energy(s);
  ASSERT_EQ(low.size(), kN / 10);
  for (std::size_t j = 0; j < low.size(); ++j) {
    EXPECT_NEAR(low[j], 0.5, 1e-12);
    EXPECT_NEAR(all[j], 0.625, 1e-12);
  }
  EXPECT_NEAR(s.times[0], 0.0045, 1e-15);  // middle of samples 0..9
}

TEST(SpectrumTest, DominantTrackSwitchesWithinOneStepOfTheTruth) {
  // 40 Hz for 2 s, then 120 Hz (phase-continuous). EMD, analytic IF, a 20 ms-step spectrum.
  std::vector<double> x(kN);
  double phase = 0.0;
  for (std::size_t i = 0; i < kN; ++i) {
    x[i] = std::cos(phase);
    phase += 2.0 * kPi * (i < kN / 2 ? 40.0 : 120.0) / kFs;
  }
  const auto dec = emd(x);
  InstantaneousOptions io;
  io.sample_rate = kFs;
  const auto inst = instantaneous(dec, io);
  HilbertSpectrumOptions so;
  so.grid = {0.0, 250.0, 125, FrequencyScale::linear};
  so.decimation = 20;
  const auto s = hilbert_spectrum(inst, so);
  const double step = 20.0 / kFs;
  for (double penalty : {0.0, 0.05}) {
    DominantTrackOptions to;
    to.jump_penalty = penalty;
    to.max_jump = 5;
    const auto t = dominant_track(s, to);
    ASSERT_EQ(t.freqs.size(), s.steps());
    double switched = -1.0;
    for (std::size_t j = 0; j < t.freqs.size(); ++j) {
      if (!std::isnan(t.freqs[j]) && t.freqs[j] > 80.0) {
        switched = t.times[j];
        break;
      }
    }
    std::printf("[ measured ] dominant track (penalty %g) switches at %.4f s (truth 2.0)\n",
                penalty, switched);
    EXPECT_NEAR(switched, 2.0, step) << penalty;
    // Away from the switch, the track sits on the tones (within a 2 Hz bin) and on IMF 1.
    for (std::size_t j = 5; j + 5 < t.freqs.size(); ++j) {
      if (std::abs(t.times[j] - 2.0) < 0.1) continue;
      const double want = t.times[j] < 2.0 ? 40.0 : 120.0;
      EXPECT_NEAR(t.freqs[j], want, 2.0) << j;
      EXPECT_EQ(t.imf[j], 0) << j;
    }
  }
}

TEST(SpectrumTest, RidgeContinuityIgnoresAOneStepBurst) {
  // IMF 0: 61 Hz throughout. IMF 1: a 201 Hz burst for one step (stronger than the tone).
  // Both sit on 2 Hz bin centres. Without continuity the track jumps to the burst; with a
  // jump penalty it does not, since leaving the ridge for one step costs 2 x 0.01 x 70^2 = 98
  // >> ln(4) gained.
  auto imfs = whole_period_tones({{61.0, 1.0}, {201.0, 2.0}});
  auto inst = analytic(imfs);
  for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(kN); ++i) {
    if (i < 2000 || i >= 2010) inst.amplitude(i, 1) = 0.0;
  }
  HilbertSpectrumOptions so;
  so.grid = {0.0, 400.0, 200, FrequencyScale::linear};
  so.decimation = 10;
  const auto s = hilbert_spectrum(inst, so);
  DominantTrackOptions to;
  const auto free = dominant_track(s, to);
  EXPECT_NEAR(free.freqs[200], 201.0, 1e-9);
  EXPECT_EQ(free.imf[200], 1);
  to.jump_penalty = 0.01;
  const auto ridge = dominant_track(s, to);
  EXPECT_NEAR(ridge.freqs[200], 61.0, 1e-9);
  EXPECT_EQ(ridge.imf[200], 0);
  EXPECT_NEAR(ridge.values[200], 0.5, 1e-12);
  // A band that excludes the tone leaves steps empty: NaN frequency, zero energy, imf -1.
  to.band.fmin = 100.0;
  const auto band = dominant_track(s, to);
  EXPECT_TRUE(std::isnan(band.freqs[10]));
  EXPECT_EQ(band.values[10], 0.0);
  EXPECT_EQ(band.imf[10], -1);
  EXPECT_NEAR(band.freqs[200], 201.0, 1e-9);
}

TEST(SpectrumTest, OrderSpectrumPutsAnOrderTwoComponentAtOrderTwo) {
  // Shaft speed 600 -> 3000 rpm (10 -> 50 Hz) over 4 s; the signal is the second order.
  std::vector<double> rpm(kN), x(kN);
  double shaft = 0.0;
  for (std::size_t i = 0; i < kN; ++i) {
    rpm[i] = 600.0 + 2400.0 * static_cast<double>(i) / static_cast<double>(kN - 1);
    x[i] = std::cos(2.0 * shaft);
    shaft += 2.0 * kPi * rpm[i] / 60.0 / kFs;
  }
  InstantaneousOptions io;
  io.sample_rate = kFs;
  const auto inst = instantaneous(Eigen::Map<const Eigen::MatrixXd>(x.data(), kN, 1), io);
  OrderSpectrumOptions oo;
  oo.orders = {0.0, 8.0, 80, FrequencyScale::linear};  // 0.1-order bins: 2.0 -> bin 20
  oo.rpm_bins = 24;
  const auto o = order_spectrum(inst, rpm, oo);
  ASSERT_EQ(o.values.rows(), 24);
  ASSERT_EQ(o.values.cols(), 80);
  EXPECT_NEAR(o.rpm.front(), 650.0, 1e-6);  // 100-rpm bins from 600 to 3000
  for (Eigen::Index r = 1; r + 1 < 24; ++r) {
    Eigen::Index best = 0;
    o.values.row(r).maxCoeff(&best);
    // Order 2 within one 0.1-order bin (the shaft phase is integrated with a 1-sample lag,
    // which shifts the order by under 1e-3).
    EXPECT_NEAR(o.orders[static_cast<std::size_t>(best)], 2.0, 0.1) << r;
    // The mean of a^2/2 over the samples in the bin: 0.5, to the analytic IF's 1e-3.
    EXPECT_NEAR(o.values.row(r).sum(), 0.5, 5e-3) << r;
  }
}

TEST(SpectrumTest, GaussianSmoothingKeepsConstantsAndSpreadsPeaks) {
  sift::fft::RowMatrix<double> c = sift::fft::RowMatrix<double>::Constant(20, 30, 3.0);
  const auto sc = gaussian_smooth(c, 2.0, 1.5);
  EXPECT_NEAR((sc.array() - 3.0).abs().maxCoeff(), 0.0, 1e-12);
  sift::fft::RowMatrix<double> p = sift::fft::RowMatrix<double>::Zero(41, 41);
  p(20, 20) = 1.0;
  const auto sp = gaussian_smooth(p, 2.0, 3.0);
  EXPECT_NEAR(sp.sum(), 1.0, 1e-12);  // well inside: no kernel mass lost
  EXPECT_GT(sp(20, 23), 0.0);
  EXPECT_LT(sp(20, 20), 1.0);
  EXPECT_NEAR(sp(18, 20) / sp(20, 20), std::exp(-0.5), 1e-12);  // sigma 2 along the steps
  EXPECT_EQ(gaussian_smooth(p, 0.0, 0.0), p);
}

TEST(SpectrumContractTest, RejectsBadGridsAndOptions) {
  const auto inst = analytic(whole_period_tones({{50.0, 1.0}}));
  HilbertSpectrumOptions so;
  so.grid = {100.0, 50.0, 10, FrequencyScale::linear};
  EXPECT_THAT([&] { (void)hilbert_spectrum(inst, so); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("fmax")));
  so.grid = {0.0, 500.0, 10, FrequencyScale::log};
  EXPECT_THAT([&] { (void)hilbert_spectrum(inst, so); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("fmin")));
  so.grid = {0.0, 500.0, 0, FrequencyScale::linear};
  EXPECT_THAT([&] { (void)hilbert_spectrum(inst, so); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("bins")));
  so.grid = {};
  so.decimation = 0;
  EXPECT_THAT([&] { (void)hilbert_spectrum(inst, so); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("decimation")));
  so.decimation = 1;
  so.value = SpectrumValue::amplitude;
  const auto amp = hilbert_spectrum(inst, so);
  EXPECT_THAT(
      [&] {
        (void)band_energy(amp, {0.0, 10.0});
      },
      ThrowsMessage<std::invalid_argument>(HasSubstr("energy")));
  EXPECT_THAT([&] { (void)amp.step(amp.steps()); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("step")));
  DominantTrackOptions to;
  to.jump_penalty = -1.0;
  EXPECT_THAT([&] { (void)dominant_track(amp, to); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("jump_penalty")));
  const std::vector<double> rpm(10, 1000.0);
  EXPECT_THAT([&] { (void)order_spectrum(inst, rpm); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("rpm.size()")));
  const std::vector<double> stopped(kN, 0.0);
  EXPECT_THAT([&] { (void)order_spectrum(inst, stopped); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("rpm")));
  // An empty input gives an empty spectrum, not an error.
  const auto none = hilbert_spectrum(analytic(Eigen::MatrixXd(0, 2)), {});
  EXPECT_EQ(none.steps(), 0u);
  EXPECT_EQ(none.total(), 0.0);
}

}  // namespace

namespace {

TEST(SpectrumTest, SpreadFillsTheRidgeOfAFastChirpAndKeepsTheTotal) {
  // A chirp whose frequency moves 0.1 Hz per sample (from 100 to 500 Hz over kN samples) on
  // bins of 0.025 Hz: one sample per bin would light one bin in four along the ridge. Spread,
  // every bin between a sample's frequency and the next one's is lit, and the energy is the
  // same.
  Eigen::MatrixXd m(static_cast<Eigen::Index>(kN), 1);
  const double f0 = 100.0, rate = 0.1 * kFs;  // Hz/s: 0.1 Hz per sample
  for (std::size_t i = 0; i < kN; ++i) {
    const double t = static_cast<double>(i) / kFs;
    m(static_cast<Eigen::Index>(i), 0) =
        std::cos(2.0 * std::numbers::pi * (f0 * t + 0.5 * rate * t * t));
  }
  const auto inst = analytic(m);
  HilbertSpectrumOptions so;
  so.grid = {300.0, 320.0, 800, FrequencyScale::linear};  // 0.025 Hz bins, mid-run
  const auto plain = hilbert_spectrum(inst, so);
  so.spread = true;
  const auto spread = hilbert_spectrum(inst, so);
  // Lit bins inside the ridge's range: plain about 1 in 4, spread all of them.
  const auto lit = [](const HilbertSpectrum& s) {
    const auto d = s.dense();
    const Eigen::VectorXd col = d.colwise().sum().transpose();
    std::size_t first = 0, last = 0, on = 0;
    for (Eigen::Index b = 0; b < col.size(); ++b) {
      if (col(b) > 0.0) {
        if (on == 0) first = static_cast<std::size_t>(b);
        last = static_cast<std::size_t>(b);
        ++on;
      }
    }
    return static_cast<double>(on) / static_cast<double>(last - first + 1);
  };
  std::printf("[ measured ] lit fraction of the ridge: plain %.3f, spread %.3f\n", lit(plain),
              lit(spread));
  EXPECT_LT(lit(plain), 0.4);
  EXPECT_GT(lit(spread), 0.99);
  // The same energy where both paths lie inside the grid (all but the two edge samples).
  EXPECT_NEAR(spread.total(), plain.total(), 2e-3 * plain.total());
}

}  // namespace
