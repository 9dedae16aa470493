// SPDX-License-Identifier: GPL-2.0-or-later
// Boundary conditions for the envelopes.
//
// mirror (Rilling & Flandrin, emd.m "boundary_conditions"): at the left end, if the first
// extremum is a maximum and x(0) lies above the first minimum, the signal is mirrored about
// that maximum (which is then not repeated); otherwise it is mirrored about the end sample,
// which itself becomes a minimum knot. Symmetrically for a first minimum, and at the right end.
// N extrema of each kind are mirrored. If the mirrored knots do not reach past the end, the
// mirror falls back to the end sample.
// linear_extrapolation (Wu & Huang 2009, libeemd): a knot at each end sample, on the line
// through the two nearest extrema of that envelope, but never inside the signal (the upper
// knot is at least x(end), the lower at most).
// none: the end samples are knots of both envelopes.
// antisymmetric: the signal continued as 2 x(end) - x(mirror image); the maxima of the
// continuation are images of minima and vice versa.
#include "boundary.hpp"

#include <algorithm>

namespace sift::hht::detail {

void KnotBuffer::reserve(std::size_t n, std::size_t room) {
  front = room;
  const std::size_t need = n / 2 + 2 + 2 * room;
  if (t.size() < need) {
    t.resize(need);
    v.resize(need);
  }
}

namespace {

// One envelope's knots to add at one end: a run of interior knots [from, from + count), each
// mapped to (2 c - t, s (2 y - v)...) by the end's map, plus optionally the end sample.
struct EndPlan {
  std::size_t from = 0;
  std::size_t count = 0;
  bool with_end_point = false;
};

// Left end, mirrored about `center` (value map v -> v). Writes ascending knots ending just
// before buffer.front, returns how many were written.
std::size_t write_left(KnotBuffer& b, const EndPlan& p, const double* src_t, const double* src_v,
                       double center, double v_scale, double v_offset, double end_t, double end_v) {
  std::size_t w = b.front;
  if (p.with_end_point) {
    --w;
    b.t[w] = end_t;
    b.v[w] = end_v;
  }
  for (std::size_t k = 0; k < p.count; ++k) {
    --w;
    b.t[w] = 2.0 * center - src_t[p.from + k];
    b.v[w] = v_offset + v_scale * src_v[p.from + k];
  }
  return b.front - w;
}

// Right end: knots written ascending right after the interior block [front, front + n_int).
// p.from counts back from the last interior knot: k-th image is of src[last - p.from - k].
std::size_t write_right(KnotBuffer& b, std::size_t n_int, const EndPlan& p, const double* src_t,
                        const double* src_v, std::size_t src_n, double center, double v_scale,
                        double v_offset, double end_t, double end_v) {
  std::size_t w = b.front + n_int;
  if (p.with_end_point) {
    b.t[w] = end_t;
    b.v[w] = end_v;
    ++w;
  }
  for (std::size_t k = 0; k < p.count; ++k) {
    const std::size_t i = src_n - 1 - p.from - k;
    b.t[w] = 2.0 * center - src_t[i];
    b.v[w] = v_offset + v_scale * src_v[i];
    ++w;
  }
  return w - (b.front + n_int);
}

struct Ext {
  const double* t;
  const double* v;
  std::size_t n;
};

void finish(KnotBuffer& b, std::size_t left, std::size_t n_int, std::size_t right) {
  b.first = b.front - left;
  b.count = left + n_int + right;
}

void mirror(const double* x, std::size_t n, std::size_t nsym, KnotBuffer& up, Ext M, KnotBuffer& lo,
            Ext m) {
  const double x0 = x[0], xe = x[n - 1];
  const double te = static_cast<double>(n - 1);
  // ---- left end
  EndPlan pmax, pmin;
  double lsym = 0.0;
  bool sym_at_max = false, sym_at_min = false;
  if (M.t[0] < m.t[0]) {  // first extremum is a maximum
    if (x0 > m.v[0]) {
      pmax = {1, std::min(M.n - 1, nsym), false};
      pmin = {0, std::min(m.n, nsym), false};
      lsym = M.t[0];
      sym_at_max = true;
    } else {
      pmax = {0, std::min(M.n, nsym), false};
      pmin = {0, std::min(m.n, nsym - 1), true};
    }
  } else {
    if (x0 < M.v[0]) {
      pmax = {0, std::min(M.n, nsym), false};
      pmin = {1, std::min(m.n - 1, nsym), false};
      lsym = m.t[0];
      sym_at_min = true;
    } else {
      pmax = {0, std::min(M.n, nsym - 1), true};
      pmin = {0, std::min(m.n, nsym), false};
    }
  }
  auto reaches_left = [&](const EndPlan& p, Ext e) {
    return p.count == 0 || 2.0 * lsym - e.t[p.from + p.count - 1] <= 0.0;
  };
  if ((sym_at_max || sym_at_min) && !(reaches_left(pmax, M) && reaches_left(pmin, m))) {
    if (sym_at_max) pmax = {0, std::min(M.n, nsym), false};
    if (sym_at_min) pmin = {0, std::min(m.n, nsym), false};
    lsym = 0.0;
  }
  const std::size_t lmax = write_left(up, pmax, M.t, M.v, lsym, 1.0, 0.0, 0.0, x0);
  const std::size_t lmin = write_left(lo, pmin, m.t, m.v, lsym, 1.0, 0.0, 0.0, x0);
  // ---- right end
  double rsym = te;
  bool rsym_at_max = false, rsym_at_min = false;
  if (M.t[M.n - 1] < m.t[m.n - 1]) {  // last extremum is a minimum
    if (xe < M.v[M.n - 1]) {
      pmax = {0, std::min(M.n, nsym), false};
      pmin = {1, std::min(m.n - 1, nsym), false};
      rsym = m.t[m.n - 1];
      rsym_at_min = true;
    } else {
      pmax = {0, std::min(M.n, nsym - 1), true};
      pmin = {0, std::min(m.n, nsym), false};
    }
  } else {
    if (xe > m.v[m.n - 1]) {
      pmax = {1, std::min(M.n - 1, nsym), false};
      pmin = {0, std::min(m.n, nsym), false};
      rsym = M.t[M.n - 1];
      rsym_at_max = true;
    } else {
      pmax = {0, std::min(M.n, nsym), false};
      pmin = {0, std::min(m.n, nsym - 1), true};
    }
  }
  auto reaches_right = [&](const EndPlan& p, Ext e) {
    return p.count == 0 || 2.0 * rsym - e.t[e.n - 1 - p.from - (p.count - 1)] >= te;
  };
  if ((rsym_at_max || rsym_at_min) && !(reaches_right(pmax, M) && reaches_right(pmin, m))) {
    if (rsym_at_max) pmax = {0, std::min(M.n, nsym), false};
    if (rsym_at_min) pmin = {0, std::min(m.n, nsym), false};
    rsym = te;
  }
  const std::size_t rmax = write_right(up, M.n, pmax, M.t, M.v, M.n, rsym, 1.0, 0.0, te, xe);
  const std::size_t rmin = write_right(lo, m.n, pmin, m.t, m.v, m.n, rsym, 1.0, 0.0, te, xe);
  finish(up, lmax, M.n, rmax);
  finish(lo, lmin, m.n, rmin);
}

void antisymmetric(const double* x, std::size_t n, std::size_t nsym, KnotBuffer& up, Ext M,
                   KnotBuffer& lo, Ext m) {
  const double x0 = x[0], xe = x[n - 1];
  const double te = static_cast<double>(n - 1);
  // Maxima of the continuation are images of minima: v -> 2 x_end - v.
  const std::size_t lmax =
      write_left(up, {0, std::min(m.n, nsym), false}, m.t, m.v, 0.0, -1.0, 2.0 * x0, 0.0, x0);
  const std::size_t lmin =
      write_left(lo, {0, std::min(M.n, nsym), false}, M.t, M.v, 0.0, -1.0, 2.0 * x0, 0.0, x0);
  const std::size_t rmax = write_right(up, M.n, {0, std::min(m.n, nsym), false}, m.t, m.v, m.n, te,
                                       -1.0, 2.0 * xe, te, xe);
  const std::size_t rmin = write_right(lo, m.n, {0, std::min(M.n, nsym), false}, M.t, M.v, M.n, te,
                                       -1.0, 2.0 * xe, te, xe);
  finish(up, lmax, M.n, rmax);
  finish(lo, lmin, m.n, rmin);
}

// Value at t of the line through (t0, v0), (t1, v1); v0 alone if there is one point.
double line_at(const double* t, const double* v, std::size_t i0, std::size_t i1, bool two,
               double at) {
  if (!two) return v[i0];
  return v[i0] + (v[i1] - v[i0]) / (t[i1] - t[i0]) * (at - t[i0]);
}

void end_knots(KnotBuffer& b, Ext e, double left_v, double right_v, double te) {
  b.t[b.front - 1] = 0.0;
  b.v[b.front - 1] = left_v;
  b.t[b.front + e.n] = te;
  b.v[b.front + e.n] = right_v;
  finish(b, 1, e.n, 1);
}

void linear(const double* x, std::size_t n, KnotBuffer& up, Ext M, KnotBuffer& lo, Ext m) {
  const double x0 = x[0], xe = x[n - 1];
  const double te = static_cast<double>(n - 1);
  const bool M2 = M.n >= 2, m2 = m.n >= 2;
  const double ul = std::max(x0, line_at(M.t, M.v, 0, 1, M2, 0.0));
  const double ur = std::max(xe, line_at(M.t, M.v, M.n - 1, M.n - 2, M2, te));
  const double ll = std::min(x0, line_at(m.t, m.v, 0, 1, m2, 0.0));
  const double lr = std::min(xe, line_at(m.t, m.v, m.n - 1, m.n - 2, m2, te));
  end_knots(up, M, ul, ur, te);
  end_knots(lo, m, ll, lr, te);
}

}  // namespace

void add_boundary(const double* x, std::size_t n, Boundary mode, unsigned mirror_extrema,
                  KnotBuffer& upper, std::size_t nmax, KnotBuffer& lower, std::size_t nmin) {
  const Ext M{upper.interior_t(), upper.interior_v(), nmax};
  const Ext m{lower.interior_t(), lower.interior_v(), nmin};
  const std::size_t nsym = mirror_extrema;
  switch (mode) {
    case Boundary::mirror:
      mirror(x, n, nsym, upper, M, lower, m);
      return;
    case Boundary::antisymmetric:
      antisymmetric(x, n, nsym, upper, M, lower, m);
      return;
    case Boundary::linear_extrapolation:
      linear(x, n, upper, M, lower, m);
      return;
    case Boundary::none:
      end_knots(upper, M, x[0], x[n - 1], static_cast<double>(n - 1));
      end_knots(lower, m, x[0], x[n - 1], static_cast<double>(n - 1));
      return;
  }
}

}  // namespace sift::hht::detail
