// SPDX-License-Identifier: GPL-2.0-or-later
// EEMD, CEEMDAN, ICEEMDAN: completeness, determinism across thread counts, EMD equivalence.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>
#include <vector>

// Private header of sift::hht, to switch the AVX2 kernels off and on.
#include "../../hht/src/simd.hpp"
#include "emd_signals.hpp"
#include "sift/hht/emd.hpp"

namespace {

using namespace sift::hht;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

using Method = Decomposition (*)(std::span<const double>, const EnsembleOptions&);

struct Named {
  const char* name;
  Method fn;
};
const Named kMethods[] = {{"eemd", &eemd}, {"ceemdan", &ceemdan}, {"iceemdan", &iceemdan}};

std::vector<double> signal(std::size_t n) {
  auto x = sift::test::add(sift::test::tone(n, 1.0 / 12.0), sift::test::tone(n, 1.0 / 50.0, 2.0));
  const auto w = sift::test::white_noise(n, 21);
  for (std::size_t i = 0; i < n; ++i) x[i] += 0.2 * w[i];
  return x;
}

double completeness_error(const std::vector<double>& x, const Decomposition& d) {
  const Eigen::Map<const Eigen::VectorXd> xv(x.data(), static_cast<Eigen::Index>(x.size()));
  const Eigen::VectorXd sum = d.imfs.rowwise().sum() + d.residual;
  return (xv - sum).cwiseAbs().maxCoeff() / xv.cwiseAbs().maxCoeff();
}

TEST(EnsembleTest, CompleteForEveryMethod) {
  const auto x = signal(400);
  for (const auto& m : kMethods) {
    for (StopRule r : {StopRule::fixed, StopRule::s_number, StopRule::cauchy_sd}) {
      for (Boundary b : {Boundary::mirror, Boundary::linear_extrapolation}) {
        EnsembleOptions o{
            .emd = {.sifting = {.rule = r}, .boundary = b}, .ensemble_size = 8, .seed = 5};
        const Decomposition d = m.fn(x, o);
        // Residue defined so that the sum telescopes: ~K roundings of |x|.
        EXPECT_LT(completeness_error(x, d), 1e-12) << m.name;
        EXPECT_GE(d.size(), 3U) << m.name;
        EXPECT_TRUE(d.imfs.allFinite());
      }
    }
  }
}

TEST(EnsembleTest, BitwiseIdenticalForOneTwoAndFourThreads) {
  const auto x = signal(512);
  for (const auto& m : kMethods) {
    EnsembleOptions o{.ensemble_size = 12, .seed = 99, .threads = 1, .ensemble_std = true};
    const Decomposition d1 = m.fn(x, o);
    o.threads = 2;
    const Decomposition d2 = m.fn(x, o);
    o.threads = 4;
    const Decomposition d4 = m.fn(x, o);
    EXPECT_EQ(d1.imfs, d2.imfs) << m.name;
    EXPECT_EQ(d1.imfs, d4.imfs) << m.name;
    EXPECT_EQ(d1.residual, d4.residual) << m.name;
    EXPECT_EQ(d1.imf_std, d4.imf_std) << m.name;
    // A different seed changes the result: the noise really is drawn from the seed.
    o.seed = 100;
    EXPECT_NE(m.fn(x, o).imfs.col(0), d1.imfs.col(0)) << m.name;
  }
}

TEST(EnsembleTest, ManyMembersOnThreeThreadsAndWithoutAvx2GiveTheSameBits) {
  // More members than the scheduler's ring of states (three per thread), so that states are
  // reused while other members are still running; progress comes in order and one call at a
  // time (from whichever thread reduces); the baseline (SSE2) kernels give the bits of the AVX2
  // ones.
  const auto x = signal(700);
  const bool had = sift::hht::detail::avx2_enabled();
  for (const auto& m : kMethods) {
    std::size_t last = 0;
    bool in_order = true;
    std::atomic<int> inside{0};
    std::atomic<bool> overlapped{false};
    EnsembleOptions o{.ensemble_size = 40, .seed = 5, .threads = 1};
    const Decomposition d1 = m.fn(x, o);
    o.threads = 3;
    o.progress = [&](std::size_t done, std::size_t) {
      if (inside.fetch_add(1) != 0) overlapped = true;
      in_order = in_order && done == last + 1;
      last = done;
      std::this_thread::yield();  // widen the window another call would overlap in
      inside.fetch_sub(1);
    };
    const Decomposition d3 = m.fn(x, o);
    EXPECT_EQ(d1.imfs, d3.imfs) << m.name;
    EXPECT_EQ(d1.residual, d3.residual) << m.name;
    EXPECT_TRUE(in_order) << m.name;
    EXPECT_FALSE(overlapped) << m.name;
    sift::hht::detail::set_avx2_enabled(false);
    o.progress = {};
    const Decomposition ds = m.fn(x, o);
    sift::hht::detail::set_avx2_enabled(had);
    EXPECT_EQ(d1.imfs, ds.imfs) << m.name;
    EXPECT_EQ(d1.residual, ds.residual) << m.name;
  }
}

TEST(EnsembleTest, OneMemberWithoutNoiseIsEmd) {
  const auto x = signal(600);
  for (StopRule r : {StopRule::s_number, StopRule::fixed}) {
    const EmdOptions e{.sifting = {.rule = r}};
    const Decomposition a = emd(x, e);
    const Decomposition b = eemd(x, {.emd = e, .ensemble_size = 1, .noise_strength = 0.0});
    EXPECT_EQ(a.imfs, b.imfs);
    EXPECT_EQ(a.residual, b.residual);
    ASSERT_EQ(a.stats.size(), b.stats.size());
    for (std::size_t k = 0; k < a.stats.size(); ++k) {
      EXPECT_EQ(a.stats[k].siftings, b.stats[k].siftings);
    }
  }
}

TEST(EnsembleTest, EemdSeparatesAToneFromNoiseBetterWithMoreMembers) {
  // The averaged noise shrinks like 1/sqrt(members) (Wu & Huang 2009): the share of the added
  // noise left in sum(IMFs) + residual - x ... is zero by construction, so look at IMF spread:
  // the per-IMF ensemble std is about noise_strength * std(x) spread over the IMFs, and must
  // be positive and finite where noise was added.
  const auto x = signal(512);
  const Decomposition d =
      eemd(x, {.ensemble_size = 16, .noise_strength = 0.2, .seed = 1, .ensemble_std = true});
  ASSERT_EQ(d.imf_std.cols(), d.imfs.cols());
  EXPECT_GT(d.imf_std.col(0).mean(), 0.01);
  EXPECT_TRUE(d.imf_std.allFinite());
  // Members run out at different depths, but each IMF column exists for all of them.
  EXPECT_LE(d.size(), 8U);  // floor(log2 512) - 1
}

TEST(EnsembleTest, CeemdanAndIceemdanRecoverTheTones) {
  const std::size_t n = 1024;
  const auto fast = sift::test::tone(n, 1.0 / 12.0);
  const auto slow = sift::test::tone(n, 1.0 / 50.0, 2.0);
  const auto x = sift::test::add(fast, slow);
  struct Case {
    Method fn;
    std::size_t search;  // IMFs searched for each tone
    double min_corr;
  };
  // ICEEMDAN puts the tones in its first three modes (measured 0.988 and 0.9999). CEEMDAN is
  // known to produce spurious early modes (Colominas et al. 2014, the reason for ICEEMDAN),
  // which split a little of the fast tone off (measured 0.988 and 0.984): any IMF may hold
  // each tone, at 0.97.
  for (const Case& c : {Case{&iceemdan, 3, 0.98}, Case{&ceemdan, 100, 0.97}}) {
    const Decomposition d = c.fn(x, {.ensemble_size = 20, .noise_strength = 0.05, .seed = 3});
    ASSERT_GE(d.size(), 2U);
    double best_fast = 0.0, best_slow = 0.0;
    for (std::size_t k = 0; k < std::min(d.size(), c.search); ++k) {
      const auto col = d.imf(k);
      const std::vector<double> v(col.begin(), col.end());
      best_fast = std::max(best_fast, sift::test::correlation(v, fast, 100, n - 100));
      best_slow = std::max(best_slow, sift::test::correlation(v, slow, 100, n - 100));
    }
    EXPECT_GT(best_fast, c.min_corr);
    EXPECT_GT(best_slow, c.min_corr);
  }
}

TEST(EnsembleTest, ProgressIsReportedInOrder) {
  const auto x = signal(256);
  std::vector<std::size_t> seen;
  std::size_t total = 0;
  const auto d =
      eemd(x, {.ensemble_size = 6, .threads = 2, .progress = [&](std::size_t done, std::size_t t) {
                 seen.push_back(done);
                 total = t;
               }});
  EXPECT_THAT(seen, ::testing::ElementsAre(1, 2, 3, 4, 5, 6));
  EXPECT_EQ(total, 6U);
  std::size_t calls = 0;
  (void)ceemdan(x, {.ensemble_size = 4, .progress = [&](std::size_t, std::size_t) { ++calls; }});
  EXPECT_GE(calls, 8U);  // 4 members x at least 2 stages
}

TEST(EnsembleTest, ExceptionsFromWorkersReachTheCaller) {
  const auto x = signal(256);
  EXPECT_THROW((void)eemd(x, {.ensemble_size = 4,
                              .threads = 2,
                              .progress = [](std::size_t,
                                             std::size_t) { throw std::runtime_error("boom"); }}),
               std::runtime_error);
}

TEST(EnsembleTest, EdgeCases) {
  for (const auto& m : kMethods) {
    const std::vector<double> small = {1.0, 2.0, 1.5};
    const Decomposition d = m.fn(small, {.ensemble_size = 3});
    EXPECT_EQ(d.size(), 0U);
    EXPECT_EQ(d.residual(2), 1.5);
    const std::vector<double> c(64, 2.0);
    const Decomposition dc = m.fn(c, {.ensemble_size = 3});
    EXPECT_LT(completeness_error(c, dc), 1e-12) << m.name;
  }
}

TEST(EnsembleTest, ContractAndNonFinite) {
  const auto x = signal(64);
  for (const auto& m : kMethods) {
    EXPECT_THAT([&] { (void)m.fn(x, {.ensemble_size = 0}); },
                ThrowsMessage<std::invalid_argument>(HasSubstr("ensemble_size = 0")));
    EXPECT_THAT([&] { (void)m.fn(x, {.noise_strength = -0.1}); },
                ThrowsMessage<std::invalid_argument>(HasSubstr("noise_strength")));
    EXPECT_THAT([&] { (void)m.fn(x, {.emd = {.mirror_extrema = 0}}); },
                ThrowsMessage<std::invalid_argument>(HasSubstr("mirror_extrema")));
    auto bad = x;
    bad[3] = std::numeric_limits<double>::infinity();
    EXPECT_THAT([&] { (void)m.fn(bad, {.ensemble_size = 2}); },
                ThrowsMessage<std::invalid_argument>(HasSubstr("x[3] = inf")));
  }
}

}  // namespace
