// SPDX-License-Identifier: GPL-2.0-or-later
// Welch PSD and averaged amplitude spectrum: white-noise level, tone amplitude, median
// averaging, segment count and contracts (scipy agreement: scipy_reference_test.cpp).
#include "sift/fft/psd.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "signals.hpp"

namespace sift::fft {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(WelchTest, WhiteNoiseLevelIsTwoSigmaSquaredOverFs) {
  // 2^17 samples, 1023 half-overlapping segments: the mean over 127 interior bins of the
  // averaged PSD has a relative standard error well under 1%; tolerance 2%.
  const double fs = 2000.0, sigma = 1.3;
  const auto x = test::gaussian_noise(1 << 17, 21, sigma);
  for (Average avg : {Average::mean, Average::median}) {
    const auto p = welch(x, {.sample_rate = fs, .average = avg});
    EXPECT_EQ(p.segments, (131072U - 256U) / 128U + 1U);
    double level = 0.0;
    for (std::size_t b = 1; b < 128; ++b) level += p.values[b];
    level /= 127.0;
    EXPECT_NEAR(level, 2.0 * sigma * sigma / fs, 0.02 * 2.0 * sigma * sigma / fs);
  }
}

TEST(WelchTest, AveragedAmplitudeSpectrumReadsToneAmplitudeAndPowerSpectrumItsPower) {
  const double fs = 1000.0;
  auto x = test::tone(20000, fs, 125.0, 2.5, 1.0);  // bin 32 of 256
  const auto amp = averaged_amplitude_spectrum(x, {.sample_rate = fs});
  EXPECT_NEAR(amp.values[32], 2.5, 1e-9);
  EXPECT_NEAR(amp.freqs[32], 125.0, 1e-12);
  const auto rms = averaged_amplitude_spectrum(x, {.sample_rate = fs}, SpectrumScaling::rms);
  EXPECT_NEAR(rms.values[32], 2.5 / std::numbers::sqrt2, 1e-9);
  const auto pw = welch(x, {.sample_rate = fs}, SpectrumScaling::power);
  EXPECT_NEAR(pw.values[32], 2.5 * 2.5 / 2.0, 1e-8);
  // Hann spreads a bin-centred tone over three bins with |W(+-1)|/|W(0)| = 1/2, so the three
  // PSD values times the bin width sum to the tone's power A^2/2 (1 + 2/4 = 1.5 = ENBW).
  const auto d = welch(x, {.sample_rate = fs});
  const double df = fs / 256.0;
  EXPECT_NEAR((d.values[31] + d.values[32] + d.values[33]) * df, 2.5 * 2.5 / 2.0, 1e-8);
  // Constant detrend (the default) removes an offset from DC.
  for (auto& v : x) v += 4.0;
  EXPECT_LT(welch(x, {.sample_rate = fs}).values[0], 1e-20);
}

TEST(WelchContractTest, BadOptionsThrowNamingTheField) {
  const std::vector<double> x(100, 1.0);
  EXPECT_THAT([&] { (void)welch(x); }, ThrowsMessage<std::invalid_argument>(HasSubstr(
                                           "x.size() = 100 is shorter than segment_size = 256")));
  EXPECT_THAT([&] { (void)welch(x, {.segment_size = 64, .hop_size = 65}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("hop_size = 65")));
  EXPECT_THAT([&] { (void)welch(x, {.segment_size = 64, .sample_rate = -2.0}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("sample_rate = -2")));
  EXPECT_THAT(
      [&] { (void)averaged_amplitude_spectrum(x, {.segment_size = 64}, SpectrumScaling::psd); },
      ThrowsMessage<std::invalid_argument>(
          HasSubstr("scaling = psd must be peak, rms or magnitude")));
}

}  // namespace
}  // namespace sift::fft
