// SPDX-License-Identifier: GPL-2.0-or-later
// Analytic signal: cos -> cos + i sin for whole-period tones (odd and even n), Re z == x,
// envelope of an AM tone, short lengths and contracts. scipy agreement: scipy_reference_test.
#include "sift/fft/hilbert.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "signals.hpp"

namespace sift::fft {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(HilbertTest, CosineBecomesCosinePlusISineForOddAndEvenLengths) {
  for (std::size_t n : {7UL, 8UL, 101UL, 128UL, 999UL, 1000UL}) {
    for (std::size_t cycles : {1UL, 3UL, (n - 1) / 2 - 1}) {
      // Phases reduced exactly, 2 pi ((cycles i) mod n) / n: cos(2 pi f i) with f i ~ 500
      // would carry ~1e-13 of argument rounding into the reference itself.
      const auto phase = [&](std::size_t i) {
        return 2.0 * std::numbers::pi * static_cast<double>((cycles * i) % n) /
                   static_cast<double>(n) +
               0.4;
      };
      std::vector<double> x(n);
      for (std::size_t i = 0; i < n; ++i) x[i] = 1.7 * std::cos(phase(i));
      const auto z = analytic_signal(x);
      double err = 0.0;
      for (std::size_t i = 0; i < n; ++i)
        err = std::max(err, std::abs(z[i] - std::polar(1.7, phase(i))));
      // Rounding of two FFTs of length n: a few eps log2(n) times the amplitude.
      EXPECT_LT(err, 1e-13) << "n = " << n << " cycles = " << cycles;
    }
  }
}

TEST(HilbertTest, RealPartIsTheInputAndEnvelopeOfAnAmToneIsItsModulation) {
  const std::size_t n = 2048;
  const auto noise = test::gaussian_noise(n, 17);
  const auto z = analytic_signal(noise);
  for (std::size_t i = 0; i < n; ++i) EXPECT_NEAR(z[i].real(), noise[i], 1e-13);

  // (1 + 0.5 cos(2 pi 4 t)) cos(2 pi 200 t), whole periods: |z| = 1 + 0.5 cos(2 pi 4 t).
  std::vector<double> am(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / static_cast<double>(n);
    am[i] = (1.0 + 0.5 * std::cos(2.0 * std::numbers::pi * 4.0 * t)) *
            std::cos(2.0 * std::numbers::pi * 200.0 * t);
  }
  const auto za = analytic_signal(am);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / static_cast<double>(n);
    EXPECT_NEAR(std::abs(za[i]), 1.0 + 0.5 * std::cos(2.0 * std::numbers::pi * 4.0 * t), 1e-12);
  }
  const auto h = hilbert_transform(am);
  for (std::size_t i = 0; i < n; ++i) EXPECT_DOUBLE_EQ(h[i], za[i].imag());
}

TEST(HilbertTest, ShortLengthsFollowScipyDefinition) {
  // n = 1: h = [1] so z = x. n = 2: h = [1, 1], z = x (DC and Nyquist only).
  EXPECT_EQ(analytic_signal(std::vector<double>{2.5})[0], std::complex<double>(2.5, 0.0));
  const auto z2 = analytic_signal(std::vector<double>{1.0, 3.0});
  EXPECT_NEAR(std::abs(z2[0] - std::complex<double>(1.0, 0.0)), 0.0, 1e-15);
  EXPECT_NEAR(std::abs(z2[1] - std::complex<double>(3.0, 0.0)), 0.0, 1e-15);
  // n = 3, x = [0, 1, 0]: X = [1, e^{-2pi i/3}, e^{2pi i/3}], h = [1, 2, 0],
  // z_j = (1 + 2 e^{2 pi i (j-1)/3}) / 3.
  const auto z3 = analytic_signal(std::vector<double>{0.0, 1.0, 0.0});
  for (std::size_t j = 0; j < 3; ++j) {
    const auto expected = (1.0 + 2.0 * std::polar(1.0, 2.0 * std::numbers::pi *
                                                           (static_cast<double>(j) - 1.0) / 3.0)) /
                          3.0;
    EXPECT_NEAR(std::abs(z3[j] - expected), 0.0, 1e-15) << j;
  }
}

TEST(HilbertContractTest, EmptyInputAndWrongOutputSizeThrow) {
  EXPECT_THAT([] { (void)analytic_signal(std::vector<double>{}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("x.size() = 0")));
  std::vector<double> x(5);
  std::vector<std::complex<double>> out(4);
  EXPECT_THAT([&] { analytic_signal(x, out); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("out.size() = 4 must be 5")));
}

}  // namespace
}  // namespace sift::fft
