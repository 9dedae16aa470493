// SPDX-License-Identifier: GPL-2.0-or-later
// Peaks: interpolation accuracy between bins with a Hann window, top-k with prominence, the
// dominant-frequency track and the continuity-constrained ridge.
#include "sift/fft/peaks.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "signals.hpp"

namespace sift::fft {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

/// Largest |estimated bin - true bin| over tones at 20 + d bins, d in [-0.5, 0.5] (41 offsets,
/// random phases), for a Hann frame of 256 samples and a DFT of nfft points.
double worst_bin_error(PeakInterpolation method, std::size_t nfft) {
  const std::size_t n = 256;
  const double scale = static_cast<double>(nfft) / static_cast<double>(n);
  double worst = 0.0;
  const auto phases = test::uniform_noise(41, 5, 0.0, 2.0 * std::numbers::pi);
  for (int i = 0; i <= 40; ++i) {
    const double bin = 20.0 + (i - 20) / 40.0;  // in frame bins
    const auto x =
        test::tone(n, 1.0, bin / static_cast<double>(n), 1.0, phases[static_cast<std::size_t>(i)]);
    const StftOptions o{.frame_size = n, .hop_size = n, .nfft = nfft, .center = false};
    const auto s = spectrogram(x, o, SpectrumScaling::peak);
    const std::span<const double> row(s.values.data(), s.bins());
    const auto k = static_cast<std::size_t>(std::max_element(row.begin(), row.end()) - row.begin());
    const RefinedPeak p = refine_peak(row, k, method);
    worst = std::max(worst, std::abs(p.bin - bin * scale));
  }
  return worst;  // in DFT bins
}

TEST(PeakInterpolationTest, HannToneBetweenBinsIsLocatedToBetterThanAHundredthOfABin) {
  // Measured bounds (recorded here; each assertion has ~20% margin over the measured worst):
  // gaussian + 2x zero padding: 0.0033 bin; hann ratio estimator, no padding: ~1e-4 (leakage of
  // the negative-frequency image at bin 20); parabolic without padding: 0.053, gaussian: 0.016.
  const double g2 = worst_bin_error(PeakInterpolation::gaussian, 512);
  const double h1 = worst_bin_error(PeakInterpolation::hann, 256);
  const double p1 = worst_bin_error(PeakInterpolation::parabolic, 256);
  const double g1 = worst_bin_error(PeakInterpolation::gaussian, 256);
  const double none = worst_bin_error(PeakInterpolation::none, 256);
  std::printf(
      "worst bin error: gaussian/2x %.5f hann %.6f parabolic %.4f gaussian %.4f none %.3f\n", g2,
      h1, p1, g1, none);
  EXPECT_LT(g2, 0.01);
  EXPECT_LT(h1, 0.01);
  EXPECT_LT(g2, 0.004);
  EXPECT_LT(h1, 0.001);
  EXPECT_LT(p1, 0.065);
  EXPECT_LT(g1, 0.02);
  EXPECT_GT(none, 0.45);  // without interpolation: up to half a bin
}

TEST(PeakInterpolationTest, HannEstimatorRestoresAmplitudeAndParabolaIsExactOnAParabola) {
  const std::size_t n = 512;
  const auto x = test::tone(n, 1.0, 40.3 / 512.0, 2.0, 0.7);
  const StftOptions o{.frame_size = n, .hop_size = n, .center = false};
  const auto s = spectrogram(x, o, SpectrumScaling::peak);
  const std::span<const double> row(s.values.data(), s.bins());
  const auto p = refine_peak(row, 40, PeakInterpolation::hann);
  EXPECT_NEAR(p.bin, 40.3, 1e-3);
  EXPECT_NEAR(p.value, 2.0, 2e-3);  // the uncorrected bin reads 2 sinc(0.3)/(1-0.09) = 1.76
  EXPECT_LT(row[40], 1.9);
  // Samples of 5 - (b - 1.2)^2 at b = 0, 1, 2: the parabola's vertex is recovered exactly.
  std::vector<double> exact(3);
  for (std::size_t i = 0; i < 3; ++i) exact[i] = 5.0 - std::pow(static_cast<double>(i) - 1.2, 2);
  const auto q = refine_peak(exact, 1, PeakInterpolation::parabolic);
  EXPECT_NEAR(q.bin, 1.2, 1e-14);
  EXPECT_NEAR(q.value, 5.0, 1e-14);
  EXPECT_EQ(refine_peak(exact, 0, PeakInterpolation::parabolic).bin, 0.0);  // edge: not refined
}

TEST(FindPeaksTest, TopKByAmplitudeWithProminenceAndBand) {
  // Three tones on bins 30, 60 and 90 (amplitudes 1, 3, 2) plus a small ripple.
  const double fs = 1024.0;
  auto x = test::tone(1024, fs, 30.0, 1.0);
  const auto b = test::tone(1024, fs, 60.0, 3.0, 0.2), c = test::tone(1024, fs, 90.0, 2.0, 1.1);
  const auto r = test::gaussian_noise(1024, 3, 1e-3);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] += b[i] + c[i] + r[i];
  const StftOptions o{.frame_size = 1024, .hop_size = 1024, .center = false, .sample_rate = fs};
  const auto s = spectrogram(x, o, SpectrumScaling::peak);
  const std::span<const double> row(s.values.data(), s.bins());
  const auto peaks = find_peaks(row, s.freqs, {.max_peaks = 3, .min_prominence = 0.5});
  ASSERT_EQ(peaks.size(), 3U);
  EXPECT_NEAR(peaks[0].frequency, 60.0, 1e-3);
  EXPECT_NEAR(peaks[0].amplitude, 3.0, 5e-3);
  EXPECT_NEAR(peaks[1].frequency, 90.0, 1e-3);
  EXPECT_NEAR(peaks[2].frequency, 30.0, 1e-3);
  // Isolated peaks over a ~1e-4 floor: the prominence is the peak height minus the floor.
  EXPECT_NEAR(peaks[0].prominence, row[60], 1e-2);
  const auto banded = find_peaks(row, s.freqs, {.band = {.fmin = 50.0, .fmax = 100.0}});
  ASSERT_EQ(banded.size(), 5U);  // 60, 90 and noise ripples inside the band
  EXPECT_NEAR(banded[0].frequency, 60.0, 1e-3);
  EXPECT_NEAR(banded[1].frequency, 90.0, 1e-3);
  EXPECT_EQ(find_peaks(row, s.freqs, {.max_peaks = 10, .min_prominence = 1.5}).size(), 2U);
  // Prominence on a hand-made profile (scipy.signal.peak_prominences gives [3, 1, 4]):
  const std::vector<double> m{0, 3, 1, 2, 1, 5, 0}, f{0, 1, 2, 3, 4, 5, 6};
  const auto hp = find_peaks(m, f, {.max_peaks = 5, .interpolation = PeakInterpolation::none});
  ASSERT_EQ(hp.size(), 3U);
  EXPECT_EQ(hp[0].bin, 5U);
  EXPECT_DOUBLE_EQ(hp[0].prominence, 5.0);  // reaches both ends without a higher sample
  EXPECT_DOUBLE_EQ(hp[1].prominence, 3.0 - 1.0);
  EXPECT_DOUBLE_EQ(hp[2].prominence, 1.0);
}

TEST(TrackTest, DominantFrequencyFollowsAChirpAndRidgeIgnoresABurst) {
  // A chirp 100 -> 300 Hz over 4 s at fs = 2 kHz, plus from 1.5 s to 2 s a stronger tone at
  // 700 Hz. The dominant track jumps to the burst; the ridge (max 100 Hz/s, band below 900 Hz)
  // stays on the chirp.
  const double fs = 2000.0;
  const std::size_t n = 8000;
  auto x = test::linear_chirp(n, fs, 100.0, 300.0, 1.0);
  const auto burst = test::tone(n, fs, 700.0, 3.0);
  for (std::size_t i = 3000; i < 4000; ++i) x[i] += burst[i];
  const StftOptions o{.frame_size = 256, .hop_size = 64, .nfft = 512, .sample_rate = fs};
  const auto s = spectrogram(x, o, SpectrumScaling::peak);
  const auto dom = dominant_track(s, {.band = {.fmin = 20.0, .fmax = 900.0}});
  const auto ridge = track_ridge(s, {.band = {.fmin = 20.0, .fmax = 900.0}, .max_rate = 100.0});
  ASSERT_EQ(dom.times.size(), s.frames());
  ASSERT_EQ(ridge.freqs.size(), s.frames());
  const double rate = 200.0 / (static_cast<double>(n - 1) / fs);
  std::size_t on_burst = 0;
  double worst_ridge = 0.0;
  for (std::size_t k = 0; k < s.frames(); ++k) {
    const double t = ridge.times[k];
    if (t < 0.2 || t > 3.8) continue;  // frames reaching the padded ends
    const double truth = 100.0 + rate * t;
    worst_ridge = std::max(worst_ridge, std::abs(ridge.freqs[k] - truth));
    if (std::abs(dom.freqs[k] - 700.0) < 5.0) ++on_burst;
  }
  // The chirp moves 6.25 Hz per frame and smears over the 128 ms frame (+-6 Hz): 3 Hz bound.
  EXPECT_LT(worst_ridge, 3.0);
  EXPECT_GT(on_burst, 5U);
  EXPECT_NEAR(ridge.values[s.frames() / 2], 1.0, 0.1);
}

TEST(PeaksContractTest, BadOptionsThrowNamingTheField) {
  const std::vector<double> m{1, 2, 1}, f{0, 1, 2};
  EXPECT_THAT([&] { (void)find_peaks(m, f, {.max_peaks = 0}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("max_peaks = 0 not in [1, inf)")));
  EXPECT_THAT([&] { (void)find_peaks(m, f, {.band = {.fmin = 5.0, .fmax = 2.0}}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("band.fmax = 2 not in (fmin")));
  EXPECT_THAT([&] { (void)find_peaks(m, f, {.band = {.fmin = 5.0, .fmax = 6.0}}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("contain no bin")));
  EXPECT_THAT(
      [&] {
        (void)find_peaks(m, std::vector<double>{0, 1});
      },
      ThrowsMessage<std::invalid_argument>(HasSubstr("freqs.size() = 2 must be 3")));
  EXPECT_THAT([&] { (void)refine_peak(m, 3, PeakInterpolation::parabolic); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("k = 3")));
  MagnitudeSpectrogram s;
  EXPECT_THAT([&] { (void)track_ridge(s, {.max_rate = -1.0}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("max_rate = -1")));
}

}  // namespace
}  // namespace sift::fft
