// SPDX-License-Identifier: GPL-2.0-or-later
// The fused sifting kernel against straightforward reference code: the bit-mask extrema
// search against the scalar scan, fed in arbitrary pieces; one fused sifting pass (envelopes
// segment by segment in blocks, mean subtracted, extrema of the result found in the same pass)
// against evaluating each envelope sample by sample with PiecewiseCubic::operator() (binary
// search) and scanning the result afterwards; the AVX2 clones against the SSE2/scalar ones;
// and the O(K n) diagnostics against the Gram matrix.
//
// Tolerances: extrema positions and values are copied samples, so they must be equal. The
// envelopes and the mean are the same IEEE operations in the same order on every path (x - t_j,
// Horner from the highest coefficient, 0.5 (u + l), h - mean), so on x86-64 without FMA they
// are bitwise equal; where a compiler may contract a * b + c into an FMA in one path and not in
// the other, they agree to a few ulps of the envelope's size, hence 1e-13 relative there.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

// Private headers of sift::hht: the kernels under test are internal.
#include "../../hht/src/common.hpp"
#include "../../hht/src/extrema.hpp"
#include "../../hht/src/sift.hpp"
#include "../../hht/src/simd.hpp"
#include "emd_signals.hpp"
#include "sift/hht/emd.hpp"
#include "sift/hht/presets.hpp"

namespace {

namespace d = sift::hht::detail;
using sift::hht::Boundary;
using sift::hht::EmdOptions;
using sift::hht::Spline;

#if defined(__x86_64__) && !defined(__FMA__)
constexpr bool kExactArithmetic = true;
#else
constexpr bool kExactArithmetic = false;
#endif

struct Found {
  d::ExtremaCounts c;
  std::vector<double> max_t, max_v, min_t, min_v;
};

Found reference_extrema(const std::vector<double>& x) {
  const std::size_t cap = x.size() / 2 + 2;
  Found f{{},
          std::vector<double>(cap),
          std::vector<double>(cap),
          std::vector<double>(cap),
          std::vector<double>(cap)};
  const d::ExtremaOut out{f.max_t.data(), f.max_v.data(), f.min_t.data(), f.min_v.data()};
  f.c = d::find_extrema_general(x.data(), x.size(), &out);
  return f;
}

void expect_same(const Found& ref, const d::ExtremaCounts& c, const double* max_t,
                 const double* max_v, const double* min_t, const double* min_v, const char* what) {
  ASSERT_EQ(c.maxima, ref.c.maxima) << what;
  ASSERT_EQ(c.minima, ref.c.minima) << what;
  ASSERT_EQ(c.zero_crossings, ref.c.zero_crossings) << what;
  for (std::size_t k = 0; k < c.maxima; ++k) {
    ASSERT_EQ(max_t[k], ref.max_t[k]) << what << " max " << k;
    ASSERT_EQ(max_v[k], ref.max_v[k]) << what << " max " << k;
  }
  for (std::size_t k = 0; k < c.minima; ++k) {
    ASSERT_EQ(min_t[k], ref.min_t[k]) << what << " min " << k;
    ASSERT_EQ(min_v[k], ref.min_v[k]) << what << " min " << k;
  }
}

// Signals that exercise every branch: noise (an extremum every 1.5 samples), smooth tones,
// rounded noise (plateaus and exact zeros), a square-ish wave, and +-1 alternation.
std::vector<double> kernel_signal(std::size_t n, int kind, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::normal_distribution<double> nd;
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i);
    switch (kind) {
      case 0:
        x[i] = nd(g);
        break;
      case 1:
        x[i] = std::sin(0.21 * t) + 0.4 * std::sin(0.013 * t) + 0.001 * t;
        break;
      case 2:
        x[i] = std::round(2.0 * nd(g));
        break;
      case 3:
        x[i] = (i % 9 < 4 ? 1.0 : -0.5) + 1e-3 * t;
        break;
      default:
        x[i] = i % 2 == 0 ? 1.0 : -1.0;
        break;
    }
  }
  return x;
}

const std::size_t kLengths[] = {0,   1,   2,   3,   4,   5,   63,   64,   65,   66,  127,
                                128, 129, 200, 511, 512, 513, 1023, 1025, 1537, 4099};

TEST(SiftKernelTest, BitMaskExtremaEqualTheScalarScanInAnyPieces) {
  std::mt19937_64 cut(7);
  for (std::size_t n : kLengths) {
    for (int kind = 0; kind < 5; ++kind) {
      const auto x = kernel_signal(n, kind, 100 + n);
      const Found ref = reference_extrema(x);
      // Whole, through the public entry point of the detail layer.
      Found got{{}, ref.max_t, ref.max_v, ref.min_t, ref.min_v};
      const d::ExtremaOut out{got.max_t.data(), got.max_v.data(), got.min_t.data(),
                              got.min_v.data()};
      got.c = d::find_extrema(x.data(), n, out);
      expect_same(ref, got.c, got.max_t.data(), got.max_v.data(), got.min_t.data(),
                  got.min_v.data(), "whole");
      EXPECT_EQ(d::count_extrema(x.data(), n).extrema(), ref.c.extrema());
      // Fed in random pieces, as the fused pass does.
      d::ExtremaScanner s(n, &out);
      std::size_t avail = 0;
      while (avail < n) {
        avail = std::min<std::size_t>(n, avail + 1 + cut() % 300);
        s.feed(x.data(), avail);
      }
      const d::ExtremaCounts c = s.finish(x.data());
      expect_same(ref, c, got.max_t.data(), got.max_v.data(), got.min_t.data(), got.min_v.data(),
                  "pieces");
    }
  }
}

// One sifting the plain way: each envelope evaluated at every sample by binary search.
std::vector<double> reference_sifting(const std::vector<double>& h, const d::Workspace& ws) {
  std::vector<double> out(h.size());
  for (std::size_t i = 0; i < h.size(); ++i) {
    const double x = static_cast<double>(i);
    out[i] = h[i] - 0.5 * (ws.upper_env(x) + ws.lower_env(x));
  }
  return out;
}

TEST(SiftKernelTest, FusedPassEqualsSampleBySampleEnvelopes) {
  int checked = 0;
  for (std::size_t n : kLengths) {
    if (n < 8) continue;
    for (int kind = 0; kind < 4; ++kind) {
      for (Spline sp : {Spline::not_a_knot, Spline::natural, Spline::pchip, Spline::akima}) {
        for (Boundary b : {Boundary::mirror, Boundary::linear_extrapolation, Boundary::none,
                           Boundary::antisymmetric}) {
          for (bool parabolic : {false, true}) {
            const EmdOptions o{.spline = sp, .boundary = b, .parabolic_extrema = parabolic};
            auto h = kernel_signal(n, kind, 5 + n);
            d::Workspace ws(n, o);
            d::ExtremaCounts c = d::scan_into(h.data(), ws);
            // Three siftings in a row, each checked against the reference.
            for (int step = 0; step < 3 && c.siftable(); ++step) {
              std::vector<double> out(n);
              const d::ExtremaCounts next = d::sift_once(h.data(), out.data(), ws, c, o);
              const auto ref = reference_sifting(h, ws);
              double scale = 0.0;
              for (double v : h) scale = std::max(scale, std::abs(v));
              for (std::size_t i = 0; i < n; ++i) {
                if (kExactArithmetic) {
                  ASSERT_EQ(out[i], ref[i]) << n << " " << kind << " sample " << i;
                } else {
                  ASSERT_NEAR(out[i], ref[i], 1e-13 * (1.0 + scale)) << n << " sample " << i;
                }
              }
              // The extrema found inside the pass are those of the result.
              const Found fr = reference_extrema(out);
              const d::KnotBuffer& up = ws.upper[ws.cur ^ 1U];
              const d::KnotBuffer& lo = ws.lower[ws.cur ^ 1U];
              expect_same(fr, next, up.t.data() + up.front, up.v.data() + up.front,
                          lo.t.data() + lo.front, lo.v.data() + lo.front, "fused");
              ws.cur ^= 1U;
              h = out;
              c = next;
              ++checked;
            }
          }
        }
      }
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(SiftKernelTest, Avx512Avx2AndBaselineKernelsGiveTheSameBits) {
  // Each path the CPU has against the SSE2 baseline: AVX2 alone, then AVX2 with the AVX-512
  // envelope clone (on a CPU without them the switches stay off and the paths coincide).
  const bool had2 = d::avx2_enabled();
  const bool had512 = d::set_avx512_enabled(true);
  for (std::size_t n : {100U, 1000U, 5000U}) {
    for (int kind = 0; kind < 4; ++kind) {
      const auto x = kernel_signal(n, kind, 11);
      // The four stop rules under Sift's convention, then the presets whose passes differ
      // (numpy-order sums, libeemd's spline passes).
      std::vector<EmdOptions> opts;
      for (auto rule : {sift::hht::StopRule::fixed, sift::hht::StopRule::s_number,
                        sift::hht::StopRule::cauchy_sd, sift::hht::StopRule::rilling}) {
        opts.push_back(EmdOptions{.sifting = {.rule = rule}});
      }
      for (const char* name : {"pyemd", "libeemd", "emd", "matlab"}) {
        opts.push_back(sift::hht::preset(name));
      }
      for (const EmdOptions& o : opts) {
        d::set_avx2_enabled(false);
        const auto a = sift::hht::emd(x, o);
        for (bool wide : {false, true}) {
          d::set_avx2_enabled(true);
          d::set_avx512_enabled(wide);
          const auto b = sift::hht::emd(x, o);
          EXPECT_EQ(a.imfs, b.imfs) << "avx512 " << wide;
          EXPECT_EQ(a.residual, b.residual);
          ASSERT_EQ(a.stats.size(), b.stats.size());
          for (std::size_t k = 0; k < a.stats.size(); ++k) {
            EXPECT_EQ(a.stats[k].siftings, b.stats[k].siftings);
            EXPECT_EQ(a.stats[k].maxima, b.stats[k].maxima);
            EXPECT_EQ(a.stats[k].zero_crossings, b.stats[k].zero_crossings);
          }
        }
      }
    }
  }
  d::set_avx2_enabled(had2);
  d::set_avx512_enabled(had512);
}

TEST(SiftKernelTest, DiagnosticsMatchTheGramMatrix) {
  for (std::size_t n : {300U, 2048U, 5001U}) {
    const auto x = kernel_signal(n, 0, 3);
    const auto dec = sift::hht::emd(x);
    const auto k = dec.imfs.cols();
    Eigen::MatrixXd all(static_cast<Eigen::Index>(n), k + 1);
    all.leftCols(k) = dec.imfs;
    all.col(k) = dec.residual;
    const Eigen::MatrixXd gram = all.transpose() * all;
    const double ex = Eigen::Map<const Eigen::VectorXd>(x.data(), all.rows()).squaredNorm();
    // Absolute error bound of the O(K n) form: about 2 (K + 2) eps.
    EXPECT_NEAR(dec.orthogonality_index, (gram.sum() - gram.trace()) / ex, 1e-13);
    for (Eigen::Index j = 0; j < k; ++j) {
      EXPECT_NEAR(dec.stats[static_cast<std::size_t>(j)].energy_share, gram(j, j) / gram.trace(),
                  1e-14);
    }
  }
}

}  // namespace
