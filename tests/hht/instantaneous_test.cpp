// SPDX-License-Identifier: GPL-2.0-or-later
// Instantaneous amplitude, phase and frequency (sift/hht/instantaneous.hpp) against signals
// whose true values are known in closed form: a tone, a linear chirp, an AM-FM signal.
#include "sift/hht/instantaneous.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <vector>

#include "signals.hpp"

namespace {

using namespace sift::hht;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr double kPi = std::numbers::pi;
constexpr double kFs = 1000.0;    // Hz
constexpr std::size_t kN = 4000;  // 4 s
constexpr FrequencyMethod kAllMethods[] = {FrequencyMethod::analytic, FrequencyMethod::nht,
                                           FrequencyMethod::dq, FrequencyMethod::gzc};

InstantaneousOptions options(FrequencyMethod m) {
  InstantaneousOptions o;
  o.method = m;
  o.sample_rate = kFs;
  return o;
}

// Largest |estimate - truth| / |truth| over the samples that are not flagged unreliable and lie
// in [from, to). Also checks that enough samples were left to make the maximum meaningful.
double max_rel_error(const std::vector<double>& est, const std::function<double(double)>& truth,
                     const std::vector<std::uint8_t>& flags, std::size_t from, std::size_t to) {
  double worst = 0.0;
  std::size_t used = 0;
  for (std::size_t i = from; i < to; ++i) {
    if (flags[i] & kUnreliable) continue;
    const double want = truth(static_cast<double>(i) / kFs);
    worst = std::max(worst, std::abs(est[i] - want) / std::abs(want));
    ++used;
  }
  EXPECT_GT(used, (to - from) / 2) << "too few reliable samples to judge";
  return worst;
}

void report(const char* what, FrequencyMethod m, double err) {
  std::printf("[ measured ] %s %s: %.3g\n", what, std::string(to_string(m)).c_str(), err);
}

TEST(InstantaneousTest, SteadyToneFrequencyWithinOneThousandthForEveryMethod) {
  // 37.3 Hz does not complete a whole number of periods in 4 s, so the FFT Hilbert transform
  // sees a jump at the wrap-around: the end treatment must keep it out of the interior.
  const double f = 37.3;
  const auto x = sift::test::tone(kN, kFs, f, 1.7, 0.4);
  for (FrequencyMethod m : kAllMethods) {
    const auto t = instantaneous(x, options(m));
    ASSERT_EQ(t.frequency.size(), kN);
    // "Away from the ends": the flagged end guard (one period) plus 5 % of the signal.
    const double err = max_rel_error(
        t.frequency, [&](double) { return f; }, t.flags, kN / 20, kN - kN / 20);
    report("tone frequency rel. error", m, err);
    EXPECT_LT(err, 1e-3) << to_string(m);  // the 0.1 %
    const double aerr = max_rel_error(
        t.amplitude, [](double) { return 1.7; }, t.flags, kN / 20, kN - kN / 20);
    report("tone amplitude rel. error", m, aerr);
    EXPECT_LT(aerr, 1e-3) << to_string(m);
  }
}

TEST(InstantaneousTest, LinearChirpFollowsTheLineWithinHalfAPercent) {
  const double f0 = 20.0, f1 = 80.0;
  const auto x = sift::test::linear_chirp(kN, kFs, f0, f1);
  const double rate = (f1 - f0) / (static_cast<double>(kN - 1) / kFs);
  for (FrequencyMethod m : kAllMethods) {
    const auto t = instantaneous(x, options(m));
    const double err = max_rel_error(
        t.frequency, [&](double s) { return f0 + rate * s; }, t.flags, kN / 20, kN - kN / 20);
    report("chirp frequency rel. error", m, err);
    EXPECT_LT(err, 5e-3) << to_string(m);  // the 0.5 %
  }
}

TEST(InstantaneousTest, AmFmSignalRecoversAmplitudeAndFrequency) {
  // a(t) = 1 + 0.3 cos(2 pi 0.5 t), f(t) = 50 + 5 cos(2 pi t): both vary slowly against the
  // 50 Hz carrier (Bedrosian's condition holds: the AM spectrum, below 0.5 Hz, lies under the
  // FM signal's band of 40-60 Hz), so a cos(phi) is the analytic signal's polar form.
  auto amp = [](double s) { return 1.0 + 0.3 * std::cos(2.0 * kPi * 0.5 * s); };
  auto freq = [](double s) { return 50.0 + 5.0 * std::cos(2.0 * kPi * s); };
  std::vector<double> x(kN);
  for (std::size_t i = 0; i < kN; ++i) {
    const double s = static_cast<double>(i) / kFs;
    x[i] = amp(s) * std::cos(2.0 * kPi * 50.0 * s + 5.0 * std::sin(2.0 * kPi * s));
  }
  // Tolerances (measured in brackets): frequency 0.2 % for every method. analytic/nht are
  // near-exact here (5e-6); dq interpolates the phase linearly across +-18 degrees of each
  // extremum, where the FM phase 5 sin(2 pi t) bends the phase by up to 1e-3 relative (6e-4);
  // gzc averages over up to a whole wave of 20 ms in which f moves by up to 0.6 Hz (8e-4).
  // Amplitude 0.1 %: the spline through the extrema, 10 ms apart, follows a 0.5 Hz AM to
  // O((2 pi 0.5 0.01)^4) (1e-5), and analytic's |z| differs from a by the Bedrosian error (5e-6).
  for (FrequencyMethod m : kAllMethods) {
    const auto t = instantaneous(x, options(m));
    const double ferr = max_rel_error(t.frequency, freq, t.flags, kN / 20, kN - kN / 20);
    const double aerr = max_rel_error(t.amplitude, amp, t.flags, kN / 20, kN - kN / 20);
    report("AM-FM frequency rel. error", m, ferr);
    report("AM-FM amplitude rel. error", m, aerr);
    EXPECT_LT(ferr, 2e-3) << to_string(m);
    EXPECT_LT(aerr, 1e-3) << to_string(m);
  }
}

TEST(InstantaneousTest, GzcAndAnalyticAgreeOnASlowChirp) {
  // 30 -> 40 Hz in 4 s: the frequency moves 0.05 Hz over GZC's longest (whole-wave) window.
  const auto x = sift::test::linear_chirp(kN, kFs, 30.0, 40.0);
  const auto a = instantaneous(x, options(FrequencyMethod::analytic));
  const auto g = instantaneous(x, options(FrequencyMethod::gzc));
  double worst = 0.0, mean = 0.0;
  std::size_t used = 0;
  for (std::size_t i = kN / 20; i < kN - kN / 20; ++i) {
    if ((a.flags[i] | g.flags[i]) & kUnreliable) continue;
    const double d = std::abs(a.frequency[i] - g.frequency[i]) / a.frequency[i];
    worst = std::max(worst, d);
    mean += d;
    ++used;
  }
  ASSERT_GT(used, kN / 2);
  mean /= static_cast<double>(used);
  std::printf("[ measured ] gzc vs analytic on a slow chirp: max %.3g, mean %.3g\n", worst, mean);
  // Each method is held to 0.1 % of the truth on a tone; their difference here (8e-5
  // measured) must stay inside that same 0.1 %.
  EXPECT_LT(worst, 1e-3);
}

TEST(InstantaneousTest, PhaseIsUnwrappedAndMatchesTheSignal) {
  const auto x = sift::test::tone(kN, kFs, 12.5, 1.0, 0.3);
  for (FrequencyMethod m : kAllMethods) {
    const auto t = instantaneous(x, options(m));
    // Unwrapped: 12.5 Hz over 4 s is 50 turns.
    const double turns = (t.phase[kN - 1] - t.phase[0]) / (2.0 * kPi);
    EXPECT_NEAR(turns, 12.5 * static_cast<double>(kN - 1) / kFs, 0.01) << to_string(m);
    // a cos(phase) reproduces x in the interior to 1e-3 of the amplitude.
    double worst = 0.0;
    for (std::size_t i = kN / 10; i < kN - kN / 10; ++i) {
      worst = std::max(worst, std::abs(t.amplitude[i] * std::cos(t.phase[i]) - x[i]));
    }
    EXPECT_LT(worst, 1e-3) << to_string(m);
  }
}

TEST(InstantaneousTest, RobustDerivativeEqualsCentralBelowAQuarterOfTheRate) {
  const auto x = sift::test::linear_chirp(kN, kFs, 20.0, 200.0);
  auto o = options(FrequencyMethod::analytic);
  const auto central = instantaneous(x, o);
  o.derivative = PhaseDerivative::robust;
  const auto robust = instantaneous(x, o);
  for (std::size_t i = 0; i < kN; ++i) {
    EXPECT_NEAR(robust.frequency[i], central.frequency[i], 1e-9) << i;
  }
}

TEST(InstantaneousTest, FlagsEndsLowAmplitudeAndNegativeFrequency) {
  // A tone that is switched off halfway: the second half has zero amplitude.
  auto x = sift::test::tone(kN, kFs, 25.0);
  for (std::size_t i = kN / 2; i < kN; ++i) x[i] = 0.0;
  auto o = options(FrequencyMethod::analytic);
  o.end_guard = 40;
  const auto t = instantaneous(x, o);
  for (std::size_t i = 0; i < 40; ++i) {
    EXPECT_TRUE(t.flags[i] & kEnd);
    EXPECT_TRUE(t.flags[kN - 1 - i] & kEnd);
  }
  EXPECT_FALSE(t.flags[40] & kEnd);
  // Well after the switch-off the amplitude is below 1 % of the peak.
  EXPECT_TRUE(t.flags[kN / 2 + 300] & kLowAmplitude);
  EXPECT_FALSE(t.flags[kN / 4] & kUnreliable);

  // Two tones whose weaker one is ahead in frequency make the phase run backwards where the
  // resultant vector passes near zero: 1.0 at 10 Hz plus 0.95 at 30 Hz (Huang 2009, fig. 2's
  // "riding wave" argument). The flag must mark exactly the negative estimates.
  std::vector<double> y(kN);
  for (std::size_t i = 0; i < kN; ++i) {
    const double s = static_cast<double>(i) / kFs;
    y[i] = std::cos(2.0 * kPi * 10.0 * s) + 0.95 * std::cos(2.0 * kPi * 30.0 * s);
  }
  o.end_guard = 0;
  o.amplitude_floor = 0.0;
  const auto u = instantaneous(y, o);
  std::size_t negative = 0;
  for (std::size_t i = 0; i < kN; ++i) {
    EXPECT_EQ((u.flags[i] & kNegativeFrequency) != 0, u.frequency[i] < 0.0);
    negative += u.frequency[i] < 0.0;
  }
  EXPECT_GT(negative, 0u);
}

TEST(InstantaneousTest, SmoothingAveragesTheFrequency) {
  const auto x = sift::test::linear_chirp(kN, kFs, 20.0, 80.0);
  auto o = options(FrequencyMethod::analytic);
  const auto raw = instantaneous(x, o);
  o.smoothing = 11;
  const auto smooth = instantaneous(x, o);
  double mean = 0.0;
  for (std::size_t i = 995; i <= 1005; ++i) mean += raw.frequency[i];
  EXPECT_NEAR(smooth.frequency[1000], mean / 11.0, 1e-9);
  EXPECT_DOUBLE_EQ(smooth.frequency[0], raw.frequency[0]);  // the window shrinks at the ends
}

TEST(InstantaneousTest, NormalisationGivesUnitFmPartAndProductEnvelope) {
  std::vector<double> x(kN);
  for (std::size_t i = 0; i < kN; ++i) {
    const double s = static_cast<double>(i) / kFs;
    x[i] = (2.0 + std::sin(2.0 * kPi * 0.3 * s)) * std::cos(2.0 * kPi * 40.0 * s);
  }
  const auto r = normalise(x, options(FrequencyMethod::nht));
  EXPECT_GE(r.iterations, 1u);
  double worst = 0.0;
  for (std::size_t i = 0; i < kN; ++i) {
    EXPECT_LE(std::abs(r.fm[i]), 1.0);
    worst = std::max(worst, std::abs(r.amplitude[i] * r.fm[i] - x[i]));
  }
  // x = amplitude * fm exactly, except where fm was clipped to [-1, 1] (by at most the
  // normalisation tolerance, 1e-6, times the amplitude, 3).
  EXPECT_LT(worst, 1e-5);
}

TEST(InstantaneousTest, NormalisedAmplitudeStaysBoundedOnASlowImf) {
  // 0.6 Hz over 4 s: five extrema. The envelope is never taken below |fm|, so the amplitude
  // stays at the tone's 1 (before that rule the spline's dips made it overflow).
  const auto slow = sift::test::tone(kN, kFs, 0.6);
  for (FrequencyMethod m : {FrequencyMethod::nht, FrequencyMethod::dq}) {
    const auto t = instantaneous(slow, options(m));
    for (std::size_t i = 0; i < kN; ++i) {
      ASSERT_TRUE(std::isfinite(t.amplitude[i])) << i;
      ASSERT_LE(t.amplitude[i], 1.0 + 1e-6) << i;
    }
  }
}

TEST(InstantaneousTest, NormalisedAmplitudeStaysBoundedAtAnAmplitudeStep) {
  // A tone that drops by 1e9 at one sample. The cubic envelope overshoots beside the drop and
  // the three-sample vertex fit reads the step as a short period; before both were bounded the
  // passes compounded and the amplitude reached 3e5 ten samples before the step. Measured now:
  // at most 1.25 (true 1), the same after 10 or 100 passes (they converge in 6). The spline's
  // ringing still reaches back from the step, decaying about 12-fold a period: within 1 % from
  // 3 periods before it, 6e-4 from 4 periods.
  auto x = sift::test::tone(kN, kFs, 25.0);
  for (std::size_t i = kN / 2; i < kN; ++i) x[i] *= 1e-9;
  for (FrequencyMethod m : {FrequencyMethod::nht, FrequencyMethod::dq}) {
    for (unsigned passes : {10u, 100u}) {
      auto o = options(m);
      o.normalisation_iterations = passes;
      const auto t = instantaneous(x, o);
      for (std::size_t i = 0; i < kN; ++i) ASSERT_LE(t.amplitude[i], 1.3) << i;
      // Four periods (160 samples) and more before the step the amplitude is the tone's.
      for (std::size_t i = 100; i < kN / 2 - 160; ++i) ASSERT_NEAR(t.amplitude[i], 1.0, 1e-2) << i;
    }
  }
}

TEST(InstantaneousTest, MatrixFormMatchesColumnByColumn) {
  Eigen::MatrixXd imfs(500, 2);
  const auto a = sift::test::tone(500, kFs, 100.0);
  const auto b = sift::test::tone(500, kFs, 15.0, 0.5);
  for (Eigen::Index i = 0; i < 500; ++i) {
    imfs(i, 0) = a[static_cast<std::size_t>(i)];
    imfs(i, 1) = b[static_cast<std::size_t>(i)];
  }
  const auto all =
      instantaneous(Eigen::Ref<const Eigen::MatrixXd>(imfs), options(FrequencyMethod::nht));
  const auto one = instantaneous(b, options(FrequencyMethod::nht));
  ASSERT_EQ(all.imfs(), 2u);
  ASSERT_EQ(all.samples(), 500u);
  for (std::size_t i = 0; i < 500; ++i) {
    EXPECT_EQ(all.frequency(static_cast<Eigen::Index>(i), 1), one.frequency[i]);
    EXPECT_EQ(all.reliable(i, 1), (one.flags[i] & kUnreliable) == 0);
  }
}

TEST(InstantaneousContractTest, RejectsBadOptionsAndInput) {
  auto o = options(FrequencyMethod::analytic);
  o.sample_rate = 0.0;
  const std::vector<double> x(16, 1.0);
  EXPECT_THAT([&] { (void)instantaneous(x, o); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("sample_rate")));
  o = options(FrequencyMethod::analytic);
  o.smoothing = 4;
  EXPECT_THAT([&] { (void)instantaneous(x, o); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("smoothing")));
  o = options(FrequencyMethod::analytic);
  o.amplitude_floor = 1.0;
  EXPECT_THAT([&] { (void)instantaneous(x, o); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("amplitude_floor")));
  o = options(FrequencyMethod::dq);
  o.dq_limit = 0.0;
  EXPECT_THAT([&] { (void)instantaneous(x, o); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("dq_limit")));
  std::vector<double> bad(16, 0.0);
  bad[7] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT([&] { (void)instantaneous(bad, options(FrequencyMethod::gzc)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("x[7]")));
  EXPECT_THAT([] { (void)parse_frequency_method("hilbert"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("analytic, nht, dq, gzc")));
  EXPECT_EQ(parse_frequency_method("dq"), FrequencyMethod::dq);
}

TEST(InstantaneousContractTest, ShortAndFlatInputs) {
  for (FrequencyMethod m : kAllMethods) {
    EXPECT_TRUE(instantaneous(std::vector<double>{}, options(m)).frequency.empty());
    const auto two = instantaneous(std::vector<double>{1.0, -2.0}, options(m));
    EXPECT_EQ(two.amplitude, (std::vector<double>{1.0, 2.0}));
    EXPECT_EQ(two.flags[0] & kEnd, kEnd);
    // A zero signal: zero amplitude everywhere, every sample flagged, nothing NaN.
    const auto z = instantaneous(std::vector<double>(64, 0.0), options(m));
    for (std::size_t i = 0; i < 64; ++i) {
      EXPECT_EQ(z.amplitude[i], 0.0) << to_string(m);
      EXPECT_TRUE(std::isfinite(z.frequency[i])) << to_string(m);
      EXPECT_TRUE(z.flags[i] & kLowAmplitude) << to_string(m);
    }
  }
}

}  // namespace
