// SPDX-License-Identifier: GPL-2.0-or-later
// Boundary conditions for the envelopes.
//
// mirror (Rilling & Flandrin, emd.m "boundary_conditions"): at the left end, if the first
// extremum is a maximum and x(0) lies above the first minimum, the signal is mirrored about
// that maximum (which is then not repeated); otherwise it is mirrored about the end sample,
// which itself becomes a minimum knot. Symmetrically for a first minimum, and at the right end.
// N extrema of each kind are mirrored. If the mirrored knots do not reach past the end, the
// mirror falls back to the end sample.
// linear_extrapolation (Wu & Huang 2009, libeemd 1.4.1): a knot at each end sample, moved out
// to the line through the two nearest extrema of that envelope where the line lies beyond the
// sample (the upper knot is at least x(end), the lower at most); with fewer than two extrema
// of a kind, the end sample itself.
// none: the end samples are knots of both envelopes.
// antisymmetric: the signal continued as 2 x(end) - x(mirror image); the maxima of the
// continuation are images of minima and vice versa.
// reflect_extrema (the emd package 0.4): the extremum positions reflected about the outermost
// one, two at a time, with the outermost value, until they reach past the end.
#include "boundary.hpp"

#include <algorithm>
#include <vector>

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

// What the mirror does with an empty set of knots to mirror (one extremum of a kind, itself the
// centre of symmetry): keep going without it (Sift), take it as not reaching past the end and
// mirror about the end sample instead (PyEMD), or fail (emd.m indexes the empty set).
enum class EmptyMirror { keep, end_sample, fail };

bool mirror(const double* x, std::size_t n, std::size_t nsym, EmptyMirror empty, KnotBuffer& up,
            Ext M, KnotBuffer& lo, Ext m) {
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
    if (p.count == 0 && !p.with_end_point) return empty == EmptyMirror::keep;
    return p.count == 0 || 2.0 * lsym - e.t[p.from + p.count - 1] <= 0.0;
  };
  // emd.m tests the minima first and stops at the first that does not reach; an empty set it
  // reaches before that is an indexing error.
  if (empty == EmptyMirror::fail) {
    const bool min_empty = pmin.count == 0 && !pmin.with_end_point;
    const bool max_empty = pmax.count == 0 && !pmax.with_end_point;
    if (min_empty || (reaches_left(pmin, m) && max_empty)) return false;
  }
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
    if (p.count == 0 && !p.with_end_point) return empty == EmptyMirror::keep;
    return p.count == 0 || 2.0 * rsym - e.t[e.n - 1 - p.from - (p.count - 1)] >= te;
  };
  if (empty == EmptyMirror::fail) {
    const bool min_empty = pmin.count == 0 && !pmin.with_end_point;
    const bool max_empty = pmax.count == 0 && !pmax.with_end_point;
    if (min_empty || (reaches_right(pmin, m) && max_empty)) return false;
  }
  if ((rsym_at_max || rsym_at_min) && !(reaches_right(pmax, M) && reaches_right(pmin, m))) {
    if (rsym_at_max) pmax = {0, std::min(M.n, nsym), false};
    if (rsym_at_min) pmin = {0, std::min(m.n, nsym), false};
    rsym = te;
  }
  const std::size_t rmax = write_right(up, M.n, pmax, M.t, M.v, M.n, rsym, 1.0, 0.0, te, xe);
  const std::size_t rmin = write_right(lo, m.n, pmin, m.t, m.v, m.n, rsym, 1.0, 0.0, te, xe);
  finish(up, lmax, M.n, rmax);
  finish(lo, lmin, m.n, rmin);
  return true;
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

void end_knots(KnotBuffer& b, Ext e, double left_v, double right_v, double te) {
  b.t[b.front - 1] = 0.0;
  b.v[b.front - 1] = left_v;
  b.t[b.front + e.n] = te;
  b.v[b.front + e.n] = right_v;
  finish(b, 1, e.n, 1);
}

// libeemd's linear_extrapolate, with its order of operations.
inline double extrapolate(double t0, double v0, double t1, double v1, double at) noexcept {
  return v0 + (v1 - v0) * (at - t0) / (t1 - t0);
}

// libeemd 1.4.1 (emd_find_extrema): the end samples are knots of both envelopes; with at least
// two interior extrema of a kind, its end knot moves out to the line through the two nearest
// ones where that line is beyond the end sample.
void linear(const double* x, std::size_t n, KnotBuffer& up, Ext M, KnotBuffer& lo, Ext m) {
  const double x0 = x[0], xe = x[n - 1];
  const double te = static_cast<double>(n - 1);
  double ul = x0, ur = xe, ll = x0, lr = xe;
  if (M.n >= 2) {
    ul = std::max(x0, extrapolate(M.t[0], M.v[0], M.t[1], M.v[1], 0.0));
    ur = std::max(xe, extrapolate(M.t[M.n - 2], M.v[M.n - 2], M.t[M.n - 1], M.v[M.n - 1], te));
  }
  if (m.n >= 2) {
    ll = std::min(x0, extrapolate(m.t[0], m.v[0], m.t[1], m.v[1], 0.0));
    lr = std::min(xe, extrapolate(m.t[m.n - 2], m.v[m.n - 2], m.t[m.n - 1], m.v[m.n - 1], te));
  }
  end_knots(up, M, ul, ur, te);
  end_knots(lo, m, ll, lr, te);
}

// Makes room for `left` knots before and `right` after the e.n interior knots of b (moving the
// interior when the room before it is short; rare: only reflect_extrema can need more).
void ensure_room(KnotBuffer& b, std::size_t n_int, std::size_t left, std::size_t right) {
  if (left > b.front) {
    const std::size_t shift = left - b.front;
    const std::size_t need = b.t.size() + shift;
    b.t.resize(need);
    b.v.resize(need);
    std::copy_backward(b.t.begin() + static_cast<std::ptrdiff_t>(b.front),
                       b.t.begin() + static_cast<std::ptrdiff_t>(b.front + n_int),
                       b.t.begin() + static_cast<std::ptrdiff_t>(b.front + n_int + shift));
    std::copy_backward(b.v.begin() + static_cast<std::ptrdiff_t>(b.front),
                       b.v.begin() + static_cast<std::ptrdiff_t>(b.front + n_int),
                       b.v.begin() + static_cast<std::ptrdiff_t>(b.front + n_int + shift));
    b.front = left;
  }
  if (b.front + n_int + right > b.t.size()) {
    b.t.resize(b.front + n_int + right);
    b.v.resize(b.front + n_int + right);
  }
}

// The emd package 0.4 (get_padded_extrema: np.pad of the positions, mode 'reflect' with
// reflect_type 'odd', and of the values, mode 'median' with stat_length 1, pad width 2, repeated
// until the positions reach below 0 and beyond n - 1). e.n >= 2.
void reflect_extrema(std::size_t n, KnotBuffer& b, Ext e) {
  thread_local std::vector<double> pos, next;
  pos.assign(e.t, e.t + e.n);
  std::size_t lead = 0;  // knots added before the first extremum
  const double past = static_cast<double>(n);
  do {
    // One np.pad(pos, 2, 'reflect', reflect_type='odd'): numpy fills each side from the block
    // as it stands, at most (block length - 1) knots at a time.
    next.assign(pos.size() + 4, 0.0);
    std::copy(pos.begin(), pos.end(), next.begin() + 2);
    std::size_t lp = 2, rp = 2;
    while (lp > 0 || rp > 0) {
      const std::size_t old_length = next.size() - lp - rp - 1;
      if (lp > 0) {
        const std::size_t chunk = std::min(old_length, lp);
        const double edge = next[lp];
        for (std::size_t k = 0; k < chunk; ++k) next[lp - 1 - k] = 2.0 * edge - next[lp + 1 + k];
        lp -= chunk;
      }
      if (rp > 0) {
        const std::size_t chunk = std::min(old_length, rp);
        const std::size_t edge_i = next.size() - rp - 1;
        const double edge = next[edge_i];
        for (std::size_t k = 0; k < chunk; ++k) {
          next[edge_i + 1 + k] = 2.0 * edge - next[edge_i - 1 - k];
        }
        rp -= chunk;
      }
    }
    pos.swap(next);
    lead += 2;
  } while (pos.back() < past || pos.front() >= 0.0);
  const std::size_t trail = pos.size() - e.n - lead;
  ensure_room(b, e.n, lead, trail);
  const double first_v = b.v[b.front], last_v = b.v[b.front + e.n - 1];
  for (std::size_t k = 0; k < lead; ++k) {
    b.t[b.front - lead + k] = pos[k];
    b.v[b.front - lead + k] = first_v;
  }
  for (std::size_t k = 0; k < trail; ++k) {
    b.t[b.front + e.n + k] = pos[lead + e.n + k];
    b.v[b.front + e.n + k] = last_v;
  }
  finish(b, lead, e.n, trail);
}

}  // namespace

bool add_boundary(const double* x, std::size_t n, Boundary mode, unsigned mirror_extrema,
                  Convention convention, KnotBuffer& upper, std::size_t nmax, KnotBuffer& lower,
                  std::size_t nmin) {
  const Ext M{upper.interior_t(), upper.interior_v(), nmax};
  const Ext m{lower.interior_t(), lower.interior_v(), nmin};
  const std::size_t nsym = mirror_extrema;
  switch (mode) {
    case Boundary::mirror: {
      const EmptyMirror empty = convention == Convention::emdm    ? EmptyMirror::fail
                                : convention == Convention::pyemd ? EmptyMirror::end_sample
                                                                  : EmptyMirror::keep;
      return mirror(x, n, nsym, empty, upper, M, lower, m);
    }
    case Boundary::antisymmetric:
      antisymmetric(x, n, nsym, upper, M, lower, m);
      return true;
    case Boundary::linear_extrapolation:
      linear(x, n, upper, M, lower, m);
      return true;
    case Boundary::none:
      end_knots(upper, M, x[0], x[n - 1], static_cast<double>(n - 1));
      end_knots(lower, m, x[0], x[n - 1], static_cast<double>(n - 1));
      return true;
    case Boundary::reflect_extrema:
      reflect_extrema(n, upper, M);
      reflect_extrema(n, lower, m);
      return true;
  }
  return true;
}

}  // namespace sift::hht::detail
