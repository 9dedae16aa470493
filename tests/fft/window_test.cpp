// SPDX-License-Identifier: GPL-2.0-or-later
// Windows: shapes, symmetry, correction factors against their closed forms, names, contracts.
// (Agreement with scipy.signal.get_window sample by sample is in scipy_reference_test.cpp.)
#include "sift/fft/window.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace sift::fft {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(WindowTest, HannFactorsMatchClosedForms) {
  // Periodic Hann of any n: S1 = n/2, S2 = 3n/8 exactly (cosine sums over a full period).
  for (std::size_t n : {8UL, 64UL, 1000UL}) {
    const auto f = window_factors(make_window({.kind = Window::hann}, n));
    EXPECT_NEAR(f.coherent_gain, 0.5, 1e-15);
    EXPECT_NEAR(f.amplitude_correction, 2.0, 1e-14);
    EXPECT_NEAR(f.enbw_bins, 1.5, 1e-14);
    EXPECT_NEAR(f.energy_correction, std::sqrt(8.0 / 3.0), 1e-14);
  }
  const auto r = window_factors(make_window({.kind = Window::rectangular}, 10));
  EXPECT_DOUBLE_EQ(r.coherent_gain, 1.0);
  EXPECT_DOUBLE_EQ(r.enbw_bins, 1.0);
  EXPECT_DOUBLE_EQ(r.energy_correction, 1.0);
}

TEST(WindowTest, PeriodicFactorsOfOtherWindowsMatchTheirCoefficients) {
  // Periodic cosine-sum window sum_k (-1)^k a_k cos(2 pi k j/n): S1 = n a0,
  // S2 = n (a0^2 + sum_{k>0} a_k^2 / 2), so ENBW = (a0^2 + sum a_k^2/2) / a0^2.
  struct Case {
    Window w;
    std::vector<double> a;
  };
  const std::vector<Case> cases{
      {Window::hamming, {0.54, 0.46}},
      {Window::blackman, {0.42, 0.5, 0.08}},
      {Window::blackman_harris, {0.35875, 0.48829, 0.14128, 0.01168}},
      {Window::flat_top, {0.21557895, 0.41663158, 0.277263158, 0.083578947, 0.006947368}}};
  for (const auto& c : cases) {
    double s2 = c.a[0] * c.a[0];
    for (std::size_t k = 1; k < c.a.size(); ++k) s2 += c.a[k] * c.a[k] / 2.0;
    const auto f = window_factors(make_window({.kind = c.w}, 256));
    EXPECT_NEAR(f.coherent_gain, c.a[0], 1e-14) << to_string(c.w);
    EXPECT_NEAR(f.enbw_bins, s2 / (c.a[0] * c.a[0]), 1e-12) << to_string(c.w);
  }
  // Published ENBW values (Heinzel et al. 2002, table 1): Hamming 1.3628, Blackman-Harris
  // 2.0044, flat-top (scipy's/HFT-like coefficients) ~3.77.
  EXPECT_NEAR(window_factors(make_window({.kind = Window::hamming}, 4096)).enbw_bins, 1.3628, 1e-4);
  EXPECT_NEAR(window_factors(make_window({.kind = Window::blackman_harris}, 4096)).enbw_bins,
              2.0044, 1e-4);
  EXPECT_NEAR(window_factors(make_window({.kind = Window::flat_top}, 4096)).enbw_bins, 3.77, 0.01);
}

TEST(WindowTest, SymmetricWindowsAreSymmetricAndPeriodicOnesAreTruncatedSymmetric) {
  for (Window w : {Window::hann, Window::hamming, Window::blackman, Window::blackman_harris,
                   Window::flat_top, Window::kaiser, Window::tukey}) {
    const auto s = make_window({.kind = w, .symmetry = Symmetry::symmetric}, 33);
    for (std::size_t k = 0; k < 33; ++k) EXPECT_NEAR(s[k], s[32 - k], 1e-15) << to_string(w);
    const auto p = make_window({.kind = w, .symmetry = Symmetry::periodic}, 32);
    for (std::size_t k = 0; k < 32; ++k) EXPECT_NEAR(p[k], s[k], 1e-15) << to_string(w);
    EXPECT_NEAR(s[16], w == Window::flat_top ? 1.000000003 : 1.0, 1e-9) << to_string(w);
  }
}

TEST(WindowTest, KaiserAndTukeyLimitsReduceToKnownWindows) {
  const auto rect = make_window({.kind = Window::rectangular}, 20);
  const auto k0 = make_window({.kind = Window::kaiser, .beta = 0.0}, 20);
  const auto t0 = make_window({.kind = Window::tukey, .alpha = 0.0}, 20);
  const auto t1 = make_window({.kind = Window::tukey, .alpha = 1.0}, 20);
  const auto hann = make_window({.kind = Window::hann}, 20);
  for (std::size_t k = 0; k < 20; ++k) {
    EXPECT_NEAR(k0[k], rect[k], 1e-15);
    EXPECT_EQ(t0[k], 1.0);
    EXPECT_NEAR(t1[k], hann[k], 1e-15);
  }
  EXPECT_EQ(make_window({.kind = Window::blackman}, 1), std::vector<double>{1.0});
}

TEST(WindowTest, NamesRoundTripAndAliasesParse) {
  for (Window w : {Window::rectangular, Window::hann, Window::hamming, Window::blackman,
                   Window::blackman_harris, Window::flat_top, Window::kaiser, Window::tukey})
    EXPECT_EQ(parse_window(to_string(w)), w);
  EXPECT_EQ(parse_window("hanning"), Window::hann);
  EXPECT_EQ(parse_window("flattop"), Window::flat_top);
  EXPECT_THAT([] { (void)parse_window("gauss"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("name = gauss")));
}

TEST(WindowContractTest, BadParametersThrowNamingTheField) {
  EXPECT_THAT([] { (void)make_window({.kind = Window::kaiser, .beta = -1.0}, 8); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("beta = -1 not in [0, 100]")));
  EXPECT_THAT([] { (void)make_window({.kind = Window::tukey, .alpha = 1.5}, 8); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("alpha = 1.5 not in [0, 1]")));
  EXPECT_THAT([] { (void)make_window({}, 0); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("n = 0")));
  EXPECT_THAT([] { (void)window_factors(std::vector<double>(4, 0.0)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("sum(w) = 0")));
}

}  // namespace
}  // namespace sift::fft
