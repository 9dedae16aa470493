// SPDX-License-Identifier: GPL-2.0-or-later
// The cubic spline solve (two-sided elimination of the tridiagonal system for M_j / 6) against
// a dense reference: the full m x m system for the second derivatives M_j, end conditions as
// rows of their own, solved by Gaussian elimination with partial pivoting in long double, and
// the segment coefficients formed from it in long double. Every knot count from the smallest
// systems (natural: 3 knots, one unknown; not-a-knot: 4 knots, two unknowns) up to 40, so that
// the middle row, the ends of both elimination chains and their leftovers all occur; uneven
// spacing up to ratios of 1e3 between neighbours; knots at both ends of a sample grid.
//
// Tolerances: the system is strictly diagonally dominant, so the solve is well conditioned;
// the coefficients agree with the long double reference to a few ulps of the largest
// coefficient of their kind (1e-12 relative covers spacing ratios of 1e3 with a wide margin).
// build_pair must give the bits of two build() calls, and the AVX2 passes those of the
// baseline ones (the same IEEE operations on every path).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

// Private headers of sift::hht: the solver under test is internal.
#include "../../hht/src/simd.hpp"
#include "../../hht/src/spline.hpp"

namespace {

namespace d = sift::hht::detail;
using sift::hht::Spline;

struct Coefficients {
  std::vector<long double> b, c, dd;
};

// Dense reference: M from the full system, then b, c, d per segment.
Coefficients dense_spline(const std::vector<double>& t, const std::vector<double>& v,
                          bool not_a_knot) {
  const std::size_t m = t.size();
  std::vector<long double> h(m - 1), delta(m - 1);
  for (std::size_t j = 0; j + 1 < m; ++j) {
    h[j] = static_cast<long double>(t[j + 1]) - static_cast<long double>(t[j]);
    delta[j] = (static_cast<long double>(v[j + 1]) - static_cast<long double>(v[j])) / h[j];
  }
  std::vector<std::vector<long double>> a(m, std::vector<long double>(m + 1, 0.0L));
  if (not_a_knot) {  // third derivative continuous at t_1 and t_{m-2}
    a[0][0] = -h[1];
    a[0][1] = h[0] + h[1];
    a[0][2] = -h[0];
    a[m - 1][m - 3] = -h[m - 2];
    a[m - 1][m - 2] = h[m - 3] + h[m - 2];
    a[m - 1][m - 1] = -h[m - 3];
  } else {
    a[0][0] = 1.0L;
    a[m - 1][m - 1] = 1.0L;
  }
  for (std::size_t j = 1; j + 1 < m; ++j) {
    a[j][j - 1] = h[j - 1];
    a[j][j] = 2.0L * (h[j - 1] + h[j]);
    a[j][j + 1] = h[j];
    a[j][m] = 6.0L * (delta[j] - delta[j - 1]);
  }
  for (std::size_t col = 0; col < m; ++col) {
    std::size_t piv = col;
    for (std::size_t r = col + 1; r < m; ++r) {
      if (std::abs(a[r][col]) > std::abs(a[piv][col])) piv = r;
    }
    std::swap(a[col], a[piv]);
    for (std::size_t r = col + 1; r < m; ++r) {
      const long double f = a[r][col] / a[col][col];
      for (std::size_t k = col; k <= m; ++k) a[r][k] -= f * a[col][k];
    }
  }
  std::vector<long double> mm(m);
  for (std::size_t r = m; r-- > 0;) {
    long double s = a[r][m];
    for (std::size_t k = r + 1; k < m; ++k) s -= a[r][k] * mm[k];
    mm[r] = s / a[r][r];
  }
  Coefficients out;
  for (std::size_t j = 0; j + 1 < m; ++j) {
    out.b.push_back(delta[j] - h[j] * (2.0L * mm[j] + mm[j + 1]) / 6.0L);
    out.c.push_back(mm[j] / 2.0L);
    out.dd.push_back((mm[j + 1] - mm[j]) / (6.0L * h[j]));
  }
  return out;
}

// Knots: m of them, spacing drawn log-uniformly over [1, ratio] and shuffled so that long and
// short intervals meet; start at `origin`.
void random_knots(std::size_t m, double ratio, double origin, std::mt19937_64& rng,
                  std::vector<double>& t, std::vector<double>& v) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  t.assign(m, origin);
  v.assign(m, 0.0);
  for (std::size_t i = 1; i < m; ++i) t[i] = t[i - 1] + std::pow(ratio, u(rng));
  for (std::size_t i = 0; i < m; ++i) v[i] = g(rng);
}

double max_abs(const std::vector<long double>& x) {
  long double s = 0.0L;
  for (long double e : x) s = std::max(s, std::abs(e));
  return static_cast<double>(s);
}

void expect_matches_dense(const d::PiecewiseCubic& p, const std::vector<double>& t,
                          const std::vector<double>& v, bool not_a_knot, const char* what) {
  const std::size_t m = t.size();
  const Coefficients ref = dense_spline(t, v, not_a_knot);
  ASSERT_EQ(p.segments(), m - 1);
  const double sb = max_abs(ref.b), sc = max_abs(ref.c), sd = max_abs(ref.dd);
  for (std::size_t j = 0; j + 1 < m; ++j) {
    EXPECT_NEAR(p.b()[j], static_cast<double>(ref.b[j]), 1e-12 * sb)
        << what << " m=" << m << " j=" << j;
    EXPECT_NEAR(p.c()[j], static_cast<double>(ref.c[j]), 1e-12 * sc)
        << what << " m=" << m << " j=" << j;
    EXPECT_NEAR(p.d()[j], static_cast<double>(ref.dd[j]), 1e-12 * sd)
        << what << " m=" << m << " j=" << j;
  }
}

TEST(SplineSolveTest, MatchesADenseSolveForEveryKnotCount) {
  std::mt19937_64 rng(2024);
  std::vector<double> t, v;
  for (bool nak : {false, true}) {
    const Spline kind = nak ? Spline::not_a_knot : Spline::natural;
    for (std::size_t m = nak ? 4 : 3; m <= 40; ++m) {
      for (double ratio : {1.0, 3.0, 1e3}) {
        random_knots(m, ratio, -2.5, rng, t, v);
        d::PiecewiseCubic p(m);
        p.build(kind, t.data(), v.data(), m);
        expect_matches_dense(p, t, v, nak, nak ? "not-a-knot" : "natural");
        // Interpolates every knot, the first and the last included.
        for (std::size_t i = 0; i < m; ++i) EXPECT_NEAR(p(t[i]), v[i], 1e-12) << m << " " << i;
      }
    }
  }
}

TEST(SplineSolveTest, TinySystemsByHand) {
  // Natural, 3 knots at 0, 1, 2 through 0, 1, 0: one unknown, 2 (1 + 1) M_1 = 6 (-1 - 1),
  // M_1 = -3: c_0 = 0, d_0 = -1/2, b_0 = 1 - (-3) / 6 = 3/2.
  const std::vector<double> t3 = {0.0, 1.0, 2.0}, v3 = {0.0, 1.0, 0.0};
  d::PiecewiseCubic p(3);
  p.build(Spline::natural, t3.data(), v3.data(), 3);
  EXPECT_DOUBLE_EQ(p.b()[0], 1.5);
  EXPECT_DOUBLE_EQ(p.c()[0], 0.0);
  EXPECT_DOUBLE_EQ(p.d()[0], -0.5);
  EXPECT_DOUBLE_EQ(p.b()[1], 0.0);
  EXPECT_DOUBLE_EQ(p.c()[1], -1.5);
  EXPECT_DOUBLE_EQ(p.d()[1], 0.5);
  // Not-a-knot on 4 and 5 knots is the cubic through them, whatever the spacing: knots at both
  // ends of a 0 .. 9 sample grid and in between.
  const auto cubic = [](double x) { return 0.25 * x * x * x - 1.5 * x * x + 2.0 * x - 0.75; };
  for (const std::vector<double>& t :
       {std::vector<double>{0.0, 1.0, 5.0, 9.0}, std::vector<double>{0.0, 0.5, 4.0, 8.5, 9.0},
        std::vector<double>{-3.0, 0.0, 9.0, 12.0}, std::vector<double>{0.0, 2.0, 3.0, 7.0, 9.0}}) {
    std::vector<double> v;
    for (double x : t) v.push_back(cubic(x));
    d::PiecewiseCubic q(t.size());
    q.build(Spline::not_a_knot, t.data(), v.data(), t.size());
    for (std::size_t j = 0; j + 1 < t.size(); ++j) {
      const double x = t[j];  // Taylor coefficients of the cubic at t_j
      EXPECT_NEAR(q.b()[j], 0.75 * x * x - 3.0 * x + 2.0, 1e-12) << t.size() << " " << j;
      EXPECT_NEAR(q.c()[j], 0.75 * x - 1.5, 1e-12) << t.size() << " " << j;
      EXPECT_NEAR(q.d()[j], 0.25, 1e-12) << t.size() << " " << j;
    }
    for (double x = t.front() - 1.0; x <= t.back() + 1.0; x += 0.25) {
      EXPECT_NEAR(q(x), cubic(x), 1e-11) << t.size() << " " << x;
    }
  }
}

TEST(SplineSolveTest, NotAKnotReproducesCubicsOnManyKnots) {
  std::mt19937_64 rng(7);
  std::vector<double> t, v;
  const auto cubic = [](double x) { return -0.02 * x * x * x + 0.3 * x * x - x + 4.0; };
  for (std::size_t m = 4; m <= 33; ++m) {
    random_knots(m, 8.0, 0.0, rng, t, v);
    const double scale = 1.0 + std::abs(cubic(t.back())) + std::abs(cubic(t.front()));
    for (std::size_t i = 0; i < m; ++i) v[i] = cubic(t[i]);
    d::PiecewiseCubic p(m);
    p.build(Spline::not_a_knot, t.data(), v.data(), m);
    for (std::size_t j = 0; j + 1 < m; ++j) {
      for (double f : {0.0, 0.3, 0.7}) {
        const double x = t[j] + f * (t[j + 1] - t[j]);
        EXPECT_NEAR(p(x), cubic(x), 1e-12 * scale) << m << " " << x;
      }
    }
  }
}

std::vector<double> coeffs(const d::PiecewiseCubic& p) {
  std::vector<double> out;
  for (std::size_t j = 0; j < p.segments(); ++j) {
    out.push_back(p.b()[j]);
    out.push_back(p.c()[j]);
    out.push_back(p.d()[j]);
  }
  return out;
}

// For every pair of knot counts in `sizes`: the pair build gives the bits of two single builds,
// and with the AVX2 passes the bits of the baseline ones.
template <class Single, class Pair>
void check_pair_and_avx2(std::uint64_t seed, const std::vector<std::size_t>& sizes,
                         const Single& single, const Pair& pair) {
  std::mt19937_64 rng(seed);
  std::vector<double> pt, pv, qt, qv;
  const bool had = d::avx2_enabled();
  for (std::size_t pm : sizes) {
    for (std::size_t qm : sizes) {
      random_knots(pm, 4.0, 0.0, rng, pt, pv);
      random_knots(qm, 4.0, 0.5, rng, qt, qv);
      std::vector<double> ref_p, ref_q;
      for (bool avx2 : {false, true}) {
        d::set_avx2_enabled(avx2);
        d::PiecewiseCubic a(pm), b(qm), c, e;
        single(a, pt.data(), pv.data(), pm);
        single(b, qt.data(), qv.data(), qm);
        pair(c, pt.data(), pv.data(), pm, e, qt.data(), qv.data(), qm);
        EXPECT_EQ(coeffs(a), coeffs(c)) << pm << " " << qm;
        EXPECT_EQ(coeffs(b), coeffs(e)) << pm << " " << qm;
        EXPECT_EQ(a.right_closed(), c.right_closed());
        if (!avx2) {
          ref_p = coeffs(a);
          ref_q = coeffs(b);
        } else {
          EXPECT_EQ(ref_p, coeffs(a)) << "AVX2 vs baseline " << pm;
          EXPECT_EQ(ref_q, coeffs(b)) << "AVX2 vs baseline " << qm;
        }
      }
    }
  }
  d::set_avx2_enabled(had);
}

TEST(SplineSolveTest, PairEqualsTwoSingleBuildsAndAvx2EqualsBaseline) {
  for (Spline kind : {Spline::not_a_knot, Spline::natural, Spline::pchip, Spline::akima}) {
    check_pair_and_avx2(
        99, {1, 2, 3, 4, 5, 6, 7, 8, 11, 40, 41, 200},
        [kind](d::PiecewiseCubic& p, const double* t, const double* v, std::size_t m) {
          p.build(kind, t, v, m);
        },
        [kind](d::PiecewiseCubic& p, const double* pt, const double* pv, std::size_t pm,
               d::PiecewiseCubic& q, const double* qt, const double* qv, std::size_t qm) {
          d::PiecewiseCubic::build_pair(kind, p, pt, pv, pm, q, qt, qv, qm);
        });
  }
}

TEST(SplineSolveTest, LibeemdPairEqualsTwoSingleBuildsAndAvx2EqualsBaseline) {
  // libeemd's spline (m >= 4 knots): the interleaved pair and the AVX2 passes keep its bits.
  check_pair_and_avx2(
      5, {4, 5, 6, 7, 8, 11, 40, 41, 200},
      [](d::PiecewiseCubic& p, const double* t, const double* v, std::size_t m) {
        p.build_libeemd(t, v, m);
      },
      &d::PiecewiseCubic::build_libeemd_pair);
}

}  // namespace
