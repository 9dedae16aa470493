// SPDX-License-Identifier: GPL-2.0-or-later
#include "sift/hht/emd.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "emd_signals.hpp"
#include "sift/hht/presets.hpp"

namespace {

using namespace sift::hht;
using sift::test::correlation;
using sift::test::tone;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// max |x - (sum imfs + residual)| / max |x|, recomputed here independently of the library's
// own reconstruction_error.
double completeness_error(const std::vector<double>& x, const Decomposition& d) {
  double err = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    double s = d.residual(static_cast<Eigen::Index>(i));
    for (Eigen::Index k = 0; k < d.imfs.cols(); ++k) s += d.imfs(static_cast<Eigen::Index>(i), k);
    err = std::max(err, std::abs(x[i] - s));
    scale = std::max(scale, std::abs(x[i]));
  }
  return scale > 0.0 ? err / scale : err;
}

std::vector<double> column(const Decomposition& d, std::size_t k) {
  const auto s = d.imf(k);
  return {s.begin(), s.end()};
}

std::vector<double> test_signal(std::size_t n) {
  // A chirp-like sum plus noise: extrema of every spacing.
  auto x = sift::test::white_noise(n, 11);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i);
    x[i] = 0.3 * x[i] + std::sin(0.002 * t * t / 8.0) + 0.5 * std::cos(2.0 * M_PI * t / 97.0);
  }
  return x;
}

TEST(EmdTest, CompleteForEveryOption) {
  const auto x = test_signal(600);
  int runs = 0;
  for (Spline sp : {Spline::not_a_knot, Spline::natural, Spline::pchip, Spline::akima}) {
    for (Boundary b : {Boundary::mirror, Boundary::linear_extrapolation, Boundary::none,
                       Boundary::antisymmetric}) {
      for (StopRule r :
           {StopRule::fixed, StopRule::s_number, StopRule::cauchy_sd, StopRule::rilling}) {
        for (bool parabolic : {false, true}) {
          EmdOptions o{.sifting = {.rule = r, .max_siftings = 60},
                       .spline = sp,
                       .boundary = b,
                       .parabolic_extrema = parabolic};
          const Decomposition d = emd(x, o);
          // The residue is updated by r -= imf, so the sum telescopes to x up to ~K roundings
          // of |x|: 1e-12 relative leaves a factor ~100 of margin for K ~ 8.
          ASSERT_LT(completeness_error(x, d), 1e-12);
          ASSERT_LT(d.reconstruction_error, 1e-12);
          ASSERT_GE(d.size(), 2U);
          ASSERT_TRUE(d.imfs.allFinite());
          ++runs;
        }
      }
    }
  }
  EXPECT_EQ(runs, 128);
}

TEST(EmdTest, SeparatesTwoTonesWithFrequencyRatioAQuarter) {
  const std::size_t n = 2048;
  const auto fast = tone(n, 1.0 / 16.0);
  const auto slow = tone(n, 1.0 / 64.0, 1.0, 0.3);
  const auto x = sift::test::add(fast, slow);
  const Decomposition d = emd(x);
  ASSERT_GE(d.size(), 2U);
  // Away from the ends (the boundary errors spread about one slow period), each IMF matches its
  // tone closely: above 0.99 is the requirement.
  const std::size_t a = 128, b = n - 128;
  const double c1 = correlation(column(d, 0), fast, a, b);
  const double c2 = correlation(column(d, 1), slow, a, b);
  EXPECT_GT(c1, 0.99);
  EXPECT_GT(c2, 0.99);
  RecordProperty("corr_imf1", std::to_string(c1));
  RecordProperty("corr_imf2", std::to_string(c2));
}

TEST(EmdTest, ToneAndTrendLeaveTheTrendAsResidue) {
  const std::size_t n = 2048;
  auto x = tone(n, 1.0 / 25.0);
  std::vector<double> trend(n);
  for (std::size_t i = 0; i < n; ++i) {
    trend[i] = 2.0 * static_cast<double>(i) / static_cast<double>(n) - 1.0;
    x[i] += trend[i];
  }
  const Decomposition d = emd(x);
  ASSERT_GE(d.size(), 1U);
  EXPECT_GT(correlation(column(d, 0), tone(n, 1.0 / 25.0), 100, n - 100), 0.99);
  // The residue (with whatever tiny IMFs the end effects leave) is the line: within 2% of the
  // tone amplitude in the interior.
  std::vector<double> slow(n);
  for (std::size_t i = 0; i < n; ++i) {
    slow[i] = d.residual(static_cast<Eigen::Index>(i));
  }
  double worst = 0.0;
  for (std::size_t i = 100; i < n - 100; ++i) worst = std::max(worst, std::abs(slow[i] - trend[i]));
  EXPECT_LT(worst, 0.02);
  EXPECT_EQ(d.stop, DecompositionStop::few_extrema);
}

TEST(EmdTest, PureToneGivesOneImf) {
  // A cosine with an integer period: its extrema are samples of value +-1, both envelopes are
  // exactly constant, the mean is exactly zero, so the IMF is the tone and the residue zero.
  const std::size_t n = 1024;
  const auto x = tone(n, 1.0 / 32.0, 1.0, M_PI / 2.0);
  const Decomposition d = emd(x);
  ASSERT_EQ(d.size(), 1U);
  EXPECT_EQ(d.stop, DecompositionStop::small_residue);  // the residue is 0: below the floor
  EXPECT_LT(d.residual.cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(d.stats[0].stop, SiftStop::rilling);
  EXPECT_EQ(d.stats[0].siftings, 0U);  // already an IMF: the default sifts it not at all
  EXPECT_EQ(d.stats[0].maxima, 31U);   // the peak at sample 0 is an end, not an extremum
  EXPECT_EQ(d.stats[0].minima, 32U);
  EXPECT_NEAR(d.stats[0].energy_share, 1.0, 1e-15);
}

TEST(EmdTest, GeneralToneGivesOneImfUnderTheEnergyRatio) {
  // A tone whose period is not a whole number of samples leaves a residue of a few 1e-3
  // (sampled maxima are not the true peaks); MATLAB's energy-ratio stop (here 30 dB) ends the
  // decomposition there.
  const std::size_t n = 2000;
  const auto x = tone(n, 1.0 / 37.3, 1.0, 0.2);
  const Decomposition d = emd(x, {.parabolic_extrema = true, .max_energy_ratio_db = 30.0});
  EXPECT_EQ(d.size(), 1U);
  EXPECT_EQ(d.stop, DecompositionStop::energy_ratio);
  EXPECT_GT(correlation(column(d, 0), x, 100, n - 100), 0.9999);
}

// Rilling & Flandrin (2008), "One or two frequencies? The empirical mode decomposition
// answers", IEEE TSP 56(1): x = cos(2 pi f1 t) + a cos(2 pi f f1 t + phi), f < 1. With 10
// fixed siftings, EMD separates the tones when f is small enough (roughly f < 0.5 for a <= 1,
// shrinking as a grows) and merges them into IMF 1 near f = 1. c = ||imf1 - x1|| / ||x2|| is
// ~0 for separation and ~1 for merging.
double rilling_flandrin_c(double a, double f) {
  const std::size_t n = 4096;
  const double f1 = 1.0 / 20.0;
  const auto x1 = tone(n, f1, 1.0, M_PI / 2.0);
  const auto x2 = tone(n, f * f1, a, M_PI / 2.0 + 0.7);
  const auto x = sift::test::add(x1, x2);
  const Decomposition d =
      emd(x, {.max_imfs = 1,
              .sifting = {.rule = StopRule::fixed, .fixed_siftings = 10},
              .spline = Spline::not_a_knot});  // the paper's setting: cubic splines
  const auto imf1 = column(d, 0);
  const std::size_t lo = 400, hi = n - 400;
  double e = 0.0, s = 0.0;
  for (std::size_t i = lo; i < hi; ++i) {
    e += (imf1[i] - x1[i]) * (imf1[i] - x1[i]);
    s += x2[i] * x2[i];
  }
  return std::sqrt(e / s);
}

TEST(EmdTest, OneOrTwoFrequenciesWellInsideSeparate) {
  // Well inside the separation region of the paper's Fig. 3: c below 0.1.
  EXPECT_LT(rilling_flandrin_c(0.5, 0.2), 0.1);
  EXPECT_LT(rilling_flandrin_c(1.0, 0.25), 0.1);
  EXPECT_LT(rilling_flandrin_c(2.0, 0.15), 0.1);
}

TEST(EmdTest, OneOrTwoFrequenciesWellOutsideMerge) {
  // Near f = 1 the sum is one AM-FM oscillation: IMF 1 takes both tones, c near 1.
  EXPECT_GT(rilling_flandrin_c(1.0, 0.9), 0.8);
  EXPECT_GT(rilling_flandrin_c(0.5, 0.85), 0.8);
}

TEST(EmdTest, ShortInputsGiveNoImf) {
  const std::vector<std::vector<double>> inputs = {
      {}, {1.0}, {1.0, -2.0}, {1.0, -1.0, 1.0}, {0.0, 1.0, 0.0, 1.0}};
  for (const auto& x : inputs) {
    const Decomposition d = emd(x);
    EXPECT_EQ(d.size(), 0U) << x.size();
    ASSERT_EQ(static_cast<std::size_t>(d.residual.size()), x.size());
    for (std::size_t i = 0; i < x.size(); ++i)
      EXPECT_EQ(d.residual(static_cast<Eigen::Index>(i)), x[i]);
    EXPECT_EQ(d.imfs.rows(), static_cast<Eigen::Index>(x.size()));
  }
  EXPECT_EQ(emd(std::vector<double>{1.0, 2.0, 3.0}).stop, DecompositionStop::too_few_samples);
  EXPECT_EQ(emd(std::vector<double>{0.0, 1.0, 0.0, 1.0}).stop, DecompositionStop::few_extrema);
}

TEST(EmdTest, ConstantAndMonotoneSignalsAreAllResidue) {
  const std::vector<double> c(100, 3.5);
  const Decomposition dc = emd(c);
  EXPECT_EQ(dc.size(), 0U);
  EXPECT_EQ(dc.stop, DecompositionStop::few_extrema);
  EXPECT_EQ(dc.residual(50), 3.5);
  std::vector<double> m(100);
  for (std::size_t i = 0; i < m.size(); ++i) m[i] = std::exp(0.01 * static_cast<double>(i));
  const Decomposition dm = emd(m);
  EXPECT_EQ(dm.size(), 0U);
  EXPECT_EQ(dm.residual(99), m[99]);
}

TEST(EmdTest, AlternatingSignalIsOneImf) {
  // Envelopes through +1 and -1 are constant: the mean is exactly 0. (Not under `none`, whose
  // end knots put x(63) = -1 on the upper envelope, nor `antisymmetric`, whose odd reflection
  // about x(0) = 1 makes a maximum of 2 - (-1) = 3.)
  std::vector<double> x(64);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = (i % 2 == 0) ? 1.0 : -1.0;
  for (Boundary b : {Boundary::mirror, Boundary::linear_extrapolation}) {
    const Decomposition d = emd(x, {.boundary = b});
    ASSERT_EQ(d.size(), 1U);
    EXPECT_EQ(column(d, 0), x);
    EXPECT_EQ(d.residual.cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(EmdTest, PlateausAreSiftedWithoutTrouble) {
  // A clipped tone: flat tops and bottoms of 3-6 samples.
  auto x = tone(800, 1.0 / 40.0, 1.5);
  for (double& v : x) v = std::clamp(v, -1.0, 1.0);
  const Decomposition d = emd(x);
  ASSERT_GE(d.size(), 1U);
  EXPECT_LT(completeness_error(x, d), 1e-12);
  EXPECT_TRUE(d.imfs.allFinite());
  EXPECT_GT(correlation(column(d, 0), x, 80, 720), 0.98);
}

TEST(EmdTest, NonFiniteInputIsRejected) {
  std::vector<double> x(50, 1.0);
  x[17] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT([&] { (void)emd(x); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("hht::emd: x[17] = nan")));
  x[17] = -std::numeric_limits<double>::infinity();
  EXPECT_THAT([&] { (void)emd(x); }, ThrowsMessage<std::invalid_argument>(HasSubstr("-inf")));
}

TEST(EmdTest, BadOptionsNameTheField) {
  const std::vector<double> x = tone(64, 0.1);
  auto expect_field = [&](const EmdOptions& o, const char* field) {
    EXPECT_THAT([&] { (void)emd(x, o); }, ThrowsMessage<std::invalid_argument>(HasSubstr(field)));
  };
  expect_field({.sifting = {.max_siftings = 0}}, "sifting.max_siftings = 0");
  expect_field({.sifting = {.fixed_siftings = 0}}, "sifting.fixed_siftings");
  expect_field({.sifting = {.s_number = 0}}, "sifting.s_number");
  expect_field({.sifting = {.sd_threshold = 0.0}}, "sifting.sd_threshold");
  expect_field({.sifting = {.theta1 = 0.3, .theta2 = 0.1}}, "sifting.theta2");
  expect_field({.sifting = {.alpha = 1.5}}, "sifting.alpha");
  expect_field({.mirror_extrema = 0}, "mirror_extrema");
  expect_field({.max_energy_ratio_db = -1.0}, "max_energy_ratio_db");
  expect_field({.spline = static_cast<Spline>(9)}, "spline");
  expect_field({.boundary = static_cast<Boundary>(9)}, "boundary");
}

TEST(EmdTest, StopRulesAreRecorded) {
  const auto x = test_signal(1000);
  const Decomposition f =
      emd(x, {.sifting = {.rule = StopRule::fixed, .fixed_siftings = 7, .max_siftings = 50}});
  for (const auto& s : f.stats) {
    EXPECT_EQ(s.siftings, 7U);
    EXPECT_EQ(s.stop, SiftStop::fixed);
  }
  const Decomposition capped =
      emd(x, {.sifting = {.rule = StopRule::fixed, .fixed_siftings = 30, .max_siftings = 5}});
  EXPECT_EQ(capped.stats[0].siftings, 5U);
  EXPECT_EQ(capped.stats[0].stop, SiftStop::max_siftings);
  EXPECT_FALSE(capped.all_converged());
  const Decomposition sd = emd(x, {.sifting = {.rule = StopRule::cauchy_sd}});
  EXPECT_EQ(sd.stats[0].stop, SiftStop::cauchy_sd);
  const Decomposition ri = emd(x, preset("rilling"));
  EXPECT_EQ(ri.stats[0].stop, SiftStop::rilling);
  const Decomposition fh = emd(x, {.sifting = {.rule = StopRule::fix_h}});
  EXPECT_EQ(fh.stats[0].stop, SiftStop::fix_h);
  EXPECT_GE(fh.stats[0].siftings, 4U);
  // An IMF's extrema and zero crossings differ by at most one under the FIX_H rule...
  const auto e = fh.stats[0].maxima + fh.stats[0].minima;
  EXPECT_LE(std::max(e, fh.stats[0].zero_crossings) - std::min(e, fh.stats[0].zero_crossings), 1U);
  // ... and under the S-number, which also needs S + 1 counts in a row that move by at most
  // one: at least S siftings.
  const Decomposition sn = emd(x, {.sifting = {.rule = StopRule::s_number, .s_number = 4}});
  EXPECT_EQ(sn.stats[0].stop, SiftStop::s_number);
  EXPECT_GE(sn.stats[0].siftings, 4U);
  const auto es = sn.stats[0].maxima + sn.stats[0].minima;
  EXPECT_LE(std::max(es, sn.stats[0].zero_crossings) - std::min(es, sn.stats[0].zero_crossings),
            1U);
  const Decomposition py = emd(x, preset("pyemd"));
  EXPECT_EQ(py.stats[0].stop, SiftStop::pyemd);
}

TEST(EmdTest, ImfCountConventions) {
  const auto x = sift::test::white_noise(1024, 3);
  // Automatic: at most floor(log2 1024) - 1 = 9 IMFs.
  const Decomposition d = emd(x, {.sifting = {.rule = StopRule::fixed}});
  EXPECT_LE(d.size(), 9U);
  EXPECT_EQ(d.stop, d.size() == 9U ? DecompositionStop::max_imfs : DecompositionStop::few_extrema);
  EXPECT_EQ(emd(x, {.max_imfs = 3}).size(), 3U);
  EXPECT_EQ(emd(x, {.max_imfs = 3}).stop, DecompositionStop::max_imfs);
  const Decomposition u = emd(x, {.max_imfs = kUnlimitedImfs});
  EXPECT_EQ(u.stop, DecompositionStop::few_extrema);
  EXPECT_GE(u.size(), d.size());
}

TEST(EmdTest, DiagnosticsOfWhiteNoise) {
  const auto x = sift::test::white_noise(2048, 5);
  const Decomposition d = emd(x);
  double share = 0.0;
  for (const auto& s : d.stats) share += s.energy_share;
  EXPECT_LE(share, 1.0 + 1e-12);
  EXPECT_GT(d.stats[0].energy_share, 0.4);  // IMF 1 of white noise holds about half the energy
  // IMFs are nearly orthogonal (Huang 1998 report |IO| of a few percent).
  EXPECT_LT(std::abs(d.orthogonality_index), 0.1);
  EXPECT_LT(d.reconstruction_error, 1e-14);
}

TEST(EmdTest, DeterministicBitwise) {
  const auto x = test_signal(700);
  const Decomposition a = emd(x), b = emd(x);
  EXPECT_EQ(a.imfs, b.imfs);
  EXPECT_EQ(a.residual, b.residual);
}

TEST(EmdTest, PresetsMatchTheirDocumentation) {
  EXPECT_EQ(preset("rilling").sifting.rule, StopRule::rilling);
  EXPECT_EQ(preset("rilling").sifting.max_siftings, 2000U);
  EXPECT_EQ(preset("libeemd").boundary, Boundary::linear_extrapolation);
  EXPECT_EQ(preset("libeemd").sifting.s_number, 4U);
  EXPECT_EQ(preset("libeemd").sifting.max_siftings, 50U);
  EXPECT_EQ(preset("matlab").max_imfs, 10U);
  EXPECT_EQ(preset("matlab").max_energy_ratio_db, 20.0);
  EXPECT_EQ(preset("pyemd").sifting.max_siftings, 999U);  // MAX_ITERATION 1000 breaks first
  EXPECT_EQ(preset("pyemd").sifting.rule, StopRule::pyemd);
  EXPECT_EQ(preset("emd").boundary, Boundary::reflect_extrema);
  EXPECT_EQ(preset("emd").sifting.sd_threshold, 0.1);
  EXPECT_EQ(preset_names().size(), 6U);
  const auto x = test_signal(512);
  for (auto name : preset_names()) {
    const Decomposition d = emd(x, preset(name));
    EXPECT_LT(completeness_error(x, d), 1e-12) << name;
  }
  EXPECT_THAT([] { (void)preset("nope"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("name = \"nope\"")));
}

}  // namespace

namespace {

// The battery signals of the default's choice (tests/battery/emd_battery.py) that broke the
// old default: issue #13's 50 Hz sine followed by 0.3 sin 2 pi 200 t, and a 100 Hz tone with
// 400 Hz bursts switched on and off abruptly.
std::vector<double> intermittent() {
  std::vector<double> x(16000);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = static_cast<double>(i) / 2000.0;
    x[i] = t < 4.0 ? std::sin(2.0 * M_PI * 50.0 * t) : 0.3 * std::sin(2.0 * M_PI * 200.0 * t);
  }
  return x;
}

std::vector<double> bursts() {
  std::vector<double> x(4000);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = static_cast<double>(i) / 1000.0;
    x[i] = std::sin(2.0 * M_PI * 100.0 * t) +
           (std::fmod(t, 1.0) < 0.2 ? 0.5 * std::sin(2.0 * M_PI * 400.0 * t) : 0.0);
  }
  return x;
}

}  // namespace

TEST(EmdDefault, DoesNotInventModes) {
  // Already an IMF (a sine then a smaller, faster one): one IMF equal to the signal, nothing
  // that cancels, as emd.m gives. The old default (fix_h 4, cubic) gave 7 IMFs with a leak of
  // 2.12 and an orthogonality index of -1.1 here.
  const auto x = intermittent();
  const Decomposition d = emd(x);
  ASSERT_EQ(d.size(), 1U);
  EXPECT_EQ(d.stats[0].siftings, 0U);
  EXPECT_NEAR(d.energy_leak, 1.0, 1e-12);
  EXPECT_LT(d.residual.cwiseAbs().maxCoeff(), 1e-12);
  const Decomposition old = emd(
      x, {.sifting = {.rule = StopRule::fix_h, .max_siftings = 50}, .spline = Spline::not_a_knot});
  EXPECT_GT(old.energy_leak, 1.5);  // the failure the default must not have
  EXPECT_LT(old.orthogonality_index, -0.5);
}

TEST(EmdDefault, NoCancellingModesAtAbruptBursts) {
  // Cubic envelopes overshoot where the bursts switch; with Rilling's stop they leak 4.2 here.
  // The default's shape-preserving envelopes keep the components' energies to the signal's.
  const auto x = bursts();
  const Decomposition d = emd(x);
  EXPECT_LT(d.energy_leak, 1.1);
  EXPECT_LT(d.orthogonality_emdm, 0.1);
  const Decomposition cubic = emd(x, {.spline = Spline::not_a_knot});
  EXPECT_GT(cubic.energy_leak, 1.5);
}

TEST(EmdDefault, DiagnosticsAgreeWithTheirDefinitions) {
  // energy_leak = sum ||c||^2 / ||x||^2 and emd.m's io() = 1/2 sum_{j != k} |<c_j, c_k>| /
  // sum x^2, against sums written out here.
  const auto x = test_signal(2000);
  const Decomposition d = emd(x, {.sifting = {.rule = StopRule::fixed}});
  const auto k = static_cast<Eigen::Index>(d.size());
  Eigen::MatrixXd c(d.imfs.rows(), k + 1);
  c.leftCols(k) = d.imfs;
  c.col(k) = d.residual;
  double ex = 0.0;
  for (double v : x) ex += v * v;
  const Eigen::MatrixXd g = c.transpose() * c;
  double pairs = 0.0;
  for (Eigen::Index i = 0; i <= k; ++i) {
    for (Eigen::Index j = 0; j <= k; ++j) {
      if (i != j) pairs += std::abs(g(i, j));
    }
  }
  EXPECT_NEAR(d.energy_leak, g.trace() / ex, 1e-12);
  EXPECT_NEAR(d.orthogonality_emdm, 0.5 * pairs / ex, 1e-12);
  EXPECT_GE(d.orthogonality_emdm, std::abs(d.orthogonality_index) / 2.0 - 1e-12);
}
