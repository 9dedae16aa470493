// SPDX-License-Identifier: GPL-2.0-or-later
// Interpolants for the envelopes.
//  - Cubic splines (not-a-knot, natural) solve for the second derivatives M_j: interior rows
//    h_{j-1} M_{j-1} + 2 (h_{j-1} + h_j) M_j + h_j M_{j+1} = 6 (delta_j - delta_{j-1}).
//    Not-a-knot (third derivative continuous at t_1 and t_{m-2}) gives
//    M_0 = ((h_0 + h_1) M_1 - h_0 M_2) / h_1, which substituted into the first row keeps the
//    system tridiagonal and strictly diagonally dominant; likewise at the right end. The system
//    is solved directly, O(m), no pivoting needed, by Gaussian elimination from both ends
//    towards the middle (see TwoSidedSolve), for M_j / 6.
//  - PCHIP: Fritsch & Carlson (1980) slopes with Moler's weighted harmonic mean and the
//    shape-preserving three-point end rule (as MATLAB's pchip documents it).
//  - Akima (1970): slopes weighted by the differences of neighbouring secant slopes, with two
//    secants extrapolated linearly beyond each end.
#include "spline.hpp"

#include <algorithm>
#include <cmath>

#include "simd.hpp"

namespace sift::hht::detail {

void PiecewiseCubic::reserve(std::size_t capacity) {
  if (b_.size() < capacity) {
    b_.resize(capacity);
    c_.resize(capacity);
    d_.resize(capacity);
  }
}

void PiecewiseCubic::build(Spline kind, const double* t, const double* v, std::size_t m) {
  t_ = t;
  v_ = v;
  m_ = m;
  newton_ = false;
  right_closed_ = false;
  reserve(std::max<std::size_t>(m, 2));
  if (m == 1) {
    b_[0] = c_[0] = d_[0] = 0.0;
    return;
  }
  if (m == 2) {
    b_[0] = (v[1] - v[0]) / (t[1] - t[0]);
    c_[0] = d_[0] = 0.0;
    return;
  }
  switch (kind) {
    case Spline::not_a_knot:
      if (m == 3) {
        build_parabola();
      } else {
        build_cubic(true);
      }
      return;
    case Spline::natural:
      build_cubic(false);
      return;
    case Spline::pchip:
      pchip_slopes();
      return;
    case Spline::akima:
      akima_slopes();
      build_hermite_from_slopes();
      return;
  }
}

void PiecewiseCubic::build_parabola() {
  const double h0 = t_[1] - t_[0], h1 = t_[2] - t_[1];
  const double d0 = (v_[1] - v_[0]) / h0, d1 = (v_[2] - v_[1]) / h1;
  const double q = (d1 - d0) / (h0 + h1);
  b_[0] = d0 - q * h0;
  b_[1] = d0 + q * h0;
  c_[0] = c_[1] = q;
  d_[0] = d_[1] = 0.0;
}

namespace {

// The elementwise passes of the cubic solve. Each element is computed on its own with plain
// IEEE operations, so the vector width the compiler picks does not change the bits; each pass
// is compiled for the x86-64 baseline and, where available, as an AVX2 clone (4-wide
// divisions, which cost here what 2-wide ones cost). No FMA in either.

// delta[j] = (v[j + 1] - v[j]) / (t[j + 1] - t[j]) for j < m - 1: the secant slopes.
[[gnu::always_inline]] inline void secants_body(const double* __restrict t,
                                                const double* __restrict v, std::size_t m,
                                                double* __restrict delta) noexcept {
  for (std::size_t j = 0; j + 1 < m; ++j) delta[j] = (v[j + 1] - v[j]) / (t[j + 1] - t[j]);
}

// From the secant slopes (in b) and the solution mu_j = M_j / 6 (in d, m entries) to the
// coefficients of each segment: b = delta - h (2 mu_j + mu_{j+1}), c = 3 mu_j,
// d = (mu_{j+1} - mu_j) / h. d[j + 1] is read before d[j] is overwritten.
[[gnu::always_inline]] inline void coefficients_body(const double* __restrict t, std::size_t m,
                                                     double* __restrict b, double* __restrict c,
                                                     double* __restrict d) noexcept {
  for (std::size_t j = 0; j + 1 < m; ++j) {
    const double h = t[j + 1] - t[j];
    const double mj = d[j], m1 = d[j + 1];
    b[j] = b[j] - h * (2.0 * mj + m1);
    c[j] = 3.0 * mj;
    d[j] = (m1 - mj) / h;
  }
}

// PCHIP's interior slopes from the secants (Fritsch & Carlson with Moler's weighted harmonic
// mean), elementwise: s_j = 0 where the secants change sign, else
// (w1 + w2) / (w1 / delta_{j-1} + w2 / delta_j). The division is computed for every j and
// selected, so the loop vectorises; the selected values are those of the branch.
[[gnu::always_inline]] inline void pchip_interior_body(const double* __restrict t,
                                                       const double* __restrict delta,
                                                       std::size_t m,
                                                       double* __restrict s) noexcept {
  for (std::size_t j = 1; j + 1 < m; ++j) {
    const double hp = t[j] - t[j - 1], h = t[j + 1] - t[j];
    const double dp = delta[j - 1], d = delta[j];
    const double w1 = 2.0 * h + hp, w2 = h + 2.0 * hp;
    const double hm = (w1 + w2) / (w1 / dp + w2 / d);
    s[j] = dp * d <= 0.0 ? 0.0 : hm;
  }
}

// Hermite coefficients from the slopes (b) and the secants (in d, overwritten):
// c = (3 delta - 2 s_j - s_{j+1}) / h, d = (s_j + s_{j+1} - 2 delta) / h^2.
[[gnu::always_inline]] inline void hermite_body(const double* __restrict t, std::size_t m,
                                                const double* __restrict b, double* __restrict c,
                                                double* __restrict d) noexcept {
  for (std::size_t j = 0; j + 1 < m; ++j) {
    const double h = t[j + 1] - t[j];
    const double delta = d[j];
    const double s0 = b[j], s1 = b[j + 1];
    c[j] = (3.0 * delta - 2.0 * s0 - s1) / h;
    d[j] = (s0 + s1 - 2.0 * delta) / (h * h);
  }
}

// libeemd's rows 2 .. n - 2 of its spline system (see LibeemdSystem), elementwise.
[[gnu::always_inline]] inline void libeemd_rows_body(
    const double* __restrict x, const double* __restrict y, std::size_t n, double* __restrict sub,
    double* __restrict diag, double* __restrict sup, double* __restrict g) noexcept {
  for (std::size_t i = 2; i + 2 <= n; ++i) {
    const double hi = x[i + 1] - x[i], him1 = x[i] - x[i - 1];
    sub[i - 2] = him1;
    diag[i - 1] = 2 * (him1 + hi);
    sup[i - 1] = hi;
    g[i - 1] = 3.0 * ((y[i + 1] - y[i]) / hi - (y[i] - y[i - 1]) / him1);
  }
}

// libeemd's b_i and d_i from the solved c_i (c_0 .. c_n), elementwise; cc receives c.
[[gnu::always_inline]] inline void libeemd_coefficients_body(
    const double* __restrict x, const double* __restrict y, std::size_t n,
    const double* __restrict c, double* __restrict b, double* __restrict cc,
    double* __restrict d) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    const double hi = x[i + 1] - x[i];
    b[i] = (y[i + 1] - y[i]) / hi - (hi / 3.0) * (c[i + 1] + 2 * c[i]);
    cc[i] = c[i];
    d[i] = (c[i + 1] - c[i]) / (3.0 * hi);
  }
}

void libeemd_rows_base(const double* x, const double* y, std::size_t n, double* sub, double* diag,
                       double* sup, double* g) noexcept {
  libeemd_rows_body(x, y, n, sub, diag, sup, g);
}
void libeemd_coefficients_base(const double* x, const double* y, std::size_t n, const double* c,
                               double* b, double* cc, double* d) noexcept {
  libeemd_coefficients_body(x, y, n, c, b, cc, d);
}

void pchip_interior_base(const double* t, const double* delta, std::size_t m, double* s) noexcept {
  pchip_interior_body(t, delta, m, s);
}
void hermite_base(const double* t, std::size_t m, const double* b, double* c, double* d) noexcept {
  hermite_body(t, m, b, c, d);
}

void secants_base(const double* t, const double* v, std::size_t m, double* delta) noexcept {
  secants_body(t, v, m, delta);
}
void coefficients_base(const double* t, std::size_t m, double* b, double* c, double* d) noexcept {
  coefficients_body(t, m, b, c, d);
}

#if SIFT_HHT_X86_DISPATCH
__attribute__((target("avx2"))) void pchip_interior_avx2(const double* t, const double* delta,
                                                         std::size_t m, double* s) noexcept {
  pchip_interior_body(t, delta, m, s);
}
__attribute__((target("avx2"))) void hermite_avx2(const double* t, std::size_t m, const double* b,
                                                  double* c, double* d) noexcept {
  hermite_body(t, m, b, c, d);
}
__attribute__((target("avx2"))) void secants_avx2(const double* t, const double* v, std::size_t m,
                                                  double* delta) noexcept {
  secants_body(t, v, m, delta);
}
__attribute__((target("avx2"))) void libeemd_rows_avx2(const double* x, const double* y,
                                                       std::size_t n, double* sub, double* diag,
                                                       double* sup, double* g) noexcept {
  libeemd_rows_body(x, y, n, sub, diag, sup, g);
}
__attribute__((target("avx2"))) void libeemd_coefficients_avx2(const double* x, const double* y,
                                                               std::size_t n, const double* c,
                                                               double* b, double* cc,
                                                               double* d) noexcept {
  libeemd_coefficients_body(x, y, n, c, b, cc, d);
}
__attribute__((target("avx2"))) void coefficients_avx2(const double* t, std::size_t m, double* b,
                                                       double* c, double* d) noexcept {
  coefficients_body(t, m, b, c, d);
}
#endif

using SecantsFn = void (*)(const double*, const double*, std::size_t, double*) noexcept;
using CoefficientsFn = void (*)(const double*, std::size_t, double*, double*, double*) noexcept;

using PchipInteriorFn = void (*)(const double*, const double*, std::size_t, double*) noexcept;
using HermiteFn = void (*)(const double*, std::size_t, const double*, double*, double*) noexcept;
using LibeemdRowsFn = void (*)(const double*, const double*, std::size_t, double*, double*, double*,
                               double*) noexcept;
using LibeemdCoefficientsFn = void (*)(const double*, const double*, std::size_t, const double*,
                                       double*, double*, double*) noexcept;

struct Passes {
  SecantsFn secants = &secants_base;
  CoefficientsFn coefficients = &coefficients_base;
  PchipInteriorFn pchip_interior = &pchip_interior_base;
  HermiteFn hermite = &hermite_base;
  LibeemdRowsFn libeemd_rows = &libeemd_rows_base;
  LibeemdCoefficientsFn libeemd_coefficients = &libeemd_coefficients_base;
};

Passes passes() noexcept {
#if SIFT_HHT_X86_DISPATCH
  if (avx2_enabled()) {
    return {&secants_avx2, &coefficients_avx2, &pchip_interior_avx2,
            &hermite_avx2, &libeemd_rows_avx2, &libeemd_coefficients_avx2};
  }
#endif
  return {};
}

// One cubic spline system in mu_j = M_j / 6, rows j = 1 .. m - 2 (m >= 3; m >= 4 for
// not-a-knot, whose end rows 1 and m - 2 then differ):
//   h_{j-1} mu_{j-1} + 2 (h_{j-1} + h_j) mu_j + h_j mu_{j+1} = delta_j - delta_{j-1},
// with the not-a-knot rows 1 and m - 2 as in the header comment (the 6 divided out), and
// mu_0 = mu_{m-1} = 0 for the natural spline.
//
// It is eliminated from both ends towards a middle row p ("burn from both ends"): a downward
// recurrence over rows 1 .. p - 1 and an upward one over rows m - 2 .. p + 1, which do not
// depend on each other, so that one system gives two chains of dependent operations and the
// two envelopes four. Row p then has both neighbours eliminated and gives mu_p; the back
// substitution runs outwards from p, again as two independent chains. Each elimination step
// keeps the reciprocal q of its pivot, so the chain per row is one multiplication, one
// subtraction and one division (the product of the neighbours' off-diagonals is formed aside),
// and the back substitution one multiplication and one subtraction:
//   down: pivot_j = dg_j - (sub_j sup_{j-1}) q_{j-1},  q_j = 1 / pivot_j,
//         e_j = (r_j - sub_j e_{j-1}) q_j,  g_j = sup_j q_j,   then mu_j = e_j - g_j mu_{j+1};
//   up:   the same with sub and sup exchanged,                  then mu_j = e_j - g_j mu_{j-1}.
// The system is strictly diagonally dominant, so neither direction needs pivoting.
struct TwoSidedSolve {
  const double* t;
  std::size_t m;
  bool not_a_knot;
  const double* delta;                                // b_: the secant slopes
  double* g;                                          // c_: the eliminated coupling of each row
  double* e;                                          // d_: the eliminated right-hand side, then mu
  std::size_t p;                                      // the middle row
  double q_down = 0.0, e_down = 0.0, sup_down = 0.0;  // row just eliminated going down
  double q_up = 0.0, e_up = 0.0, sub_up = 0.0;        // row just eliminated going up
  double mu_down = 0.0, mu_up = 0.0;                  // back substitution

  TwoSidedSolve(const double* tt, std::size_t mm, bool nak, double* b, double* c,
                double* d) noexcept
      : t(tt), m(mm), not_a_knot(nak), delta(b), g(c), e(d), p(1 + (mm - 2) / 2) {}

  struct Row {
    double sub, dg, sup, r;
  };
  // Row j with the not-a-knot end rows (for the first row of each chain and the middle row).
  [[nodiscard]] Row row(std::size_t j) const noexcept {
    const double hp = t[j] - t[j - 1], h = t[j + 1] - t[j];
    Row w{hp, 2.0 * (hp + h), h, delta[j] - delta[j - 1]};
    if (not_a_knot) {
      if (j == 1) {
        w.dg = (hp + h) * (hp + 2.0 * h) / h;
        w.sup = (h * h - hp * hp) / h;
      }
      if (j + 2 == m) {
        w.sub = (hp * hp - h * h) / hp;
        w.dg = (hp + h) * (h + 2.0 * hp) / hp;
      }
    }
    return w;
  }

  // Interior rows going down: 2 .. p - 1; going up: m - 3 .. p + 1.
  [[nodiscard]] std::size_t down_rows() const noexcept { return p >= 2 ? p - 2 : 0; }
  [[nodiscard]] std::size_t up_rows() const noexcept { return m >= p + 3 ? m - 3 - p : 0; }

  // The first row of each chain: row 1 going down (if p > 1), row m - 2 going up (if
  // p < m - 2).
  void start() noexcept {
    if (p > 1) {
      const Row w = row(1);
      const double q = 1.0 / w.dg;
      e_down = w.r * q;
      e[1] = e_down;
      g[1] = w.sup * q;
      q_down = q;
      sup_down = w.sup;
    }
    if (p + 2 < m) {
      const std::size_t j = m - 2;
      const Row w = row(j);
      const double q = 1.0 / w.dg;
      e_up = w.r * q;
      e[j] = e_up;
      g[j] = w.sub * q;
      q_up = q;
      sub_up = w.sub;
    }
  }

  // Interior row j going down (1 < j < p, so not an end row).
  void down(std::size_t j) noexcept {
    const double hp = t[j] - t[j - 1], h = t[j + 1] - t[j];
    const double r = delta[j] - delta[j - 1];
    const double q = 1.0 / (2.0 * (hp + h) - (hp * sup_down) * q_down);
    const double ej = (r - hp * e_down) * q;
    e[j] = ej;
    g[j] = h * q;
    q_down = q;
    e_down = ej;
    sup_down = h;
  }

  // Interior row j going up (p < j < m - 2).
  void up(std::size_t j) noexcept {
    const double hp = t[j] - t[j - 1], h = t[j + 1] - t[j];
    const double r = delta[j] - delta[j - 1];
    const double q = 1.0 / (2.0 * (hp + h) - (h * sub_up) * q_up);
    const double ej = (r - h * e_up) * q;
    e[j] = ej;
    g[j] = hp * q;
    q_up = q;
    e_up = ej;
    sub_up = hp;
  }

  // Row p, with row p - 1 (if any) and row p + 1 (if any) eliminated.
  void middle() noexcept {
    const Row w = row(p);
    double den = w.dg;
    double num = w.r;
    if (p > 1) {
      den -= (w.sub * sup_down) * q_down;
      num -= w.sub * e_down;
    }
    if (p + 2 < m) {
      den -= (w.sup * sub_up) * q_up;
      num -= w.sup * e_up;
    }
    const double mu = num / den;
    e[p] = mu;
    mu_down = mu;
    mu_up = mu;
  }

  // Back substitution: rows p - 1 .. 1 and p + 1 .. m - 2.
  [[nodiscard]] std::size_t back_down_rows() const noexcept { return p - 1; }
  [[nodiscard]] std::size_t back_up_rows() const noexcept { return m - 2 - p; }
  void back_down(std::size_t s) noexcept {  // row p - 1 - s
    const std::size_t j = p - 1 - s;
    mu_down = e[j] - g[j] * mu_down;
    e[j] = mu_down;
  }
  void back_up(std::size_t s) noexcept {  // row p + 1 + s
    const std::size_t j = p + 1 + s;
    mu_up = e[j] - g[j] * mu_up;
    e[j] = mu_up;
  }

  // mu_0 and mu_{m-1}: the not-a-knot conditions, or zero.
  void ends() noexcept {
    if (not_a_knot) {
      const double h0 = t[1] - t[0], h1 = t[2] - t[1];
      e[0] = ((h0 + h1) * e[1] - h0 * e[2]) / h1;
      const double hl = t[m - 1] - t[m - 2], hp = t[m - 2] - t[m - 3];
      e[m - 1] = ((hp + hl) * e[m - 2] - hl * e[m - 3]) / hp;
    } else {
      e[0] = 0.0;
      e[m - 1] = 0.0;
    }
  }

  // Both chains of this system alone, interleaved with each other.
  void eliminate() noexcept {
    start();
    const std::size_t nd = down_rows(), nu = up_rows();
    const std::size_t both = std::min(nd, nu);
    for (std::size_t s = 0; s < both; ++s) {
      down(2 + s);
      up(m - 3 - s);
    }
    for (std::size_t s = both; s < nd; ++s) down(2 + s);
    for (std::size_t s = both; s < nu; ++s) up(m - 3 - s);
    middle();
  }
  void substitute() noexcept {
    const std::size_t nd = back_down_rows(), nu = back_up_rows();
    const std::size_t both = std::min(nd, nu);
    for (std::size_t s = 0; s < both; ++s) {
      back_down(s);
      back_up(s);
    }
    for (std::size_t s = both; s < nd; ++s) back_down(s);
    for (std::size_t s = both; s < nu; ++s) back_up(s);
    ends();
  }
};

// Whether build() takes the cubic solve (build_cubic) for m knots.
inline bool solves_cubic(Spline kind, std::size_t m) noexcept {
  return (kind == Spline::not_a_knot && m >= 4) || (kind == Spline::natural && m >= 3);
}

}  // namespace

void PiecewiseCubic::build_cubic(bool not_a_knot) {
  const Passes ps = passes();
  ps.secants(t_, v_, m_, b_.data());
  TwoSidedSolve s(t_, m_, not_a_knot, b_.data(), c_.data(), d_.data());
  s.eliminate();
  s.substitute();
  ps.coefficients(t_, m_, b_.data(), c_.data(), d_.data());
}

void PiecewiseCubic::build_pair(Spline kind, PiecewiseCubic& p, const double* pt, const double* pv,
                                std::size_t pm, PiecewiseCubic& q, const double* qt,
                                const double* qv, std::size_t qm) {
  if (!solves_cubic(kind, pm) || !solves_cubic(kind, qm)) {
    p.build(kind, pt, pv, pm);
    q.build(kind, qt, qv, qm);
    return;
  }
  const bool nak = kind == Spline::not_a_knot;
  for (PiecewiseCubic* e : {&p, &q}) {
    const bool first = e == &p;
    e->t_ = first ? pt : qt;
    e->v_ = first ? pv : qv;
    e->m_ = first ? pm : qm;
    e->newton_ = false;
    e->right_closed_ = false;
    e->reserve(e->m_);
  }
  const Passes ps = passes();
  ps.secants(pt, pv, pm, p.b_.data());
  ps.secants(qt, qv, qm, q.b_.data());
  TwoSidedSolve a(pt, pm, nak, p.b_.data(), p.c_.data(), p.d_.data());
  TwoSidedSolve b(qt, qm, nak, q.b_.data(), q.c_.data(), q.d_.data());
  // The four elimination chains side by side (each system's arithmetic is that of a solve
  // alone), then the leftovers of the longer ones.
  a.start();
  b.start();
  const std::size_t a_nd = a.down_rows(), a_nu = a.up_rows();
  const std::size_t b_nd = b.down_rows(), b_nu = b.up_rows();
  const std::size_t all = std::min(std::min(a_nd, a_nu), std::min(b_nd, b_nu));
  for (std::size_t s = 0; s < all; ++s) {
    a.down(2 + s);
    a.up(pm - 3 - s);
    b.down(2 + s);
    b.up(qm - 3 - s);
  }
  for (std::size_t s = all; s < a_nd; ++s) a.down(2 + s);
  for (std::size_t s = all; s < a_nu; ++s) a.up(pm - 3 - s);
  for (std::size_t s = all; s < b_nd; ++s) b.down(2 + s);
  for (std::size_t s = all; s < b_nu; ++s) b.up(qm - 3 - s);
  a.middle();
  b.middle();
  const std::size_t abd = a.back_down_rows(), abu = a.back_up_rows();
  const std::size_t bbd = b.back_down_rows(), bbu = b.back_up_rows();
  const std::size_t back = std::min(std::min(abd, abu), std::min(bbd, bbu));
  for (std::size_t s = 0; s < back; ++s) {
    a.back_down(s);
    a.back_up(s);
    b.back_down(s);
    b.back_up(s);
  }
  for (std::size_t s = back; s < abd; ++s) a.back_down(s);
  for (std::size_t s = back; s < abu; ++s) a.back_up(s);
  for (std::size_t s = back; s < bbd; ++s) b.back_down(s);
  for (std::size_t s = back; s < bbu; ++s) b.back_up(s);
  a.ends();
  b.ends();
  ps.coefficients(pt, pm, p.b_.data(), p.c_.data(), p.d_.data());
  ps.coefficients(qt, qm, q.b_.data(), q.c_.data(), q.d_.data());
}

void PiecewiseCubic::build_hermite_from_slopes() {
  // Slopes s_j in b_; c = (3 delta - 2 s_j - s_{j+1}) / h, d = (s_j + s_{j+1} - 2 delta) / h^2.
  for (std::size_t j = 0; j + 1 < m_; ++j) {
    const double h = t_[j + 1] - t_[j];
    const double delta = (v_[j + 1] - v_[j]) / h;
    const double s0 = b_[j], s1 = b_[j + 1];
    c_[j] = (3.0 * delta - 2.0 * s0 - s1) / h;
    d_[j] = (s0 + s1 - 2.0 * delta) / (h * h);
  }
}

namespace {

inline double pchip_end_slope(double h0, double h1, double d0, double d1) {
  double s = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
  if ((s > 0.0) != (d0 > 0.0) || d0 == 0.0) {
    s = 0.0;
  } else if (((d0 > 0.0) != (d1 > 0.0)) && std::abs(s) > std::abs(3.0 * d0)) {
    s = 3.0 * d0;
  }
  return s;
}

}  // namespace

void PiecewiseCubic::pchip_slopes() {
  // Secants into d_, slopes into b_, then the Hermite coefficients (d_ overwritten): three
  // elementwise passes (m >= 3).
  const std::size_t m = m_;
  const Passes ps = passes();
  ps.secants(t_, v_, m, d_.data());
  ps.pchip_interior(t_, d_.data(), m, b_.data());
  const double* t = t_;
  const double* q = d_.data();
  b_[0] = pchip_end_slope(t[1] - t[0], t[2] - t[1], q[0], q[1]);
  b_[m - 1] = pchip_end_slope(t[m - 1] - t[m - 2], t[m - 2] - t[m - 3], q[m - 2], q[m - 3]);
  ps.hermite(t_, m, b_.data(), c_.data(), d_.data());
}

void PiecewiseCubic::akima_slopes() {
  // Secant slopes q_k, k = -2..m, with q_{-1}, q_{-2}, q_{m-1}, q_m extrapolated linearly.
  // They are kept in d_ shifted by 2 (d_ is rewritten by build_hermite_from_slopes after).
  const std::size_t m = m_;
  reserve(m + 3);
  double* q = d_.data() + 2;
  for (std::size_t k = 0; k + 1 < m; ++k) q[k] = (v_[k + 1] - v_[k]) / (t_[k + 1] - t_[k]);
  q[-1] = 2.0 * q[0] - q[1];
  q[-2] = 2.0 * q[-1] - q[0];
  q[m - 1] = 2.0 * q[m - 2] - q[m - 3];
  q[m] = 2.0 * q[m - 1] - q[m - 2];
  for (std::size_t j = 0; j < m; ++j) {
    const auto k = static_cast<std::ptrdiff_t>(j);
    const double w1 = std::abs(q[k + 1] - q[k]);
    const double w2 = std::abs(q[k - 1] - q[k - 2]);
    b_[j] = (w1 + w2 == 0.0) ? 0.5 * (q[k - 1] + q[k]) : (w1 * q[k - 1] + w2 * q[k]) / (w1 + w2);
  }
}

void PiecewiseCubic::build_newton(const double* t, const double* v, std::size_t m) {
  t_ = t;
  v_ = v;
  m_ = m;
  newton_ = true;
  right_closed_ = false;
  reserve(std::max<std::size_t>(m, 2));
  // gsl_poly_dd_init, its loops as written.
  b_[0] = v[0];
  for (std::size_t j = m - 1; j >= 1; --j) b_[j] = (v[j] - v[j - 1]) / (t[j] - t[j - 1]);
  for (std::size_t i = 2; i < m; ++i) {
    for (std::size_t j = m - 1; j >= i; --j) b_[j] = (b_[j] - b_[j - 1]) / (t[j] - t[j - i]);
  }
}

namespace {

// libeemd's emd_evaluate_spline, its expressions as written: the (m - 2) x (m - 2) system for
// c_1 .. c_{n-1} (n = m - 1) of Engeln-Muellges & Uhlig, solved by GSL's solve_tridiag_nonsym
// (elimination of the subdiagonal, then back substitution, alpha and z = g in place). Split into
// its stages so that two systems can run side by side; each system's arithmetic is that of a
// solve alone.
struct LibeemdSystem {
  const double* x;
  const double* y;
  std::size_t n, sys;
  double *c, *diag, *sup, *sub, *g, *alpha;

  // work: room for m + 5 (m - 2) doubles.
  LibeemdSystem(const double* xx, const double* yy, std::size_t m, double* work) noexcept
      : x(xx),
        y(yy),
        n(m - 1),
        sys(m - 2),
        c(work),
        diag(work + m),
        sup(diag + sys),
        sub(sup + sys),
        g(sub + sys),
        alpha(g + sys) {}

  void setup() noexcept {
    const double h0 = x[1] - x[0], h1 = x[2] - x[1];
    const double hn1 = x[n] - x[n - 1], hn2 = x[n - 1] - x[n - 2];
    diag[0] = h0 + 2 * h1;
    sup[0] = h1 - h0;
    g[0] = 3.0 / (h0 + h1) * ((y[2] - y[1]) - (h1 / h0) * (y[1] - y[0]));
    passes().libeemd_rows(x, y, n, sub, diag, sup, g);
    sub[n - 3] = hn2 - hn1;
    diag[n - 2] = 2 * hn2 + hn1;
    g[n - 2] = 3.0 / (hn1 + hn2) * ((hn2 / hn1) * (y[n] - y[n - 1]) - (y[n - 1] - y[n - 2]));
    alpha[0] = diag[0];
  }
  void eliminate(std::size_t i) noexcept {  // 1 <= i < sys
    const double r = sub[i - 1] / alpha[i - 1];
    alpha[i] = diag[i] - r * sup[i - 1];
    g[i] = g[i] - r * g[i - 1];
  }
  void last() noexcept { c[sys] = g[sys - 1] / alpha[sys - 1]; }
  void substitute(std::size_t i) noexcept {  // i = sys - 2 down to 0
    c[i + 1] = (g[i] - sup[i] * c[i + 2]) / alpha[i];
  }
  void coefficients(double* b, double* cc, double* d) const noexcept {
    const double h0 = x[1] - x[0], h1 = x[2] - x[1];
    const double hn1 = x[n] - x[n - 1], hn2 = x[n - 1] - x[n - 2];
    c[0] = c[1] + (h0 / h1) * (c[1] - c[2]);
    c[n] = c[n - 1] + (hn1 / hn2) * (c[n - 1] - c[n - 2]);
    passes().libeemd_coefficients(x, y, n, c, b, cc, d);
  }
};

inline std::size_t libeemd_work(std::size_t m) noexcept { return m + 5 * (m - 2); }

}  // namespace

void PiecewiseCubic::use_libeemd(const double* t, const double* v, std::size_t m) {
  t_ = t;
  v_ = v;
  m_ = m;
  newton_ = false;
  right_closed_ = true;
  reserve(m);
}

void PiecewiseCubic::build_libeemd(const double* x, const double* y, std::size_t m) {
  use_libeemd(x, y, m);
  thread_local std::vector<double> work;
  work.resize(libeemd_work(m));
  LibeemdSystem s(x, y, m, work.data());
  s.setup();
  for (std::size_t i = 1; i < s.sys; ++i) s.eliminate(i);
  s.last();
  for (std::size_t i = s.sys - 1; i-- > 0;) s.substitute(i);
  s.coefficients(b_.data(), c_.data(), d_.data());
}

void PiecewiseCubic::build_libeemd_pair(PiecewiseCubic& p, const double* pt, const double* pv,
                                        std::size_t pm, PiecewiseCubic& q, const double* qt,
                                        const double* qv, std::size_t qm) {
  p.use_libeemd(pt, pv, pm);
  q.use_libeemd(qt, qv, qm);
  thread_local std::vector<double> work;
  work.resize(libeemd_work(pm) + libeemd_work(qm));
  LibeemdSystem a(pt, pv, pm, work.data());
  LibeemdSystem b(qt, qv, qm, work.data() + libeemd_work(pm));
  a.setup();
  b.setup();
  // Both eliminations side by side, then both substitutions (each a chain of divisions).
  const std::size_t both = std::min(a.sys, b.sys);
  for (std::size_t i = 1; i < both; ++i) {
    a.eliminate(i);
    b.eliminate(i);
  }
  for (std::size_t i = both; i < a.sys; ++i) a.eliminate(i);
  for (std::size_t i = both; i < b.sys; ++i) b.eliminate(i);
  a.last();
  b.last();
  std::size_t ia = a.sys - 1, ib = b.sys - 1;
  while (ia > 0 && ib > 0) {
    a.substitute(--ia);
    b.substitute(--ib);
  }
  while (ia > 0) a.substitute(--ia);
  while (ib > 0) b.substitute(--ib);
  a.coefficients(p.b_.data(), p.c_.data(), p.d_.data());
  b.coefficients(q.b_.data(), q.c_.data(), q.d_.data());
}

double PiecewiseCubic::operator()(double x) const noexcept {
  if (newton_) {  // gsl_poly_dd_eval
    double y = b_[m_ - 1];
    for (std::size_t i = m_ - 1; i-- > 0;) y = b_[i] + (x - t_[i]) * y;
    return y;
  }
  std::size_t j = 0;
  if (m_ > 2) {
    // Last knot <= x (right-closed: < x) among t_[0..m-2], clamped to the first segment.
    const double* it = right_closed_ ? std::lower_bound(t_ + 1, t_ + (m_ - 1), x)
                                     : std::upper_bound(t_ + 1, t_ + (m_ - 1), x);
    j = static_cast<std::size_t>(it - t_) - 1;
  }
  const double s = x - t_[j];
  return v_[j] + s * (b_[j] + s * (c_[j] + s * d_[j]));
}

}  // namespace sift::hht::detail
