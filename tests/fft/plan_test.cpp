// SPDX-License-Identifier: GPL-2.0-or-later
// RealPlan / ComplexPlan: accuracy against a long-double DFT, analytic cases, scaling modes,
// contracts, the plan cache, wisdom and concurrent execution.
#include "sift/fft/plan.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <thread>

#include "reference_dft.hpp"
#include "signals.hpp"

namespace sift::fft {
namespace {

using cplx = std::complex<double>;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
constexpr double kEps = std::numeric_limits<double>::epsilon();

std::vector<cplx> complex_noise(std::size_t n, std::uint64_t seed) {
  const auto re = test::uniform_noise(n, seed), im = test::uniform_noise(n, seed + 1000);
  std::vector<cplx> z(n);
  for (std::size_t i = 0; i < n; ++i) z[i] = {re[i], im[i]};
  return z;
}

// Tolerance c eps log2(n) with c = 2 (and log2 taken as >= 1). FFTW's measured rms error grows
// like eps sqrt(log2 n) (FFTW accuracy benchmarks), so c = 2 leaves a margin of several times
// over what is observed (the largest measured ratio error / (eps log2 n) is printed below).
double tolerance(std::size_t n) {
  return 2.0 * kEps * std::max(1.0, std::log2(static_cast<double>(n)));
}

struct Worst {
  double ratio = 0.0;
  std::size_t n = 0;
  void record(double err, std::size_t size) {
    const double r = err / (kEps * std::max(1.0, std::log2(static_cast<double>(size))));
    if (r > ratio) {
      ratio = r;
      n = size;
    }
  }
};

/// The bins checked for length n and `count` bins: all of them up to n = 256; above, DC,
/// Nyquist, the first and last few, and the rest spread by a prime stride. Each bin of a DFT is
/// an independent sum, so a subset checks the same per-bin error; it keeps the O(n^2)
/// long-double reference for every n in 1..1024 at ~4e7 operations instead of 5e8 (the suite
/// must stay fast under AddressSanitizer too).
std::vector<std::size_t> checked_bins(std::size_t n, std::size_t count) {
  std::vector<std::size_t> bins;
  if (n <= 256) {
    for (std::size_t k = 0; k < count; ++k) bins.push_back(k);
    return bins;
  }
  for (std::size_t k = 0; k < 4; ++k) {
    bins.push_back(k);
    bins.push_back(count - 1 - k);
  }
  for (std::size_t i = 0; i < 56; ++i) bins.push_back((i * 7919 + 13) % count);
  return bins;
}

template <typename T>
double bins_error(std::span<const T> x, std::span<const cplx> out,
                  const std::vector<std::size_t>& bins, int sign) {
  const auto ref = test::reference_dft_bins<T>(x, bins, sign);
  std::vector<cplx> picked;
  for (auto b : bins) picked.push_back(out[b]);
  return static_cast<double>(test::relative_l2<cplx>(picked, ref));
}

TEST(PlanAccuracyTest, RealForwardMatchesReferenceDftForEveryLengthUpTo1024) {
  Worst worst;
  for (std::size_t n = 1; n <= 1024; ++n) {
    const auto x = test::uniform_noise(n, 1234 + n);
    const RealPlan plan(n);
    std::vector<cplx> out(plan.spectrum_size());
    plan.forward(x, out);
    const double err = bins_error<double>(x, out, checked_bins(n, out.size()), -1);
    ASSERT_LT(err, tolerance(n)) << "n = " << n;
    worst.record(err, n);
  }
  std::printf("real forward n<=1024: max err/(eps log2 n) = %.3f at n = %zu\n", worst.ratio,
              worst.n);
}

TEST(PlanAccuracyTest, ComplexForwardAndInverseMatchReferenceDftForEveryLengthUpTo1024) {
  Worst fwd, inv;
  for (std::size_t n = 1; n <= 1024; ++n) {
    const auto z = complex_noise(n, 99 + n);
    const ComplexPlan plan(n);
    const auto bins = checked_bins(n, n);
    std::vector<cplx> out(n);
    plan.forward(z, out, Scaling::none);
    const double err = bins_error<cplx>(z, out, bins, -1);
    ASSERT_LT(err, tolerance(n)) << "forward n = " << n;
    fwd.record(err, n);
    plan.inverse(z, out, Scaling::none);
    const double err_inv = bins_error<cplx>(z, out, bins, +1);
    ASSERT_LT(err_inv, tolerance(n)) << "inverse n = " << n;
    inv.record(err_inv, n);
  }
  std::printf("complex n<=1024: max err/(eps log2 n) forward %.3f (n=%zu), inverse %.3f (n=%zu)\n",
              fwd.ratio, fwd.n, inv.ratio, inv.n);
}

// Full spectra against the full reference (all n bins, the Hermitian-halved complex reference)
// at a few lengths above 256, including primes (Rader) and odd composites.
TEST(PlanAccuracyTest, FullSpectraMatchReferenceAtSelectedLengths) {
  for (std::size_t n : {257UL, 509UL, 720UL, 1000UL, 1021UL, 1024UL}) {
    const auto z = complex_noise(n, 3 * n);
    std::vector<cplx> out(n);
    ComplexPlan(n).forward(z, out, Scaling::none);
    const auto ref = test::reference_dft<cplx>(z, -1);
    EXPECT_LT(static_cast<double>(test::relative_l2<cplx>(out, ref)), tolerance(n)) << n;
  }
}

// Powers of two 2^11..2^16: the full reference would cost up to 4e9 operations, so the
// reference is evaluated on 48 bins only (DC, Nyquist, 46 spread by a fixed stride), O(48 n).
// Each bin is an independent sum, so a subset checks the same error per bin.
TEST(PlanAccuracyTest, LargePowersOfTwoMatchReferenceOnSampledBins) {
  for (std::size_t p = 11; p <= 16; ++p) {
    const std::size_t n = std::size_t{1} << p;
    const auto x = test::uniform_noise(n, 77 + p);
    std::vector<std::size_t> bins{0, n / 2};
    for (std::size_t i = 1; i <= 46; ++i) bins.push_back((i * 7919) % (n / 2));
    std::vector<cplx> out(n / 2 + 1);
    cached_real_plan(n)->forward(x, out);
    EXPECT_LT(bins_error<double>(x, out, bins, -1), tolerance(n)) << n;

    const auto z = complex_noise(n, 5 + p);
    std::vector<cplx> zout(n);
    cached_complex_plan(n)->forward(z, zout);
    EXPECT_LT(bins_error<cplx>(z, zout, bins, -1), tolerance(n)) << n;
  }
}

TEST(PlanAccuracyTest, RoundTripRecoversInputForAllScalings) {
  for (std::size_t n : {1UL, 2UL, 3UL, 17UL, 100UL, 1024UL, 4097UL}) {
    const auto x = test::uniform_noise(n, n);
    const RealPlan plan(n);
    std::vector<cplx> spec(plan.spectrum_size());
    std::vector<double> back(n);
    for (Scaling s : {Scaling::backward, Scaling::ortho}) {
      plan.forward(x, spec, s);
      plan.inverse(spec, back, s);
      double err = 0.0;
      for (std::size_t i = 0; i < n; ++i) err = std::max(err, std::abs(back[i] - x[i]));
      EXPECT_LT(err, 10 * tolerance(n)) << "n = " << n;
    }
    plan.forward(x, spec, Scaling::none);
    plan.inverse(spec, back, Scaling::none);  // raw both ways: n x
    EXPECT_NEAR(back[0], static_cast<double>(n) * x[0], 1e-12 * static_cast<double>(n));
  }
}

TEST(PlanPropertyTest, ParsevalHoldsForRealAndComplexTransforms) {
  for (std::size_t n : {7UL, 64UL, 1000UL, 65536UL}) {
    const auto x = test::gaussian_noise(n, 3 * n);
    const auto X = rfft(x);
    double time_energy = 0.0, freq_energy = 0.0;
    for (double v : x) time_energy += v * v;
    // Half spectrum: interior bins count twice (their conjugate twins are not stored).
    for (std::size_t k = 0; k < X.size(); ++k) {
      const bool single = k == 0 || (n % 2 == 0 && k == n / 2);
      freq_energy += (single ? 1.0 : 2.0) * std::norm(X[k]);
    }
    EXPECT_NEAR(freq_energy / static_cast<double>(n), time_energy, 1e-12 * time_energy) << n;

    const auto z = complex_noise(n, n);
    std::vector<cplx> Z(n);
    ComplexPlan(n).forward(z, Z, Scaling::ortho);  // unitary: energies equal
    double ez = 0.0, eZ = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      ez += std::norm(z[i]);
      eZ += std::norm(Z[i]);
    }
    EXPECT_NEAR(eZ, ez, 1e-12 * ez) << n;
  }
}

TEST(PlanAnalyticTest, ImpulseDcAndNyquistGiveTheirSpectra) {
  const std::size_t n = 16;
  std::vector<double> impulse(n, 0.0), dc(n, 3.0), nyquist(n);
  impulse[0] = 1.0;
  for (std::size_t i = 0; i < n; ++i) nyquist[i] = (i % 2 == 0) ? 1.0 : -1.0;
  const auto I = rfft(impulse), D = rfft(dc), N = rfft(nyquist);
  for (std::size_t k = 0; k <= n / 2; ++k) {
    EXPECT_NEAR(std::abs(I[k] - cplx(1.0, 0.0)), 0.0, 1e-15) << k;  // flat
    EXPECT_NEAR(std::abs(D[k] - cplx(k == 0 ? 48.0 : 0.0, 0.0)), 0.0, 1e-14) << k;
    EXPECT_NEAR(std::abs(N[k] - cplx(k == n / 2 ? 16.0 : 0.0, 0.0)), 0.0, 1e-14) << k;
  }
  // Zeros give zeros; a shifted impulse gives a pure phase ramp.
  std::vector<double> zeros(n, 0.0), shifted(n, 0.0);
  shifted[3] = 1.0;
  for (const auto& v : rfft(zeros)) EXPECT_EQ(v, cplx(0.0, 0.0));
  const auto S = rfft(shifted);
  for (std::size_t k = 0; k <= n / 2; ++k) {
    const double a = -2.0 * std::numbers::pi * 3.0 * static_cast<double>(k) / 16.0;
    EXPECT_NEAR(std::abs(S[k] - std::polar(1.0, a)), 0.0, 1e-15) << k;
  }
}

TEST(PlanPropertyTest, RealInputGivesHermitianFullSpectrum) {
  for (std::size_t n : {9UL, 10UL, 255UL, 256UL}) {
    const auto x = test::uniform_noise(n, 42 + n);
    std::vector<cplx> z(x.begin(), x.end());
    const auto Z = fft(z);
    const auto X = rfft(x);
    for (std::size_t k = 1; k < n; ++k)
      EXPECT_NEAR(std::abs(Z[k] - std::conj(Z[n - k])), 0.0, 1e-12);
    for (std::size_t k = 0; k < X.size(); ++k) EXPECT_NEAR(std::abs(X[k] - Z[k]), 0.0, 1e-12);
    EXPECT_EQ(X[0].imag(), 0.0);
    if (n % 2 == 0) {
      EXPECT_NEAR(X[n / 2].imag(), 0.0, 1e-13);
    }
  }
}

TEST(PlanTest, ComplexPlanRunsInPlaceAndOutOfPlaceAlike) {
  const std::size_t n = 48;
  auto z = complex_noise(n, 8);
  std::vector<cplx> out(n);
  const ComplexPlan plan(n);
  plan.forward(z, out);
  plan.forward(z, z);  // in place may use other codelets: equal to rounding, not bitwise
  for (std::size_t i = 0; i < n; ++i) EXPECT_NEAR(std::abs(z[i] - out[i]), 0.0, 1e-13);
  plan.inverse(z, z);
  const auto orig = complex_noise(n, 8);
  for (std::size_t i = 0; i < n; ++i) EXPECT_NEAR(std::abs(z[i] - orig[i]), 0.0, 1e-15);
}

TEST(PlanTest, ExecuteOnUnalignedBuffersMatchesAligned) {
  // FFTW_UNALIGNED plans: a buffer offset by one double (8-byte aligned only) is fine.
  const std::size_t n = 64;
  std::vector<double> storage(n + 1);
  const auto x = test::uniform_noise(n, 3);
  std::copy(x.begin(), x.end(), storage.begin() + 1);
  std::vector<cplx> a(n / 2 + 1), b(n / 2 + 2);
  const RealPlan plan(n);
  plan.forward(x, a);
  plan.forward(std::span<const double>(storage).subspan(1), std::span<cplx>(b).subspan(1));
  for (std::size_t k = 0; k <= n / 2; ++k) EXPECT_EQ(a[k], b[k + 1]);
}

TEST(PlanTest, InverseDoesNotModifyItsInput) {
  const std::size_t n = 30;
  const auto X = rfft(test::uniform_noise(n, 4));
  const auto copy = X;
  std::vector<double> out(n);
  RealPlan(n).inverse(X, out);
  EXPECT_EQ(X, copy);
}

TEST(PlanContractTest, BadSizesAndOverlapsThrowNamingTheField) {
  EXPECT_THAT([] { RealPlan p(0); }, ThrowsMessage<std::invalid_argument>(HasSubstr("n = 0")));
  EXPECT_THAT([] { ComplexPlan p(0); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("fft::ComplexPlan: n = 0")));
  const RealPlan plan(8);
  std::vector<double> x(7);
  std::vector<cplx> out(5);
  EXPECT_THAT([&] { plan.forward(x, out); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("in.size() = 7 must be 8")));
  x.resize(8);
  out.resize(4);
  EXPECT_THAT([&] { plan.forward(x, out); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("out.size() = 4 must be 5")));
  std::vector<cplx> buf(8);
  const ComplexPlan cp(4);
  EXPECT_THAT([&] { cp.forward(std::span(buf).first(4), std::span(buf).subspan(2, 4)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("partially overlapping")));
  RealPlan empty(4);
  RealPlan other = std::move(empty);
  out.resize(3);
  std::vector<double> x4(4);
  EXPECT_NO_THROW(other.forward(x4, out));
  EXPECT_THAT([&] { empty.forward(x4, out); },  // NOLINT(bugprone-use-after-move): the contract
              ThrowsMessage<std::invalid_argument>(HasSubstr("moved-from")));
  EXPECT_THAT([] { (void)irfft(std::vector<cplx>(3), 8); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("spectrum.size() = 3 must be 5")));
  EXPECT_THAT([] { (void)rfft_frequencies(8, -1.0); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("sample_rate = -1")));
}

TEST(PlanCacheTest, SameKeyReturnsTheSameSharedPlan) {
  clear_plan_cache();
  const auto a = cached_real_plan(100);
  const auto b = cached_real_plan(100);
  const auto c = cached_real_plan(101);
  const auto d = cached_complex_plan(100);
  EXPECT_EQ(a.get(), b.get());
  EXPECT_NE(a.get(), c.get());
  EXPECT_EQ(plan_cache_size(), 3U);
  clear_plan_cache();
  EXPECT_EQ(plan_cache_size(), 0U);
  std::vector<double> x(100, 1.0);
  std::vector<cplx> out(51);
  a->forward(x, out);  // still valid after the cache dropped it
  EXPECT_NEAR(out[0].real(), 100.0, 1e-12);
  EXPECT_THROW((void)cached_real_plan(0), std::invalid_argument);
}

TEST(PlanWisdomTest, MeasuredPlanWisdomRoundTripsAsText) {
  forget_wisdom();
  const RealPlan measured(96, Rigor::measure);
  const std::string wisdom = export_wisdom();
  EXPECT_THAT(wisdom, HasSubstr("fftw_wisdom"));
  EXPECT_GT(wisdom.size(), 40U);
  forget_wisdom();
  EXPECT_TRUE(import_wisdom(wisdom));
  EXPECT_FALSE(import_wisdom("this is not wisdom"));
  // A measured plan computes the same transform.
  const auto x = test::uniform_noise(96, 1);
  std::vector<cplx> a(49), b(49);
  measured.forward(x, a);
  RealPlan(96).forward(x, b);
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(std::abs(a[k] - b[k]), 0.0, 1e-13);
}

// Estimate plans replayed from wisdom are the plans FFTW would estimate afresh, so their results
// have the same bits (the CLI's wisdom cache relies on it); non-powers of two, where FFTW_ESTIMATE
// has the most algorithms to choose from.
TEST(PlanWisdomTest, EstimatePlansFromWisdomGiveTheSameBits) {
  for (const std::size_t n : {10000U, 12345U, 65537U, 100000U}) {
    const auto x = test::uniform_noise(n, 7);
    std::vector<cplx> z(n), fresh(n / 2 + 1), fresh_c(n), again(n / 2 + 1), again_c(n);
    for (std::size_t i = 0; i < n; ++i) z[i] = {x[i], x[n - 1 - i]};
    forget_wisdom();
    RealPlan(n).forward(x, fresh);
    ComplexPlan(n).forward(z, fresh_c);
    const std::string wisdom = export_wisdom();
    forget_wisdom();
    ASSERT_TRUE(import_wisdom(wisdom));
    RealPlan(n).forward(x, again);
    ComplexPlan(n).forward(z, again_c);
    EXPECT_EQ(export_wisdom().size(), wisdom.size()) << n << ": nothing planned anew";
    for (std::size_t k = 0; k < fresh.size(); ++k) {
      ASSERT_EQ(fresh[k], again[k]) << "n " << n << " bin " << k;
    }
    for (std::size_t k = 0; k < n; ++k)
      ASSERT_EQ(fresh_c[k], again_c[k]) << "n " << n << " bin " << k;
  }
}

// A source set once the process has planned is never consulted (FFTW has its wisdom by then):
// only checkable in a process that has planned nothing yet (ctest runs each test alone).
TEST(PlanWisdomTest, ASourceSetAfterTheFirstPlanIsNeverConsulted) {
  const PlannerCounts before = planner_counts();
  if (before.estimate + before.measure != 0) GTEST_SKIP() << "this process has planned already";
  // Wisdom for n = 777, learnt here and then forgotten; the source hands it back.
  { const RealPlan learn(777); }
  const std::string wisdom = export_wisdom();
  forget_wisdom();
  int calls = 0;
  set_wisdom_source([&] {
    ++calls;
    return wisdom;
  });
  EXPECT_EQ(calls, 0) << "setting a source plans nothing";
  const RealPlan a(777), b(778);
  EXPECT_EQ(calls, 0) << "the process had planned before the source was set: never consulted";
  EXPECT_GE(planner_counts().estimate, before.estimate + 3);
  EXPECT_EQ(planner_counts().measure, 0U);
}

TEST(PlanWisdomTest, AFreshProcessImportsItsSourceBeforePlanning) {
  if (planner_counts().estimate + planner_counts().measure != 0) GTEST_SKIP() << "planned already";
  int calls = 0;
  set_wisdom_source([&] {
    ++calls;
    return std::string("(fftw-3.3.10 fftw_wisdom this is not wisdom)");
  });
  const RealPlan a(1000), b(1001);  // damaged wisdom: ignored, plans are made afresh
  EXPECT_EQ(calls, 1);
  std::vector<cplx> out(501);
  const auto x = test::uniform_noise(1000, 3);
  a.forward(x, out);
  std::vector<cplx> ref(501);
  RealPlan(1000).forward(x, ref);
  for (std::size_t k = 0; k < out.size(); ++k) ASSERT_EQ(out[k], ref[k]);
  EXPECT_EQ(planner_counts().estimate, 3U);
}

TEST(PlanThreadTest, ConcurrentExecutionOfOnePlanGivesIdenticalResults) {
  const std::size_t n = 4096;
  const auto plan = cached_real_plan(n);
  const auto x = test::gaussian_noise(n, 2024);
  std::vector<cplx> expected(plan->spectrum_size());
  plan->forward(x, expected);
  constexpr int kThreads = 4;
  std::vector<std::vector<cplx>> results(kThreads, std::vector<cplx>(plan->spectrum_size()));
  std::vector<int> mismatches(kThreads, 0);
  std::vector<std::thread> pool;
  for (int t = 0; t < kThreads; ++t)
    pool.emplace_back([&, t] {
      auto& out = results[static_cast<std::size_t>(t)];
      for (int rep = 0; rep < 50; ++rep) {
        plan->forward(x, out);
        if (out != expected) ++mismatches[static_cast<std::size_t>(t)];
        // Planning other sizes concurrently exercises the planner mutex.
        (void)cached_complex_plan(static_cast<std::size_t>(16 + t * 50 + rep));
      }
    });
  for (auto& th : pool) th.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(mismatches[static_cast<std::size_t>(t)], 0);
}

}  // namespace
}  // namespace sift::fft
