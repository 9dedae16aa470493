// SPDX-License-Identifier: GPL-2.0-or-later
// Masked sifting with masks that follow engine orders along a run-up, against signals whose
// order components are known exactly. The run-up: 1200 -> 3000 rpm in 4 s at 1 kHz, shaft
// angle integrated in closed form; order 2 swelling and fading (a resonance passed) and four
// times stronger than order 4 on average, so that plain EMD mixes them (asserted, so the test
// can fail). Correlations are over the middle 90 % (the ends carry the boundary's transients).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "emd_signals.hpp"
#include "sift/hht/angle_domain.hpp"
#include "sift/hht/emd.hpp"
#include "sift/hht/instantaneous.hpp"
#include "sift/hht/spectrum.hpp"

namespace {

using namespace sift::hht;
using sift::test::correlation;

constexpr double kFs = 1000.0;
constexpr std::size_t kN = 4000;

struct RunUp {
  std::vector<double> angle, order2, order4;
};

// Shaft angle phi(t) = 2 pi (r0 t + (r1 - r0) t^2 / (2 T)) / 60 for a linear ramp r0 -> r1.
RunUp run_up(double r0, double r1, double a4 = 1.0) {
  RunUp r;
  const double T = static_cast<double>(kN) / kFs;
  for (std::size_t i = 0; i < kN; ++i) {
    const double t = static_cast<double>(i) / kFs;
    const double phi = 2.0 * std::numbers::pi * (r0 * t + (r1 - r0) * t * t / (2.0 * T)) / 60.0;
    r.angle.push_back(phi);
    const double swell = 4.0 * (1.0 + 0.6 * std::sin(2.0 * std::numbers::pi * 0.3 * t));
    r.order2.push_back(swell * std::cos(2.0 * phi));
    r.order4.push_back(a4 * std::cos(4.0 * phi + 0.3));
  }
  return r;
}

double mid_corr(const std::vector<double>& a, const std::vector<double>& b) {
  return correlation(a, b, kN / 20, kN - kN / 20);
}

std::vector<double> column(const Decomposition& d, std::size_t k) {
  const auto c = d.imf(k);
  return {c.begin(), c.end()};
}

// The run-up's two orders summed.
std::vector<double> both_orders(const RunUp& r) {
  std::vector<double> x(kN);
  for (std::size_t i = 0; i < kN; ++i) x[i] = r.order2[i] + r.order4[i];
  return x;
}

// Masks that follow orders 4 and 2 along the run-up.
MaskOptions order_masks(const RunUp& r) {
  MaskOptions m;
  m.orders = {4.0, 2.0};
  m.shaft_angle = r.angle;
  return m;
}

TEST(OrderMasks, SeparateTwoOrdersThatPlainEmdMixes) {
  const RunUp r = run_up(1200.0, 3000.0);
  const std::vector<double> x = both_orders(r);
  const Decomposition plain = emd(x);
  EXPECT_LT(mid_corr(column(plain, 0), r.order4), 0.9) << "plain EMD already separates them";

  const MaskOptions m = order_masks(r);
  const Decomposition d = mask_emd(x, EmdOptions{}, m);
  ASSERT_EQ(d.size(), 2U);
  EXPECT_GE(mid_corr(column(d, 0), r.order4), 0.98);
  EXPECT_GE(mid_corr(column(d, 1), r.order2), 0.99);
  for (double v : d.residual) ASSERT_TRUE(std::isfinite(v));
}

TEST(OrderMasks, RefinementIsWhatCleansTheWeakOrder) {
  // Without refinement the strong order 2 leaks into the order-4 IMF; the refinements take it
  // back out (the reason they are on by default).
  const RunUp r = run_up(1200.0, 3000.0);
  const std::vector<double> x = both_orders(r);
  MaskOptions m = order_masks(r);
  m.refinements = 0;
  const double once = mid_corr(column(mask_emd(x, EmdOptions{}, m), 0), r.order4);
  m.refinements = 2;
  const double refined = mid_corr(column(mask_emd(x, EmdOptions{}, m), 0), r.order4);
  EXPECT_GT(refined, once);
}

TEST(OrderMasks, AnAbsentOrderGivesASmallImf) {
  const RunUp r = run_up(1200.0, 3000.0);
  MaskOptions m;
  m.orders = {4.0, 2.0};
  m.shaft_angle = r.angle;
  const Decomposition d = mask_emd(r.order2, EmdOptions{}, m);
  ASSERT_EQ(d.size(), 2U);
  double e4 = 0.0, ex = 0.0;
  const auto c0 = d.imf(0);
  for (std::size_t i = kN / 20; i < kN - kN / 20; ++i) {
    e4 += c0[i] * c0[i];
    ex += r.order2[i] * r.order2[i];
  }
  EXPECT_LT(e4, 0.01 * ex);
  EXPECT_GE(mid_corr(column(d, 1), r.order2), 0.99);
}

TEST(OrderMasks, AShaftAtRestGivesFiniteImfs) {
  // The speed falls to 0 rpm half way and stays there: the masks turn constant, nothing NaN.
  std::vector<double> angle(kN), x(kN);
  double phi = 0.0;
  for (std::size_t i = 0; i < kN; ++i) {
    const double t = static_cast<double>(i) / kFs;
    const double rpm = t < 2.0 ? 1800.0 * (1.0 - t / 2.0) : 0.0;
    phi += 2.0 * std::numbers::pi * rpm / 60.0 / kFs;
    angle[i] = phi;
    x[i] = std::cos(2.0 * phi) + 0.3 * std::cos(4.0 * phi) + 0.01 * std::sin(0.05 * t);
  }
  MaskOptions m;
  m.orders = {4.0, 2.0};
  m.shaft_angle = angle;
  const Decomposition d = mask_emd(x, EmdOptions{}, m);
  for (std::size_t k = 0; k < d.size(); ++k) {
    for (double v : d.imf(k)) ASSERT_TRUE(std::isfinite(v));
  }
  for (double v : d.residual) ASSERT_TRUE(std::isfinite(v));
}

// The 2 -> 3 shift's case at 954.93 rpm, 2 kHz, 7 s: order 2 4.4 times order 4, and a mode at
// 350 Hz rung by a clutch event every 2.5 s (0.02 of order 4, decaying in 0.3 s). A masked
// sifting takes everything above its mask, so without the ceiling the order-4 IMF holds the
// ringing, whose 286 Hz gap to order 4 swings the IMF's frequency by up to 0.02 x 286 Hz.
// Measured with the ceiling switched off: 90th percentile of the distance from the order line
// 1.85 %, marginal peak 63.85 Hz; with it 1.02 % and 63.55 Hz. Asserted: below 1.4 % (half
// way), the peak within 0.5 % (the 1 % with room), both IMFs' correlations >= 0.999.
TEST(OrderMasks, TheCeilingKeepsAModeFarAboveOutOfTheFirstImf) {
  constexpr double fs = 2000.0, rpm = 954.93;
  const std::size_t n = 14000;
  std::vector<double> angle(n), o2(n), o4(n), x(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / fs;
    angle[i] = 2.0 * std::numbers::pi * rpm / 60.0 * t;
    o2[i] = 4.4 * std::cos(2.0 * angle[i]);
    o4[i] = std::cos(4.0 * angle[i] + 0.3);
    const double since = std::fmod(t + 0.5, 2.5);
    x[i] = o2[i] + o4[i] +
           0.02 * std::exp(-since / 0.3) * std::sin(2.0 * std::numbers::pi * 350.0 * t);
  }
  MaskOptions m;
  m.orders = {4.0, 2.0};
  m.shaft_angle = angle;
  const Decomposition d = mask_emd(x, EmdOptions{}, m);
  ASSERT_EQ(d.size(), 2U);
  EXPECT_GE(correlation(column(d, 0), o4, n / 20, n - n / 20), 0.999);
  EXPECT_GE(correlation(column(d, 1), o2, n / 20, n - n / 20), 0.999);
  const Instantaneous in = instantaneous(d, {.sample_rate = fs});
  const double f4 = 4.0 * rpm / 60.0;
  std::vector<double> dev;
  for (std::size_t i = n / 20; i < n - n / 20; ++i) {
    dev.push_back(std::abs(in.frequency(static_cast<Eigen::Index>(i), 0) - f4) / f4);
  }
  std::sort(dev.begin(), dev.end());
  EXPECT_LT(dev[dev.size() * 9 / 10], 0.014);
  // The marginal spectrum's order-4 peak (0.1 Hz bins), energy-weighted as Fig. 12 reads it.
  HilbertSpectrumOptions so;
  so.grid = {0.0, 200.0, 2000};
  const MarginalSpectrum ms = marginal_spectrum(hilbert_spectrum(in, so));
  std::size_t best = 0;
  for (std::size_t b = 0; b < ms.freqs.size(); ++b) {
    if (ms.freqs[b] > 50.0 && ms.freqs[b] < 80.0 && ms.values[b] > ms.values[best]) best = b;
    if (!(ms.freqs[best] > 50.0 && ms.freqs[best] < 80.0)) best = b;
  }
  EXPECT_NEAR(ms.freqs[best], f4, 0.005 * f4);
}

// The angle domain on the run-up (1200 -> 3000 rpm): the orders are constant frequencies after
// resampling, and mapped back the IMFs match the order components as closely as the time
// domain's (both asserted >= 0.98 / 0.99 as above); a shaft at rest and masks that are not
// order masks are refused.
TEST(OrderMasks, TheAngleDomainSeparatesTheRunUpAndRefusesAShaftAtRest) {
  const RunUp r = run_up(1200.0, 3000.0);
  const std::vector<double> x = both_orders(r);
  MaskOptions m = order_masks(r);
  const FixedMaskRun run = [](std::span<const double> y, const MaskOptions& f) {
    EXPECT_TRUE(f.orders.empty());
    EXPECT_EQ(f.frequencies.size(), 2U);
    return mask_emd(y, EmdOptions{}, f);
  };
  const Decomposition d = in_angle_domain(x, m, run);
  ASSERT_EQ(d.size(), 2U);
  EXPECT_GE(mid_corr(column(d, 0), r.order4), 0.98);
  EXPECT_GE(mid_corr(column(d, 1), r.order2), 0.99);
  EXPECT_LT(d.reconstruction_error, 1e-12);
  std::vector<double> still = r.angle;
  for (std::size_t i = kN / 2; i < kN; ++i) still[i] = still[kN / 2];
  m.shaft_angle = still;
  EXPECT_THAT([&] { (void)in_angle_domain(x, m, run); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("one way")));
  MaskOptions fixed;
  fixed.frequencies = {0.05};
  EXPECT_THROW((void)in_angle_domain(x, fixed, run), std::invalid_argument);
}

TEST(OrderMasks, RefusesAMaskAboveNyquistAndAMismatchedAngle) {
  const RunUp r = run_up(1200.0, 3000.0);
  MaskOptions m;
  m.orders = {12.0};  // 12 x 3000 rpm = 600 Hz > 500 Hz
  m.shaft_angle = r.angle;
  EXPECT_THAT([&] { (void)mask_emd(r.order2, EmdOptions{}, m); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("Nyquist")));
  m.orders = {2.0};
  m.shaft_angle.resize(kN / 2);
  EXPECT_THROW((void)mask_emd(r.order2, EmdOptions{}, m), std::invalid_argument);
  m.shaft_angle = r.angle;
  m.orders = {-2.0};
  EXPECT_THROW((void)mask_emd(r.order2, EmdOptions{}, m), std::invalid_argument);
}

}  // namespace

namespace {

// Two tones at frequency ratio r = f2 / f1 (f1 = 0.05 cycles per sample) and amplitude ratio a,
// which plain EMD cannot separate (Rilling & Flandrin 2008: ratios above about 0.6).
struct Tones {
  std::vector<double> x, fast, slow;
};
Tones tones(double r, double a) {
  Tones t;
  for (std::size_t i = 0; i < kN; ++i) {
    const double s = static_cast<double>(i);
    t.fast.push_back(std::cos(2.0 * std::numbers::pi * 0.05 * s));
    t.slow.push_back(a * std::cos(2.0 * std::numbers::pi * 0.05 * r * s + 0.4));
    t.x.push_back(t.fast.back() + t.slow.back());
  }
  return t;
}

TEST(AdaptiveMasks, SeparateTonesAtRatiosPointSevenAndPointEight) {
  // Known masks at the tones' frequencies (Sift's adaptive rule) and the automatic rule: each
  // IMF correlates >= 0.98 with its tone, where plain EMD's first IMF does not.
  std::size_t known_ok = 0, auto_ok = 0;
  for (double r : {0.7, 0.8}) {
    for (double a : {0.5, 1.0, 2.0}) {
      const Tones t = tones(r, a);
      EXPECT_LT(mid_corr(column(emd(t.x), 0), t.fast), 0.98) << r << " " << a;
      MaskOptions m;
      m.adaptive = true;
      m.frequencies = {0.05, 0.05 * r};
      m.max_imfs = 2;
      const Decomposition d = mask_emd(t.x, EmdOptions{}, m);
      ASSERT_GE(d.size(), 2U);
      const bool known =
          mid_corr(column(d, 0), t.fast) >= 0.98 && mid_corr(column(d, 1), t.slow) >= 0.98;
      EXPECT_TRUE(known) << "known masks, ratio " << r << ", amplitude " << a;
      known_ok += known ? 1 : 0;
      MaskOptions au;
      au.adaptive = true;
      au.automatic = true;
      const Decomposition e = mask_emd(t.x, EmdOptions{}, au);
      ASSERT_GE(e.size(), 2U);
      const bool automatic =
          mid_corr(column(e, 0), t.fast) >= 0.98 && mid_corr(column(e, 1), t.slow) >= 0.98;
      EXPECT_TRUE(automatic) << "--mask auto, ratio " << r << ", amplitude " << a;
      auto_ok += automatic ? 1 : 0;
    }
  }
  EXPECT_GE(auto_ok, known_ok);
}

TEST(AdaptiveMasks, TheEmdPackagesRuleStaysWhatItWas) {
  // adaptive off is emd 0.4's mask_sift (tested against its outputs in ReferenceMaskSift); on,
  // the masks differ: the two must not coincide.
  const Tones t = tones(0.7, 1.0);
  MaskOptions m;
  m.frequencies = {0.05, 0.035};
  m.max_imfs = 2;
  const Decomposition plain = mask_emd(t.x, EmdOptions{}, m);
  m.adaptive = true;
  const Decomposition adaptive = mask_emd(t.x, EmdOptions{}, m);
  EXPECT_NE(plain.imfs, adaptive.imfs);
}

}  // namespace
