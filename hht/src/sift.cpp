// SPDX-License-Identifier: GPL-2.0-or-later
// Sifting (Huang et al. 1998): h <- h - (upper + lower) / 2 until a stopping rule holds.
// Each sifting is one pass over the data plus O(number of extrema) knot work:
//   - before the pass, the extrema of h (found by the previous pass) get their boundary knots
//     and both splines are solved;
//   - the pass goes through the samples in blocks of Workspace::kBlock. For each block it
//     evaluates each envelope segment by segment (the first sample of every segment is
//     precomputed from its knot, so there is no per-sample search: a segment writes eight
//     samples from its first one, then four at a time, and the next segment overwrites
//     whatever ran past its end): the upper envelope into a small buffer, the lower one
//     straight into h - (upper + lower) / 2 under the plain rules (into a second buffer, then
//     combined with what the rule accumulates, under the others, and at the very end), and
//     finally feeds the block just written to the extrema search of the next
//     sifting (ExtremaScanner, bit masks 64 samples at a time) while it is still in L1.
// The arithmetic per sample is exactly that of evaluating each envelope's cubic at the sample
// (x - t_j, Horner from the highest coefficient) and subtracting the mean, so the result does
// not depend on the blocking (tested against a sample-by-sample reference).
#include "sift.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>

#include "simd.hpp"

namespace sift::hht::detail {

Workspace::Workspace(std::size_t len, const EmdOptions& opts) : n(len), h0(len) {
  const std::size_t room = boundary_room(opts.mirror_extrema);
  for (int p = 0; p < 2; ++p) {
    upper[p].reserve(n, room);
    lower[p].reserve(n, room);
  }
  const std::size_t knots = n / 2 + 2 + 2 * room + 3;
  upper_env.reserve(knots);
  lower_env.reserve(knots);
  upper_block.resize(kBlock + 8);
  lower_block.resize(kBlock + 8);
}

namespace {

enum class PassKind { plain, sd, rilling };

struct PassOut {
  double mean2 = 0.0;  // sum of mean^2
  double h2 = 0.0;     // sum of h^2 before the subtraction
  std::size_t over1 = 0;
  std::size_t over2 = 0;
};

// Per-sample work of the pass for the rules that accumulate (kept scalar and in sample order,
// so that the sums are those of a plain loop).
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

// The first sample of segment `next` (that is, the end of segment next - 1): ceil(t_next) for
// 1 <= next < segs, so that sample i is in the segment j with start(j) <= i < start(j + 1),
// i.e. the last knot t_j <= i (for integer i, t <= i exactly when ceil(t) <= i); the first
// segment reaches down to any sample and the last one up to any. Computed where it is needed, from
// the knot, rather than stored (one array less to write and read per sifting, which counts once the
// knots leave the caches).
inline std::ptrdiff_t segment_end(const double* t, std::size_t next, std::size_t segs) noexcept {
  if (next >= segs) return std::numeric_limits<std::ptrdiff_t>::max();
  const double tj = t[next];  // |tj| < 2 n: mirrored knots stay within one length of the ends
  auto c = static_cast<std::ptrdiff_t>(tj);
  c += static_cast<std::ptrdiff_t>(static_cast<double>(c) < tj);
  return c;
}

// The segment of sample 0.
std::size_t first_segment(const PiecewiseCubic& p) noexcept {
  const std::size_t segs = p.segments();
  std::size_t j0 = 0;
  while (segment_end(p.t(), j0 + 1, segs) <= 0) ++j0;
  return j0;
}

// Envelope p at samples [b0, b1). Without kMean, into buf[0 .. b1 - b0); with kMean, the
// sifted samples h[o] - (u[o] + p(b0 + o)) / 2 into buf[o] (buf, u and h indexed from the
// block start). Every segment writes at least 8 samples from its first one and then 4 at a
// time until its end, so buf, u and h need 7 entries of slack past b1 - b0; the next segment
// overwrites what ran past the end. Short segments (the first IMFs of noise-like signals)
// thus take no data-dependent branch. `seg` is the segment of sample b0 on entry and that of
// sample b1 on return (or a segment before it that ends at b1, which the next call steps over).
template <bool kMean>
void eval_block_base(const PiecewiseCubic& p, std::size_t& seg, std::ptrdiff_t b0,
                     std::ptrdiff_t b1, double* buf, const double* u, const double* h) noexcept {
  const double *pt = p.t(), *pa = p.a(), *pb = p.b(), *pc = p.c(), *pd = p.d();
  const std::size_t segs = p.segments();
  std::size_t j = seg;  // in a register, not through the reference, across segments
  std::ptrdiff_t i = b0;
  for (;;) {
    const std::ptrdiff_t end = segment_end(pt, j + 1, segs);
    const std::ptrdiff_t lim = std::min(end, b1);
    std::ptrdiff_t o = i - b0;
#if defined(__SSE2__)
    const __m128d t = _mm_set1_pd(pt[j]), a = _mm_set1_pd(pa[j]), b = _mm_set1_pd(pb[j]),
                  c = _mm_set1_pd(pc[j]), d = _mm_set1_pd(pd[j]);
    const __m128d two = _mm_set1_pd(2.0), half = _mm_set1_pd(0.5);
    __m128d x = _mm_add_pd(_mm_set1_pd(static_cast<double>(i)), _mm_set_pd(1.0, 0.0));
    const auto put = [&](std::ptrdiff_t at, __m128d xs) noexcept {
      const __m128d s = _mm_sub_pd(xs, t);
      const __m128d y = _mm_add_pd(
          a, _mm_mul_pd(s, _mm_add_pd(b, _mm_mul_pd(s, _mm_add_pd(c, _mm_mul_pd(s, d))))));
      if constexpr (kMean) {
        const __m128d mean = _mm_mul_pd(half, _mm_add_pd(_mm_loadu_pd(u + at), y));
        _mm_storeu_pd(buf + at, _mm_sub_pd(_mm_loadu_pd(h + at), mean));
      } else {
        _mm_storeu_pd(buf + at, y);
      }
    };
    put(o, x);
    x = _mm_add_pd(x, two);
    put(o + 2, x);
    x = _mm_add_pd(x, two);
    put(o + 4, x);
    x = _mm_add_pd(x, two);
    put(o + 6, x);
    x = _mm_add_pd(x, two);
    o += 8;
    i += 8;
    while (i < lim) {
      put(o, x);
      x = _mm_add_pd(x, two);
      put(o + 2, x);
      x = _mm_add_pd(x, two);
      o += 4;
      i += 4;
    }
#else
    const double t = pt[j], a = pa[j], b = pb[j], c = pc[j], d = pd[j];
    const std::ptrdiff_t stop = i + 8 > lim ? i + 8 : lim;
    for (; i < stop; ++i, ++o) {
      const double s = static_cast<double>(i) - t;
      const double y = a + s * (b + s * (c + s * d));
      buf[o] = kMean ? h[o] - 0.5 * (u[o] + y) : y;
    }
#endif
    if (end > b1) break;  // segment j goes on into the next block
    i = end;
    ++j;
    if (i >= b1) break;
  }
  seg = j;
}

// out[i] = h[i] - (u[i] + l[i]) / 2 over one block (u, l indexed from the block start).
void combine_plain_base(const double* u, const double* l, const double* h, double* out,
                        std::size_t len) noexcept {
  std::size_t r = 0;
#if defined(__SSE2__)
  const __m128d half = _mm_set1_pd(0.5);
  for (; r + 2 <= len; r += 2) {
    const __m128d mean = _mm_mul_pd(half, _mm_add_pd(_mm_loadu_pd(u + r), _mm_loadu_pd(l + r)));
    _mm_storeu_pd(out + r, _mm_sub_pd(_mm_loadu_pd(h + r), mean));
  }
#endif
  for (; r < len; ++r) out[r] = h[r] - 0.5 * (u[r] + l[r]);
}

#if SIFT_HHT_X86_DISPATCH
// The same two kernels on 4-wide AVX2 vectors, for CPUs that have them. Only IEEE additions,
// subtractions and multiplications (no FMA), in the same order: the bits are those of the
// SSE2 and scalar versions.
template <bool kMean>
__attribute__((target("avx2"))) void eval_block_avx2(const PiecewiseCubic& p, std::size_t& seg,
                                                     std::ptrdiff_t b0, std::ptrdiff_t b1,
                                                     double* buf, const double* u,
                                                     const double* h) noexcept {
  const double *pt = p.t(), *pa = p.a(), *pb = p.b(), *pc = p.c(), *pd = p.d();
  const std::size_t segs = p.segments();
  std::size_t j = seg;
  const __m256d four = _mm256_set1_pd(4.0), half = _mm256_set1_pd(0.5);
  const __m256d ramp = _mm256_set_pd(3.0, 2.0, 1.0, 0.0);
  std::ptrdiff_t i = b0;
  for (;;) {
    const std::ptrdiff_t end = segment_end(pt, j + 1, segs);
    const std::ptrdiff_t lim = std::min(end, b1);
    std::ptrdiff_t o = i - b0;
    const __m256d t = _mm256_broadcast_sd(pt + j), a = _mm256_broadcast_sd(pa + j),
                  b = _mm256_broadcast_sd(pb + j), c = _mm256_broadcast_sd(pc + j),
                  d = _mm256_broadcast_sd(pd + j);
    __m256d x = _mm256_add_pd(_mm256_set1_pd(static_cast<double>(i)), ramp);
    const auto put = [&](std::ptrdiff_t at, __m256d xs) __attribute__((target("avx2"))) {
      const __m256d s = _mm256_sub_pd(xs, t);
      const __m256d y = _mm256_add_pd(
          a, _mm256_mul_pd(
                 s, _mm256_add_pd(b, _mm256_mul_pd(s, _mm256_add_pd(c, _mm256_mul_pd(s, d))))));
      if constexpr (kMean) {
        const __m256d mean = _mm256_mul_pd(half, _mm256_add_pd(_mm256_loadu_pd(u + at), y));
        _mm256_storeu_pd(buf + at, _mm256_sub_pd(_mm256_loadu_pd(h + at), mean));
      } else {
        _mm256_storeu_pd(buf + at, y);
      }
    };
    put(o, x);
    x = _mm256_add_pd(x, four);
    put(o + 4, x);
    x = _mm256_add_pd(x, four);
    o += 8;
    i += 8;
    while (i < lim) {
      put(o, x);
      x = _mm256_add_pd(x, four);
      o += 4;
      i += 4;
    }
    if (end > b1) break;
    i = end;
    ++j;
    if (i >= b1) break;
  }
  seg = j;
}

// The same kernel on 8-wide AVX-512 vectors: a segment's first 8 samples are one vector
// (the short segments of the first IMFs are most of the envelope work), then 8 at a time.
// Slack and bits as for the AVX2 version.
template <bool kMean>
__attribute__((target("avx512f"))) void eval_block_avx512(const PiecewiseCubic& p, std::size_t& seg,
                                                          std::ptrdiff_t b0, std::ptrdiff_t b1,
                                                          double* buf, const double* u,
                                                          const double* h) noexcept {
  const double *pt = p.t(), *pa = p.a(), *pb = p.b(), *pc = p.c(), *pd = p.d();
  const std::size_t segs = p.segments();
  std::size_t j = seg;
  const __m512d eight = _mm512_set1_pd(8.0), half = _mm512_set1_pd(0.5);
  const __m512d ramp = _mm512_set_pd(7.0, 6.0, 5.0, 4.0, 3.0, 2.0, 1.0, 0.0);
  std::ptrdiff_t i = b0;
  for (;;) {
    const std::ptrdiff_t end = segment_end(pt, j + 1, segs);
    const std::ptrdiff_t lim = std::min(end, b1);
    std::ptrdiff_t o = i - b0;
    const __m512d t = _mm512_set1_pd(pt[j]), a = _mm512_set1_pd(pa[j]), b = _mm512_set1_pd(pb[j]),
                  c = _mm512_set1_pd(pc[j]), d = _mm512_set1_pd(pd[j]);
    __m512d x = _mm512_add_pd(_mm512_set1_pd(static_cast<double>(i)), ramp);
    do {
      const __m512d s = _mm512_sub_pd(x, t);
      const __m512d y = _mm512_add_pd(
          a, _mm512_mul_pd(
                 s, _mm512_add_pd(b, _mm512_mul_pd(s, _mm512_add_pd(c, _mm512_mul_pd(s, d))))));
      if constexpr (kMean) {
        const __m512d mean = _mm512_mul_pd(half, _mm512_add_pd(_mm512_loadu_pd(u + o), y));
        _mm512_storeu_pd(buf + o, _mm512_sub_pd(_mm512_loadu_pd(h + o), mean));
      } else {
        _mm512_storeu_pd(buf + o, y);
      }
      x = _mm512_add_pd(x, eight);
      o += 8;
      i += 8;
    } while (i < lim);
    if (end > b1) break;
    i = end;
    ++j;
    if (i >= b1) break;
  }
  seg = j;
}

__attribute__((target("avx2"))) void combine_plain_avx2(const double* u, const double* l,
                                                        const double* h, double* out,
                                                        std::size_t len) noexcept {
  const __m256d half = _mm256_set1_pd(0.5);
  std::size_t r = 0;
  for (; r + 4 <= len; r += 4) {
    const __m256d mean =
        _mm256_mul_pd(half, _mm256_add_pd(_mm256_loadu_pd(u + r), _mm256_loadu_pd(l + r)));
    _mm256_storeu_pd(out + r, _mm256_sub_pd(_mm256_loadu_pd(h + r), mean));
  }
  for (; r < len; ++r) out[r] = h[r] - 0.5 * (u[r] + l[r]);
}
#endif

using EvalBlockFn = void (*)(const PiecewiseCubic&, std::size_t&, std::ptrdiff_t, std::ptrdiff_t,
                             double*, const double*, const double*) noexcept;
using CombineFn = void (*)(const double*, const double*, const double*, double*,
                           std::size_t) noexcept;

struct Kernels {
  EvalBlockFn eval = &eval_block_base<false>;
  EvalBlockFn eval_mean = &eval_block_base<true>;
  CombineFn combine = &combine_plain_base;
};

Kernels kernels() noexcept {
#if SIFT_HHT_X86_DISPATCH
  if (avx512_enabled()) {
    return {&eval_block_avx512<false>, &eval_block_avx512<true>, &combine_plain_avx2};
  }
  if (avx2_enabled()) return {&eval_block_avx2<false>, &eval_block_avx2<true>, &combine_plain_avx2};
#endif
  return {};
}

// The fused pass: envelopes of ws (built from pair ws.cur), h -> out, and the extrema of out
// into pair 1 - ws.cur. Returns the rule's sums; `counts` receives the extrema counts of out.
template <PassKind kKind>
PassOut fused_pass(const double* h, double* out, Workspace& ws, double theta1, double theta2,
                   ExtremaCounts& counts) noexcept {
  const std::size_t n = ws.n;
  KnotBuffer& nu = ws.upper[ws.cur ^ 1U];
  KnotBuffer& nl = ws.lower[ws.cur ^ 1U];
  const ExtremaOut eo{nu.interior_t(), nu.interior_v(), nl.interior_t(), nl.interior_v()};
  ExtremaScanner scanner(n, &eo);
  const Kernels kern = kernels();
  std::size_t ju = first_segment(ws.upper_env);
  std::size_t jl = first_segment(ws.lower_env);
  double* ub = ws.upper_block.data();
  double* lb = ws.lower_block.data();
  PassOut o;
  for (std::size_t b0 = 0; b0 < n; b0 += Workspace::kBlock) {
    const std::size_t b1 = std::min(n, b0 + Workspace::kBlock);
    const std::size_t len = b1 - b0;
    const auto i0 = static_cast<std::ptrdiff_t>(b0), i1 = static_cast<std::ptrdiff_t>(b1);
    kern.eval(ws.upper_env, ju, i0, i1, ub, nullptr, nullptr);
    if (kKind == PassKind::plain && b1 + 8 <= n) {
      // The lower envelope straight into the output (h and out have the slack).
      kern.eval_mean(ws.lower_env, jl, i0, i1, out + b0, ub, h + b0);
      scanner.feed(out, b1);
      continue;
    }
    kern.eval(ws.lower_env, jl, i0, i1, lb, nullptr, nullptr);
    if constexpr (kKind == PassKind::plain) {
      kern.combine(ub, lb, h + b0, out + b0, len);
    } else {
      for (std::size_t r = 0; r < len; ++r) {
        pass_sample<kKind>(o, ub[r], lb[r], h[b0 + r], out + b0 + r, theta1, theta2);
      }
    }
    scanner.feed(out, b1);
  }
  counts = scanner.finish(out);
  return o;
}

void build_envelopes(const double* h, Workspace& ws, const ExtremaCounts& c,
                     const EmdOptions& opts) {
  KnotBuffer& up = ws.upper[ws.cur];
  KnotBuffer& lo = ws.lower[ws.cur];
  if (opts.parabolic_extrema) {
    refine_parabolic(h, ws.n, up.interior_t(), up.interior_v(), c.maxima);
    refine_parabolic(h, ws.n, lo.interior_t(), lo.interior_v(), c.minima);
  }
  add_boundary(h, ws.n, opts.boundary, opts.mirror_extrema, up, c.maxima, lo, c.minima);
  PiecewiseCubic::build_pair(opts.spline, ws.upper_env, up.knots_t(), up.knots_v(), up.count,
                             ws.lower_env, lo.knots_t(), lo.knots_v(), lo.count);
}

inline std::size_t count_gap(const ExtremaCounts& c) noexcept {
  const std::size_t e = c.extrema(), z = c.zero_crossings;
  return e > z ? e - z : z - e;
}

}  // namespace

ExtremaCounts scan_into(const double* x, Workspace& ws) noexcept {
  KnotBuffer& up = ws.upper[ws.cur];
  KnotBuffer& lo = ws.lower[ws.cur];
  return find_extrema(x, ws.n,
                      {up.interior_t(), up.interior_v(), lo.interior_t(), lo.interior_v()});
}

ExtremaCounts sift_once(const double* h, double* out, Workspace& ws, const ExtremaCounts& c,
                        const EmdOptions& opts) {
  build_envelopes(h, ws, c, opts);
  ExtremaCounts next;
  fused_pass<PassKind::plain>(h, out, ws, 0.0, 0.0, next);
  return next;
}

SiftResult sift_imf(const double* r, double* imf, Workspace& ws, const EmdOptions& opts,
                    const ExtremaCounts* known) {
  const std::size_t n = ws.n;
  const SiftingOptions& so = opts.sifting;
  SiftResult res;
  ExtremaCounts c = known != nullptr ? *known : scan_into(r, ws);
  if (!c.siftable()) return res;
  res.extracted = true;

  // Ping-pong between the output and ws.h0; under the fixed rule the last sifting lands in
  // the output, which saves the final copy.
  const double* cur = r;
  const bool odd = so.rule != StopRule::fixed || so.fixed_siftings % 2 == 1;
  double* bufs[2] = {odd ? imf : ws.h0.data(), odd ? ws.h0.data() : imf};
  int which = 0;
  unsigned k = 0;
  unsigned s_run = 0;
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
    ExtremaCounts cn;
    switch (so.rule) {
      case StopRule::cauchy_sd: {
        const PassOut p = fused_pass<PassKind::sd>(cur, next, ws, 0.0, 0.0, cn);
        const double sd = p.h2 > 0.0 ? p.mean2 / p.h2 : 0.0;
        if (sd < so.sd_threshold) {
          why = SiftStop::cauchy_sd;
          stop_after = true;
        }
        break;
      }
      case StopRule::rilling: {
        const PassOut p = fused_pass<PassKind::rilling>(cur, next, ws, so.theta1, so.theta2, cn);
        if (static_cast<double>(p.over1) <= so.alpha * static_cast<double>(n) && p.over2 == 0) {
          why = SiftStop::rilling;  // emd.m keeps the signal whose mean passed the test
        }
        break;
      }
      case StopRule::fixed:
      case StopRule::s_number:
        fused_pass<PassKind::plain>(cur, next, ws, 0.0, 0.0, cn);
        break;
    }
    if (why == SiftStop::rilling) break;  // cur and c stay
    cur = next;
    c = cn;
    ws.cur ^= 1U;
    which ^= 1;
    ++k;
    if (stop_after) break;
    if (so.rule == StopRule::fixed && k >= so.fixed_siftings) {
      why = SiftStop::fixed;
      break;
    }
    if (k >= so.max_siftings) {
      why = SiftStop::max_siftings;
      break;
    }
  }
  if (cur != imf) std::copy(cur, cur + n, imf);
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

namespace {

// r -= imf, with the extrema of the new r found in the same pass (into pair ws.cur).
ExtremaCounts subtract_and_scan(double* r, const double* imf, Workspace& ws) noexcept {
  const std::size_t n = ws.n;
  KnotBuffer& up = ws.upper[ws.cur];
  KnotBuffer& lo = ws.lower[ws.cur];
  const ExtremaOut eo{up.interior_t(), up.interior_v(), lo.interior_t(), lo.interior_v()};
  ExtremaScanner scanner(n, &eo);
  for (std::size_t b0 = 0; b0 < n; b0 += Workspace::kBlock) {
    const std::size_t b1 = std::min(n, b0 + Workspace::kBlock);
    for (std::size_t i = b0; i < b1; ++i) r[i] -= imf[i];
    scanner.feed(r, b1);
  }
  return scanner.finish(r);
}

}  // namespace

DecompositionStop decompose(const double* x, std::size_t n, std::size_t cap, const EmdOptions& opts,
                            Workspace& ws, ImfSink& imfs, double* residual,
                            std::vector<ImfStats>& stats) {
  std::copy(x, x + n, residual);
  stats.clear();
  if (n <= 3) return DecompositionStop::too_few_samples;
  const double ex = opts.max_energy_ratio_db > 0.0 ? sum_squares(x, n) : 0.0;
  ExtremaCounts next_counts;
  const ExtremaCounts* known = nullptr;  // extrema of the residue, if already found
  for (std::size_t k = 0;; ++k) {
    if (k >= cap) return DecompositionStop::max_imfs;
    DecompositionStop why{};
    if (k > 0 && residue_ends(residual, n, opts, ex, why)) return why;
    double* imf = imfs.column(k);
    const SiftResult s = sift_imf(residual, imf, ws, opts, known);
    if (!s.extracted) return DecompositionStop::few_extrema;
    if (k + 1 < cap) {
      next_counts = subtract_and_scan(residual, imf, ws);
      known = &next_counts;
    } else {
      for (std::size_t i = 0; i < n; ++i) residual[i] -= imf[i];
    }
    stats.push_back(s.stats);
  }
}

}  // namespace sift::hht::detail
