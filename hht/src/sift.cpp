// SPDX-License-Identifier: GPL-2.0-or-later
// Sifting (Huang et al. 1998): h <- h - (upper + lower) / 2 until a stopping rule holds.
// Each sifting is two passes over the data and O(n) work:
//   1. the extrema search (extrema.cpp), branch-free;
//   2. one fused pass that evaluates both envelopes, subtracts their mean into the other
//      ping-pong buffer and accumulates what the stopping rule needs. The pass walks the knots
//      of both envelopes monotonically: the samples are cut where either envelope changes
//      segment, and inside each piece the coefficients stay in registers.
// Between the two passes the knots get their boundary extension and both splines are solved
// (O(number of extrema)).
#include "sift.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>

namespace sift::hht::detail {

Workspace::Workspace(std::size_t len, const EmdOptions& opts) : n(len), h0(len), h1(len) {
  const std::size_t room = boundary_room(opts.mirror_extrema);
  upper.reserve(n, room);
  lower.reserve(n, room);
  const std::size_t knots = n / 2 + 2 + 2 * room + 3;
  upper_env.reserve(knots);
  lower_env.reserve(knots);
}

namespace {

enum class PassKind { plain, sd, rilling };

struct PassOut {
  double mean2 = 0.0;  // sum of mean^2
  double h2 = 0.0;     // sum of h^2 before the subtraction
  std::size_t over1 = 0;
  std::size_t over2 = 0;
};

// First sample index >= the start of segment j + 1 (n if j is the last segment).
inline std::size_t segment_end(const PiecewiseCubic& p, std::size_t j, std::size_t n) noexcept {
  if (j + 1 >= p.segments()) return n;
  const double c = std::ceil(p.t()[j + 1]);
  if (c <= 0.0) return 0;
  if (c >= static_cast<double>(n)) return n;
  return static_cast<std::size_t>(c);
}

inline void advance(const PiecewiseCubic& p, std::size_t& j, double x) noexcept {
  const std::size_t segs = p.segments();
  const double* t = p.t();
  while (j + 1 < segs && t[j + 1] <= x) ++j;
}

// Per-sample work of the fused pass, shared by both evaluation strategies below (the same
// expressions in the same order, so both give bitwise the same result).
template <PassKind kKind>
inline void pass_sample(PassOut& o, double u, double l, double hv, double* out_i, double theta1,
                        double theta2) noexcept {
  const double mean = 0.5 * (u + l);
  *out_i = hv - mean;
  if constexpr (kKind == PassKind::sd) {
    o.mean2 += mean * mean;
    o.h2 += hv * hv;
  } else if constexpr (kKind == PassKind::rilling) {
    const double amp = 0.5 * std::abs(u - l);
    const double am = std::abs(mean);
    o.over1 += static_cast<std::size_t>(am > theta1 * amp);
    o.over2 += static_cast<std::size_t>(am > theta2 * amp);
  }
}

// Knots k >= 1 of p with t[k] <= 0 (the segment of sample 0); `k` is left at the first other.
inline std::size_t first_segment(const PiecewiseCubic& p, std::size_t& k) noexcept {
  const std::size_t segs = p.segments();
  const double* t = p.t();
  k = 1;
  while (k < segs && t[k] <= 0.0) ++k;
  return k - 1;
}

// Adds to cnt[i - b0] the knots k >= 1 of p with ceil(t[k]) == i, for i in [b0, b1): the
// knots from `k` on with t[k] <= b1 - 1 (all of them are > b0 - 1 >= -1 and, past the first
// block, > 0; in the first block first_segment left only t > 0). Sample i is then in segment
// (segment of b0 - 1) + cnt[0] + ... + cnt[i - b0], the same as advance() finds: for integer
// i, t <= i exactly when ceil(t) <= i.
inline void scatter_knots(const PiecewiseCubic& p, std::size_t& k, std::size_t b0, std::size_t b1,
                          std::uint32_t* cnt) noexcept {
  const std::size_t segs = p.segments();
  const double* t = p.t();
  const double lim = static_cast<double>(b1 - 1);
  for (; k < segs && t[k] <= lim; ++k) {
    const double tk = t[k];  // in (0, b1 - 1]
    const auto tr = static_cast<std::size_t>(tk);
    const std::size_t ceil_k = tr + static_cast<std::size_t>(static_cast<double>(tr) < tk);
    ++cnt[ceil_k - b0];
  }
}

// The fused pass for envelopes with short segments (noise-like IMFs, a few samples per
// segment), where subtract_mean's piece loop mispredicts at nearly every piece end. The
// samples go in blocks; each block first histograms the knot crossings, then walks the samples
// with segment indices from a running sum of the histogram and loads the coefficients per
// sample: no data-dependent branch.
template <PassKind kKind>
PassOut subtract_mean_dense(const PiecewiseCubic& up, const PiecewiseCubic& lo, const double* h,
                            double* out, std::size_t n, double theta1, double theta2) noexcept {
  constexpr std::size_t kBlock = 1024;
  std::uint32_t cu[kBlock], cl[kBlock];
  PassOut o;
  std::size_t ku = 0, kl = 0;
  std::size_t ju = first_segment(up, ku), jl = first_segment(lo, kl);
  const double *ut = up.t(), *ua = up.a(), *ub = up.b(), *uc = up.c(), *ud = up.d();
  const double *lt = lo.t(), *la = lo.a(), *lb = lo.b(), *lc = lo.c(), *ld = lo.d();
  for (std::size_t b0 = 0; b0 < n; b0 += kBlock) {
    const std::size_t b1 = std::min(n, b0 + kBlock);
    const std::size_t len = b1 - b0;
    std::fill(cu, cu + len, 0U);
    std::fill(cl, cl + len, 0U);
    scatter_knots(up, ku, b0, b1, cu);
    scatter_knots(lo, kl, b0, b1, cl);
    for (std::size_t r = 0; r < len; ++r) {
      ju += cu[r];
      jl += cl[r];
      const std::size_t i = b0 + r;
      const double x = static_cast<double>(i);
      const double su = x - ut[ju];
      const double sl = x - lt[jl];
      const double u = ua[ju] + su * (ub[ju] + su * (uc[ju] + su * ud[ju]));
      const double l = la[jl] + sl * (lb[jl] + sl * (lc[jl] + sl * ld[jl]));
      pass_sample<kKind>(o, u, l, h[i], out + i, theta1, theta2);
    }
  }
  return o;
}

template <PassKind kKind>
PassOut subtract_mean_sparse(const PiecewiseCubic& up, const PiecewiseCubic& lo, const double* h,
                             double* out, std::size_t n, double theta1, double theta2) noexcept {
  PassOut o;
  std::size_t ju = 0, jl = 0;
  advance(up, ju, 0.0);
  advance(lo, jl, 0.0);
  std::size_t i = 0;
  while (i < n) {
    const std::size_t end = std::min(segment_end(up, ju, n), segment_end(lo, jl, n));
    const double ut = up.t()[ju], ua = up.a()[ju], ub = up.b()[ju], uc = up.c()[ju],
                 ud = up.d()[ju];
    const double lt = lo.t()[jl], la = lo.a()[jl], lb = lo.b()[jl], lc = lo.c()[jl],
                 ld = lo.d()[jl];
    double x = static_cast<double>(i);
    for (; i < end; ++i, x += 1.0) {
      const double su = x - ut;
      const double sl = x - lt;
      const double u = ua + su * (ub + su * (uc + su * ud));
      const double l = la + sl * (lb + sl * (lc + sl * ld));
      pass_sample<kKind>(o, u, l, h[i], out + i, theta1, theta2);
    }
    advance(up, ju, x);
    advance(lo, jl, x);
  }
  return o;
}

// Both strategies give the same bits; the dense one wins once the segments average under
// about kDenseSamples samples.
template <PassKind kKind>
PassOut subtract_mean(const PiecewiseCubic& up, const PiecewiseCubic& lo, const double* h,
                      double* out, std::size_t n, double theta1, double theta2) noexcept {
  constexpr std::size_t kDenseSamples = 8;
  if (kDenseSamples * (up.segments() + lo.segments()) >= 2 * n) {
    return subtract_mean_dense<kKind>(up, lo, h, out, n, theta1, theta2);
  }
  return subtract_mean_sparse<kKind>(up, lo, h, out, n, theta1, theta2);
}

void build_envelopes(const double* h, Workspace& ws, const ExtremaCounts& c,
                     const EmdOptions& opts) {
  if (opts.parabolic_extrema) {
    refine_parabolic(h, ws.n, ws.upper.interior_t(), ws.upper.interior_v(), c.maxima);
    refine_parabolic(h, ws.n, ws.lower.interior_t(), ws.lower.interior_v(), c.minima);
  }
  add_boundary(h, ws.n, opts.boundary, opts.mirror_extrema, ws.upper, c.maxima, ws.lower, c.minima);
  PiecewiseCubic::build_pair(opts.spline, ws.upper_env, ws.upper.knots_t(), ws.upper.knots_v(),
                             ws.upper.count, ws.lower_env, ws.lower.knots_t(), ws.lower.knots_v(),
                             ws.lower.count);
}

ExtremaCounts scan(const double* h, Workspace& ws) noexcept {
  return find_extrema(
      h, ws.n,
      {ws.upper.interior_t(), ws.upper.interior_v(), ws.lower.interior_t(), ws.lower.interior_v()});
}

inline std::size_t count_gap(const ExtremaCounts& c) noexcept {
  const std::size_t e = c.extrema(), z = c.zero_crossings;
  return e > z ? e - z : z - e;
}

}  // namespace

SiftResult sift_imf(const double* r, double* imf, Workspace& ws, const EmdOptions& opts) {
  const std::size_t n = ws.n;
  const SiftingOptions& so = opts.sifting;
  SiftResult res;
  ExtremaCounts c = scan(r, ws);
  if (!c.siftable()) return res;
  res.extracted = true;

  const double* cur = r;
  double* bufs[2] = {ws.h0.data(), ws.h1.data()};
  int which = 0;
  unsigned k = 0;
  unsigned s_run = 0;
  bool counts_valid = true;  // c describes cur
  SiftStop why = SiftStop::max_siftings;
  for (;;) {
    if (!c.siftable()) {
      why = SiftStop::few_extrema;
      break;
    }
    if (so.rule == StopRule::s_number && k > 0) {
      s_run = count_gap(c) <= 1 ? s_run + 1 : 0;
      if (s_run >= so.s_number) {
        why = SiftStop::s_number;
        break;
      }
    }
    build_envelopes(cur, ws, c, opts);
    double* next = bufs[which];
    bool stop_after = false;
    switch (so.rule) {
      case StopRule::cauchy_sd: {
        const PassOut p =
            subtract_mean<PassKind::sd>(ws.upper_env, ws.lower_env, cur, next, n, 0.0, 0.0);
        const double sd = p.h2 > 0.0 ? p.mean2 / p.h2 : 0.0;
        if (sd < so.sd_threshold) {
          why = SiftStop::cauchy_sd;
          stop_after = true;
        }
        break;
      }
      case StopRule::rilling: {
        const PassOut p = subtract_mean<PassKind::rilling>(ws.upper_env, ws.lower_env, cur, next, n,
                                                           so.theta1, so.theta2);
        if (static_cast<double>(p.over1) <= so.alpha * static_cast<double>(n) && p.over2 == 0) {
          why = SiftStop::rilling;  // emd.m keeps the signal whose mean passed the test
        }
        break;
      }
      case StopRule::fixed:
      case StopRule::s_number:
        subtract_mean<PassKind::plain>(ws.upper_env, ws.lower_env, cur, next, n, 0.0, 0.0);
        break;
    }
    if (why == SiftStop::rilling) break;
    cur = next;
    which ^= 1;
    ++k;
    counts_valid = false;
    if (stop_after) break;
    if (so.rule == StopRule::fixed && k >= so.fixed_siftings) {
      why = SiftStop::fixed;
      break;
    }
    if (k >= so.max_siftings) {
      why = SiftStop::max_siftings;
      break;
    }
    c = scan(cur, ws);
    counts_valid = true;
  }
  std::copy(cur, cur + n, imf);
  if (!counts_valid) c = count_extrema(imf, n);
  res.stats.siftings = k;
  res.stats.stop = why;
  res.stats.converged = why != SiftStop::max_siftings;
  res.stats.maxima = c.maxima;
  res.stats.minima = c.minima;
  res.stats.zero_crossings = c.zero_crossings;
  return res;
}

std::size_t auto_imf_count(std::size_t n) noexcept {
  if (n <= 3) return 0;
  std::size_t l = 0;
  while ((n >> (l + 1)) != 0) ++l;  // floor(log2 n)
  return l - 1;
}

std::size_t imf_cap(std::size_t n, std::size_t max_imfs) noexcept {
  if (n <= 3) return 0;
  return max_imfs == 0 ? auto_imf_count(n) : max_imfs;
}

double sum_squares(const double* x, std::size_t n) noexcept {
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) s += x[i] * x[i];
  return s;
}

bool residue_ends(const double* r, std::size_t n, const EmdOptions& opts, double energy_x,
                  DecompositionStop& why) noexcept {
  if (opts.max_energy_ratio_db <= 0.0) return false;
  const double er = sum_squares(r, n);
  if (er == 0.0 || energy_x > er * std::pow(10.0, opts.max_energy_ratio_db / 10.0)) {
    why = DecompositionStop::energy_ratio;
    return true;
  }
  return false;
}

DecompositionStop decompose(const double* x, std::size_t n, std::size_t cap, const EmdOptions& opts,
                            Workspace& ws, std::vector<double>& imfs, double* residual,
                            std::vector<ImfStats>& stats) {
  std::copy(x, x + n, residual);
  imfs.clear();
  stats.clear();
  if (n <= 3) return DecompositionStop::too_few_samples;
  const double ex = opts.max_energy_ratio_db > 0.0 ? sum_squares(x, n) : 0.0;
  for (std::size_t k = 0;; ++k) {
    if (k >= cap) return DecompositionStop::max_imfs;
    DecompositionStop why{};
    if (k > 0 && residue_ends(residual, n, opts, ex, why)) return why;
    imfs.resize((k + 1) * n);
    double* imf = imfs.data() + k * n;
    const SiftResult s = sift_imf(residual, imf, ws, opts);
    if (!s.extracted) {
      imfs.resize(k * n);
      return DecompositionStop::few_extrema;
    }
    for (std::size_t i = 0; i < n; ++i) residual[i] -= imf[i];
    stats.push_back(s.stats);
  }
}

}  // namespace sift::hht::detail
