// SPDX-License-Identifier: GPL-2.0-or-later
// STFT / ISTFT: framing and axes, amplitude scalings of a bin-centred tone, PSD level of white
// noise, perfect reconstruction for COLA and NOLA settings, determinism, contracts.
// (Agreement with scipy.signal.stft is in scipy_reference_test.cpp.)
#include "sift/fft/stft.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "signals.hpp"

namespace sift::fft {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(StftFramingTest, FrameCountTimesAndFrequencies) {
  StftOptions o{.frame_size = 64, .hop_size = 16, .sample_rate = 100.0};
  // centred: 1000 + 2*32 = 1064 samples, (1064 - 64)/16 + 1 = 63 frames at t = 16k/fs
  const auto s = stft(test::uniform_noise(1000, 1), o);
  ASSERT_EQ(s.frames(), 63U);
  ASSERT_EQ(s.bins(), 33U);
  EXPECT_DOUBLE_EQ(s.times[0], 0.0);
  EXPECT_DOUBLE_EQ(s.times[10], 1.6);
  EXPECT_DOUBLE_EQ(s.freqs[1], 100.0 / 64.0);
  EXPECT_DOUBLE_EQ(s.freqs.back(), 50.0);
  o.pad_end = true;  // 1064 - 64 = 1000 = 62.5 hops -> 64 frames
  EXPECT_EQ(frame_count(1000, o), 64U);
  o.center = false;
  o.pad_end = false;
  EXPECT_EQ(frame_count(1000, o), (1000U - 64U) / 16U + 1U);
  const auto t = stft(test::uniform_noise(1000, 1), o).times;
  EXPECT_DOUBLE_EQ(t[0], 0.32);  // frame centre: 32 samples in
  EXPECT_EQ(frame_count(10, o), 0U);
  o.pad_end = true;
  EXPECT_EQ(frame_count(10, o), 1U);
  EXPECT_EQ(frame_count(0, o), 0U);
  o.nfft = 100;
  EXPECT_EQ(stft(test::uniform_noise(200, 2), o).bins(), 51U);
  const StftOptions by_overlap{.frame_size = 100, .hop_size = 0, .overlap = 75};
  EXPECT_EQ(by_overlap.hop(), 25U);
}

TEST(StftScalingTest, BinCentredToneReadsItsAmplitudeInPeakAndRmsModes) {
  const double fs = 1024.0, amp = 3.0;
  for (Window w : {Window::hann, Window::blackman_harris, Window::flat_top, Window::rectangular}) {
    StftOptions o{.frame_size = 256, .hop_size = 64, .window = {.kind = w}, .sample_rate = fs};
    // bin 20 of 256 at fs: 80 Hz; phase 0.3 rad
    const auto x = test::tone(4096, fs, 80.0, amp, 0.3);
    const auto peak = spectrogram(x, o, SpectrumScaling::peak);
    const auto rms = spectrogram(x, o, SpectrumScaling::rms);
    const auto power = spectrogram(x, o, SpectrumScaling::power);
    for (Eigen::Index k = 8; k < peak.values.rows() - 8; ++k) {  // away from the padded ends
      // Only leakage from the image at -80 Hz (|W(40 bins)| of the window) and rounding.
      EXPECT_NEAR(peak.values(k, 20), amp, 1e-9) << to_string(w);
      EXPECT_NEAR(rms.values(k, 20), amp / std::numbers::sqrt2, 1e-9) << to_string(w);
      EXPECT_NEAR(power.values(k, 20), amp * amp / 2.0, 1e-8) << to_string(w);
    }
  }
  // DC reads itself in every amplitude mode; so does the Nyquist tone (-1)^n.
  std::vector<double> dc(2048, 0.7), nyq(2048);
  for (std::size_t i = 0; i < nyq.size(); ++i) nyq[i] = (i % 2 ? -0.9 : 0.9);
  const StftOptions o{.frame_size = 128, .hop_size = 32};
  EXPECT_NEAR(spectrogram(dc, o, SpectrumScaling::peak).values(10, 0), 0.7, 1e-13);
  EXPECT_NEAR(spectrogram(dc, o, SpectrumScaling::rms).values(10, 0), 0.7, 1e-13);
  EXPECT_NEAR(spectrogram(nyq, o, SpectrumScaling::rms).values(10, 64), 0.9, 1e-13);
}

TEST(StftScalingTest, OneSidedPsdOfWhiteNoiseIntegratesToItsVariance) {
  // White noise of variance s^2 sampled at fs has a one-sided PSD of 2 s^2 / fs; summing the
  // PSD times the bin width fs/nfft over bins gives s^2. Average of 511 frames x 129 bins:
  // relative standard error ~ 1/sqrt(frames x bins / overlap) < 1%; tolerance 3%.
  const double fs = 500.0, sigma = 0.8;
  const auto x = test::gaussian_noise(1 << 16, 5, sigma);
  const StftOptions o{.frame_size = 256, .hop_size = 128, .sample_rate = fs};
  const auto psd = spectrogram(x, o, SpectrumScaling::psd);
  double mean_level = 0.0, total = 0.0;
  for (Eigen::Index k = 2; k < psd.values.rows() - 2; ++k)
    for (Eigen::Index b = 1; b < psd.values.cols() - 1; ++b) mean_level += psd.values(k, b);
  mean_level /= static_cast<double>((psd.values.rows() - 4) * (psd.values.cols() - 2));
  EXPECT_NEAR(mean_level, 2.0 * sigma * sigma / fs, 0.03 * 2.0 * sigma * sigma / fs);
  for (Eigen::Index b = 0; b < psd.values.cols(); ++b) total += psd.values(100, b) * fs / 256.0;
  EXPECT_NEAR(total, sigma * sigma, 0.25 * sigma * sigma);  // one frame: ~10% scatter
}

TEST(StftScalingTest, MagnitudeOfComplexStftEqualsDirectSpectrogram) {
  const auto x = test::gaussian_noise(3000, 9);
  const StftOptions o{.frame_size = 200,
                      .hop_size = 50,
                      .nfft = 256,
                      .window = {.kind = Window::kaiser, .beta = 6.0},
                      .sample_rate = 8.0};
  const auto z = stft(x, o);
  for (auto mode : {SpectrumScaling::peak, SpectrumScaling::rms, SpectrumScaling::power,
                    SpectrumScaling::psd, SpectrumScaling::magnitude}) {
    const auto a = spectrogram(x, o, mode);
    const auto b = magnitude(z, o, mode);
    EXPECT_EQ(a.values, b.values);
    EXPECT_EQ(a.times, b.times);
    EXPECT_EQ(parse_spectrum_scaling(to_string(mode)), mode);
    EXPECT_EQ(is_amplitude(mode), mode != SpectrumScaling::power && mode != SpectrumScaling::psd);
  }
  const auto m = spectrogram(x, o, SpectrumScaling::magnitude);
  EXPECT_NEAR(m.values(7, 9), std::abs(z.values(7, 9)), 1e-15);
  EXPECT_THAT([] { (void)parse_spectrum_scaling("dB"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("name = dB is not one of")));
}

struct RoundTripCase {
  StftOptions opts;
  const char* label;
};

TEST(IstftTest, ReconstructsTheInputForColaAndNolaSettings) {
  const std::vector<RoundTripCase> cases{
      {{.frame_size = 256, .hop_size = 128}, "hann/2 reflect"},
      {{.frame_size = 256, .hop_size = 64, .padding = Padding::zeros}, "hann/4 zeros"},
      {{.frame_size = 200, .hop_size = 50, .nfft = 512}, "hann/4 nfft 512"},
      {{.frame_size = 255,
        .hop_size = 85,
        .window = {.kind = Window::hann, .symmetry = Symmetry::symmetric}},
       "odd symmetric hann, not COLA but NOLA"},
      {{.frame_size = 128, .hop_size = 128, .window = {.kind = Window::rectangular}},
       "rectangular, no overlap"},
      {{.frame_size = 240, .hop_size = 80, .window = {.kind = Window::hamming}}, "hamming/3"},
      {{.frame_size = 256,
        .hop_size = 64,
        .window = {.kind = Window::blackman_harris},
        .pad_end = true},
       "blackman-harris/4 padded"},
      {{.frame_size = 300, .hop_size = 37, .window = {.kind = Window::kaiser, .beta = 9.0}},
       "kaiser, odd hop"},
      {{.frame_size = 128, .hop_size = 32, .window = {.kind = Window::tukey, .alpha = 0.3}},
       "tukey 0.3"},
      {StftOptions::scipy(256), "scipy preset"},
  };
  const auto x = test::gaussian_noise(5003, 11);
  for (const auto& c : cases) {
    const auto s = stft(x, c.opts);
    const auto y = istft(s, c.opts, x.size());
    ASSERT_EQ(y.size(), x.size());
    double err = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) err = std::max(err, std::abs(y[i] - x[i]));
    EXPECT_LT(err, 1e-12) << c.label;
  }
  // Without centring, the first and last samples under a zero window weight are lost (Hann
  // periodic has w[0] = 0); everything else is recovered.
  const StftOptions nc{.frame_size = 128, .hop_size = 32, .center = false};
  const auto y = istft(stft(x, nc), nc, x.size());
  for (std::size_t i = 1; i + 200 < x.size(); ++i) ASSERT_NEAR(y[i], x[i], 1e-12) << i;
  EXPECT_EQ(y[0], 0.0);
}

TEST(IstftTest, ColaAndNolaChecks) {
  const auto hann = make_window({.kind = Window::hann}, 256);
  EXPECT_TRUE(satisfies_cola(hann, 128));
  EXPECT_TRUE(satisfies_cola(hann, 64));
  EXPECT_FALSE(satisfies_cola(hann, 100));
  EXPECT_TRUE(satisfies_nola(hann, 100));
  EXPECT_FALSE(satisfies_nola(hann, 256));  // w[0] = 0 is never covered
  const StftOptions bad{.frame_size = 256, .hop_size = 256};
  const auto s = stft(test::uniform_noise(1000, 3), bad);
  EXPECT_THAT([&] { (void)istft(s, bad); }, ThrowsMessage<std::invalid_argument>(
                                                HasSubstr("fft::istft: hop = 256 violates NOLA")));
  const StftOptions other{.frame_size = 128, .hop_size = 64};
  EXPECT_THAT(
      [&] { (void)istft(s, other); },
      ThrowsMessage<std::invalid_argument>(HasSubstr("s.values.cols().size() = 129 must be 65")));
}

TEST(StftTest, DeterministicAndReusesOutputStorage) {
  const auto x = test::gaussian_noise(10000, 4);
  const StftOptions o{.frame_size = 512, .hop_size = 128};
  Spectrogram a;
  stft(x, o, a);
  const auto* storage = a.values.data();
  stft(x, o, a);
  EXPECT_EQ(a.values.data(), storage);  // same shape: no reallocation
  EXPECT_EQ(a.values, stft(x, o).values);
  // Rows are contiguous frames: row k is DFT(w x_k) / sum(w), sum(w) = 256 here, while the
  // rectangular reference divides by 512.
  const auto w = make_window(o.window, 512);
  std::vector<double> frame(512);
  for (std::size_t j = 0; j < 512; ++j) frame[j] = x[10 * 128 - 256 + j] * w[j];
  const auto ref = stft(frame, StftOptions{.frame_size = 512,
                                           .hop_size = 512,
                                           .window = {.kind = Window::rectangular},
                                           .center = false});
  for (Eigen::Index b = 0; b < 257; ++b)
    EXPECT_NEAR(std::abs(a.values(10, b) - ref.values(0, b) * 2.0), 0.0, 1e-13);
  // Short and empty inputs.
  EXPECT_EQ(stft(std::vector<double>{}, o).frames(), 0U);
  EXPECT_EQ(stft(std::vector<double>(3, 1.0), o).frames(), 1U);  // reflect of 3 samples
}

TEST(StftContractTest, BadOptionsThrowNamingTheField) {
  const std::vector<double> x(100, 0.0);
  EXPECT_THAT([&] { (void)stft(x, {.frame_size = 0}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("frame_size = 0 not in [1, 2^31)")));
  EXPECT_THAT(
      [&] { (void)stft(x, {.frame_size = 64, .hop_size = 65}); },
      ThrowsMessage<std::invalid_argument>(HasSubstr("hop_size = 65 not in [1, frame_size = 64]")));
  EXPECT_THAT([&] { (void)stft(x, {.frame_size = 64, .hop_size = 0, .overlap = 64}); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("overlap = 64 not in [0, frame_size - 1 = 63]")));
  EXPECT_THAT([&] { (void)stft(x, {.frame_size = 64, .hop_size = 8, .nfft = 32}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("nfft = 32")));
  EXPECT_THAT([&] { (void)stft(x, {.frame_size = 64, .hop_size = 8, .sample_rate = 0.0}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("sample_rate = 0 not in (0, inf)")));
  EXPECT_THAT(
      [&] {
        (void)stft(
            x,
            {.frame_size = 64, .hop_size = 8, .window = {.kind = Window::kaiser, .beta = 200.0}});
      },
      ThrowsMessage<std::invalid_argument>(HasSubstr("beta = 200")));
}

}  // namespace
}  // namespace sift::fft
