// SPDX-License-Identifier: GPL-2.0-or-later
// Interpolants for the envelopes.
//  - Cubic splines (not-a-knot, natural) solve for the second derivatives M_j: interior rows
//    h_{j-1} M_{j-1} + 2 (h_{j-1} + h_j) M_j + h_j M_{j+1} = 6 (delta_j - delta_{j-1}).
//    Not-a-knot (third derivative continuous at t_1 and t_{m-2}) gives
//    M_0 = ((h_0 + h_1) M_1 - h_0 M_2) / h_1, which substituted into the first row keeps the
//    system tridiagonal and strictly diagonally dominant; likewise at the right end. The system
//    is solved directly by the Thomas algorithm, O(m), no pivoting needed.
//  - PCHIP: Fritsch & Carlson (1980) slopes with Moler's weighted harmonic mean and the
//    shape-preserving three-point end rule (as MATLAB's pchip documents it).
//  - Akima (1970): slopes weighted by the differences of neighbouring secant slopes, with two
//    secants extrapolated linearly beyond each end.
#include "spline.hpp"

#include <algorithm>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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
      build_hermite_from_slopes();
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

// delta[j] = (v[j + 1] - v[j]) / (t[j + 1] - t[j]) for j < m - 1: the secant slopes, apart
// from the solve's dependency chain so that their divisions go two at a time.
void secants(const double* t, const double* v, std::size_t m, double* delta) noexcept {
  std::size_t j = 0;
#if defined(__SSE2__)
  for (; j + 2 < m; j += 2) {
    const __m128d h = _mm_sub_pd(_mm_loadu_pd(t + j + 1), _mm_loadu_pd(t + j));
    const __m128d dv = _mm_sub_pd(_mm_loadu_pd(v + j + 1), _mm_loadu_pd(v + j));
    _mm_storeu_pd(delta + j, _mm_div_pd(dv, h));
  }
#endif
  for (; j + 1 < m; ++j) delta[j] = (v[j + 1] - v[j]) / (t[j + 1] - t[j]);
}

// The cubic spline solve in stages, so that two independent solves (the upper and the lower
// envelope) can run interleaved: each stage of the Thomas algorithm is a chain of dependent
// divisions, and two chains side by side hide each other's latency. The arithmetic of each
// solve is exactly that of a solve alone.
struct CubicSolve {
  const double* t;
  const double* v;
  std::size_t m;
  bool not_a_knot;
  double* diag;   // c_: the modified diagonal
  double* rhs;    // d_: the modified right-hand side, then M
  double* delta;  // b_: the secant slope of each segment, reused by the coefficients
  double h_prev = 0.0, delta_prev = 0.0, sup_prev = 0.0, m_next = 0.0;

  CubicSolve(const double* tt, const double* vv, std::size_t mm, bool nak, double* b, double* c,
             double* d) noexcept
      : t(tt), v(vv), m(mm), not_a_knot(nak), diag(c), rhs(d), delta(b) {
    secants(t, v, m, delta);
    h_prev = t[1] - t[0];
    delta_prev = delta[0];
  }

  // Row j (1 <= j <= m - 2) of the forward elimination, fused with its assembly.
  // Row j: sub h_{j-1}, diag 2 (h_{j-1} + h_j), sup h_j.
  void forward(std::size_t j) noexcept {
    const double h = t[j + 1] - t[j];
    const double dl = delta[j];
    double sub = h_prev;
    double dg = 2.0 * (h_prev + h);
    double sup = h;
    if (not_a_knot) {  // m >= 4 here, so rows 1 and m - 2 are distinct
      if (j == 1) {
        dg = (h_prev + h) * (h_prev + 2.0 * h) / h;
        sup = (h * h - h_prev * h_prev) / h;
      }
      if (j + 2 == m) {
        sub = (h_prev * h_prev - h * h) / h_prev;
        dg = (h_prev + h) * (h + 2.0 * h_prev) / h_prev;
      }
    }
    double r = 6.0 * (dl - delta_prev);
    if (j > 1) {
      const double w = sub / diag[j - 1];
      dg -= w * sup_prev;
      r -= w * rhs[j - 1];
    }
    diag[j] = dg;
    rhs[j] = r;
    sup_prev = sup;
    h_prev = h;
    delta_prev = dl;
  }

  void start_back() noexcept {
    const std::size_t last = m - 2;
    m_next = rhs[last] / diag[last];
    rhs[last] = m_next;
  }

  // Back substitution of row j (m - 3 >= j >= 1); M_j overwrites rhs[j]. The sup of row j is
  // recomputed from h_j.
  void back(std::size_t j) noexcept {
    double sup = t[j + 1] - t[j];
    if (not_a_knot && j == 1) {
      const double h0 = t[1] - t[0];
      sup = (sup * sup - h0 * h0) / sup;
    }
    m_next = (rhs[j] - sup * m_next) / diag[j];
    rhs[j] = m_next;
  }

  void finish() noexcept {
    if (not_a_knot) {
      const double h0 = t[1] - t[0], h1 = t[2] - t[1];
      rhs[0] = ((h0 + h1) * rhs[1] - h0 * rhs[2]) / h1;
      const double hl = t[m - 1] - t[m - 2], hp = t[m - 2] - t[m - 3];
      rhs[m - 1] = ((hp + hl) * rhs[m - 2] - hl * rhs[m - 3]) / hp;
    } else {
      rhs[0] = 0.0;
      rhs[m - 1] = 0.0;
    }
    // Coefficients per segment: b = delta - h (2 M_j + M_{j+1}) / 6, c = M_j / 2,
    // d = (M_{j+1} - M_j) / (6 h). M lives in d_ (rhs), read ahead of being overwritten;
    // delta in b_ from the forward pass.
    double* b = delta;
    double* c = diag;
    double* d = rhs;
    std::size_t j = 0;
#if defined(__SSE2__)
    // Two segments at a time (the divisions dominate; divpd does two for the price of one).
    // M_j, M_{j+1}, M_{j+2} are loaded before d_j, d_{j+1} overwrite M_j, M_{j+1}.
    const __m128d two = _mm_set1_pd(2.0), six = _mm_set1_pd(6.0), half = _mm_set1_pd(0.5);
    for (; j + 2 < m; j += 2) {
      const __m128d h = _mm_sub_pd(_mm_loadu_pd(t + j + 1), _mm_loadu_pd(t + j));
      const __m128d mj = _mm_loadu_pd(rhs + j), m1 = _mm_loadu_pd(rhs + j + 1);
      const __m128d dl = _mm_loadu_pd(delta + j);
      const __m128d bj =
          _mm_sub_pd(dl, _mm_div_pd(_mm_mul_pd(h, _mm_add_pd(_mm_mul_pd(two, mj), m1)), six));
      const __m128d dj = _mm_div_pd(_mm_sub_pd(m1, mj), _mm_mul_pd(six, h));
      _mm_storeu_pd(b + j, bj);
      _mm_storeu_pd(c + j, _mm_mul_pd(half, mj));
      _mm_storeu_pd(d + j, dj);
    }
#endif
    double mj = rhs[j];
    for (; j + 1 < m; ++j) {
      const double h = t[j + 1] - t[j];
      const double m1 = rhs[j + 1];
      b[j] = delta[j] - h * (2.0 * mj + m1) / 6.0;
      c[j] = 0.5 * mj;
      d[j] = (m1 - mj) / (6.0 * h);
      mj = m1;
    }
  }

  void forward_all(std::size_t from) noexcept {
    for (std::size_t j = from; j + 1 < m; ++j) forward(j);
  }
  // Rows m - 3 - from down to 1.
  void back_all(std::size_t from) noexcept {
    for (std::size_t j = m - 2 - from; j-- > 1;) back(j);
  }
};

// Whether build() takes the cubic solve (build_cubic) for m knots.
inline bool solves_cubic(Spline kind, std::size_t m) noexcept {
  return (kind == Spline::not_a_knot && m >= 4) || (kind == Spline::natural && m >= 3);
}

}  // namespace

void PiecewiseCubic::build_cubic(bool not_a_knot) {
  CubicSolve s(t_, v_, m_, not_a_knot, b_.data(), c_.data(), d_.data());
  s.forward_all(1);
  s.start_back();
  s.back_all(0);
  s.finish();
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
    e->reserve(e->m_);
  }
  CubicSolve a(pt, pv, pm, nak, p.b_.data(), p.c_.data(), p.d_.data());
  CubicSolve b(qt, qv, qm, nak, q.b_.data(), q.c_.data(), q.d_.data());
  const std::size_t both = std::min(pm, qm);  // rows 1 .. both - 2 in both
  std::size_t j = 1;
  for (; j + 1 < both; ++j) {
    a.forward(j);
    b.forward(j);
  }
  a.forward_all(j);
  b.forward_all(j);
  a.start_back();
  b.start_back();
  // Back substitution: a's row pm - 3 - r next to b's row qm - 3 - r.
  const std::size_t steps = both - 3;  // rows each has: m - 3
  for (std::size_t r = 0; r < steps; ++r) {
    a.back(pm - 3 - r);
    b.back(qm - 3 - r);
  }
  a.back_all(steps);
  b.back_all(steps);
  a.finish();
  b.finish();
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
  const std::size_t m = m_;
  const double* t = t_;
  const double* v = v_;
  double h_prev = t[1] - t[0];
  double d_prev = (v[1] - v[0]) / h_prev;
  for (std::size_t j = 1; j + 1 < m; ++j) {
    const double h = t[j + 1] - t[j];
    const double d = (v[j + 1] - v[j]) / h;
    if (d_prev * d <= 0.0) {
      b_[j] = 0.0;
    } else {
      const double w1 = 2.0 * h + h_prev, w2 = h + 2.0 * h_prev;
      b_[j] = (w1 + w2) / (w1 / d_prev + w2 / d);
    }
    h_prev = h;
    d_prev = d;
  }
  const double h0 = t[1] - t[0], h1 = t[2] - t[1];
  b_[0] = pchip_end_slope(h0, h1, (v[1] - v[0]) / h0, (v[2] - v[1]) / h1);
  const double hl = t[m - 1] - t[m - 2], hp = t[m - 2] - t[m - 3];
  b_[m - 1] = pchip_end_slope(hl, hp, (v[m - 1] - v[m - 2]) / hl, (v[m - 2] - v[m - 3]) / hp);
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

double PiecewiseCubic::operator()(double x) const noexcept {
  std::size_t j = 0;
  if (m_ > 2) {
    // Last knot <= x among t_[0..m-2], clamped to the first segment.
    const double* it = std::upper_bound(t_ + 1, t_ + (m_ - 1), x);
    j = static_cast<std::size_t>(it - t_) - 1;
  }
  const double s = x - t_[j];
  return v_[j] + s * (b_[j] + s * (c_[j] + s * d_[j]));
}

}  // namespace sift::hht::detail
