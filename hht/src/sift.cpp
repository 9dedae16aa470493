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

#include "numpy_sum.hpp"
#include "simd.hpp"

namespace sift::hht::detail {

Workspace::Workspace(std::size_t len, const EmdOptions& opts)
    : n(len), rule(extrema_rule(opts.convention)), h0(len) {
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
  terms.resize(4 * kBlock);
  sums.reserve(4);
  for (int k = 0; k < 4; ++k) sums.emplace_back(n);
}

namespace {

enum class PassKind { plain, sd, rilling, pyemd };

struct PassOut {
  double d2 = 0.0;    // sum of (h_new - h)^2 (sd: h - h_new, the same squares)
  double h2 = 0.0;    // sum of h^2 before the subtraction
  double new2 = 0.0;  // sum of h_new^2 (pyemd)
  double q2 = 0.0;    // sum of ((h_new - h) / h_new)^2 (pyemd)
  double hmax = -std::numeric_limits<double>::infinity();  // of h (pyemd)
  double hmin = std::numeric_limits<double>::infinity();
  std::size_t over1 = 0;
  std::size_t over2 = 0;
};

// The rules that accumulate sums (the Cauchy SD of emd 0.4 and MATLAB, PyEMD's check_imf):
// each block's sifted samples and the terms of its sums, elementwise (so the loops vectorise
// and every path gives the same bits), each quantity as its tool writes it: emd 0.4's
// proto - (proto - mean), PyEMD's imf_new - imf_old. The terms are then summed in numpy's
// order (NumpySumStream), as np.sum adds them.
[[gnu::always_inline]] inline void sd_terms_body(const double* __restrict u,
                                                 const double* __restrict l,
                                                 const double* __restrict h, double* __restrict out,
                                                 double* __restrict d2, double* __restrict h2,
                                                 std::size_t len) noexcept {
  for (std::size_t r = 0; r < len; ++r) {
    const double nv = h[r] - 0.5 * (u[r] + l[r]);
    out[r] = nv;
    const double d = h[r] - nv;
    d2[r] = d * d;
    h2[r] = h[r] * h[r];
  }
}

[[gnu::always_inline]] inline void pyemd_terms_body(const double* __restrict u,
                                                    const double* __restrict l,
                                                    const double* __restrict h,
                                                    double* __restrict out, double* __restrict t,
                                                    std::size_t len) noexcept {
  double* __restrict new2 = t;
  double* __restrict d2 = t + Workspace::kBlock;
  double* __restrict q2 = t + 2 * Workspace::kBlock;
  double* __restrict h2 = t + 3 * Workspace::kBlock;
  for (std::size_t r = 0; r < len; ++r) {
    const double nv = h[r] - 0.5 * (u[r] + l[r]);
    out[r] = nv;
    const double d = nv - h[r];
    const double q = d / nv;
    new2[r] = nv * nv;
    d2[r] = d * d;
    q2[r] = q * q;
    h2[r] = h[r] * h[r];
  }
}

// The largest and smallest of h[0..len) into hi and lo (max and min are exact in any order;
// MAXPD's x > y ? x : y is the scalar rule's).
void range_base(const double* h, std::size_t len, double& hi, double& lo) noexcept {
  std::size_t r = 0;
#if defined(__SSE2__)
  __m128d mx = _mm_set1_pd(hi), mn = _mm_set1_pd(lo);
  for (; r + 2 <= len; r += 2) {
    const __m128d v = _mm_loadu_pd(h + r);
    mx = _mm_max_pd(v, mx);
    mn = _mm_min_pd(v, mn);
  }
  double m2[2], n2[2];
  _mm_storeu_pd(m2, mx);
  _mm_storeu_pd(n2, mn);
  hi = std::max(m2[0], m2[1]);
  lo = std::min(n2[0], n2[1]);
#endif
  for (; r < len; ++r) {
    hi = h[r] > hi ? h[r] : hi;
    lo = h[r] < lo ? h[r] : lo;
  }
}

void sd_terms_base(const double* u, const double* l, const double* h, double* out, double* t,
                   std::size_t len) noexcept {
  sd_terms_body(u, l, h, out, t, t + Workspace::kBlock, len);
}
void pyemd_terms_base(const double* u, const double* l, const double* h, double* out, double* t,
                      std::size_t len) noexcept {
  pyemd_terms_body(u, l, h, out, t, len);
}

#if SIFT_HHT_X86_DISPATCH
__attribute__((target("avx2"))) void sd_terms_avx2(const double* u, const double* l,
                                                   const double* h, double* out, double* t,
                                                   std::size_t len) noexcept {
  sd_terms_body(u, l, h, out, t, t + Workspace::kBlock, len);
}
__attribute__((target("avx2"))) void pyemd_terms_avx2(const double* u, const double* l,
                                                      const double* h, double* out, double* t,
                                                      std::size_t len) noexcept {
  pyemd_terms_body(u, l, h, out, t, len);
}
__attribute__((target("avx2"))) void range_avx2(const double* h, std::size_t len, double& hi,
                                                double& lo) noexcept {
  __m256d mx = _mm256_set1_pd(hi), mn = _mm256_set1_pd(lo);
  std::size_t r = 0;
  for (; r + 4 <= len; r += 4) {
    const __m256d v = _mm256_loadu_pd(h + r);
    mx = _mm256_max_pd(v, mx);
    mn = _mm256_min_pd(v, mn);
  }
  double m4[4], n4[4];
  _mm256_storeu_pd(m4, mx);
  _mm256_storeu_pd(n4, mn);
  for (int q = 0; q < 4; ++q) {
    hi = std::max(hi, m4[q]);
    lo = std::min(lo, n4[q]);
  }
  range_base(h + r, len - r, hi, lo);
}
#endif

// The first sample of segment `next` (that is, the end of segment next - 1): ceil(t_next) for
// 1 <= next < segs, so that sample i is in the segment j with start(j) <= i < start(j + 1),
// i.e. the last knot t_j <= i (for integer i, t <= i exactly when ceil(t) <= i); the first
// segment reaches down to any sample and the last one up to any. Computed where it is needed, from
// the knot, rather than stored (one array less to write and read per sifting, which counts once the
// knots leave the caches).
// With right-closed segments (libeemd's evaluation) sample i is in the segment j with
// t_j < i <= t_{j+1}: segment `next` starts at floor(t_next) + 1.
inline std::ptrdiff_t segment_end(const double* t, std::size_t next, std::size_t segs,
                                  bool right_closed) noexcept {
  if (next >= segs) return std::numeric_limits<std::ptrdiff_t>::max();
  const double tj = t[next];  // |tj| < 2 n: mirrored knots stay within one length of the ends
  auto c = static_cast<std::ptrdiff_t>(tj);
  if (right_closed) {
    c -= static_cast<std::ptrdiff_t>(static_cast<double>(c) > tj);
    return c + 1;
  }
  c += static_cast<std::ptrdiff_t>(static_cast<double>(c) < tj);
  return c;
}

// The segment of sample 0.
std::size_t first_segment(const PiecewiseCubic& p) noexcept {
  const std::size_t segs = p.segments();
  std::size_t j0 = 0;
  while (segment_end(p.t(), j0 + 1, segs, p.right_closed()) <= 0) ++j0;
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
  const bool rc = p.right_closed();
  std::size_t j = seg;  // in a register, not through the reference, across segments
  std::ptrdiff_t i = b0;
  for (;;) {
    const std::ptrdiff_t end = segment_end(pt, j + 1, segs, rc);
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
  const bool rc = p.right_closed();
  std::size_t j = seg;
  const __m256d four = _mm256_set1_pd(4.0), half = _mm256_set1_pd(0.5);
  const __m256d ramp = _mm256_set_pd(3.0, 2.0, 1.0, 0.0);
  std::ptrdiff_t i = b0;
  for (;;) {
    const std::ptrdiff_t end = segment_end(pt, j + 1, segs, rc);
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
  const bool rc = p.right_closed();
  std::size_t j = seg;
  const __m512d eight = _mm512_set1_pd(8.0), half = _mm512_set1_pd(0.5);
  const __m512d ramp = _mm512_set_pd(7.0, 6.0, 5.0, 4.0, 3.0, 2.0, 1.0, 0.0);
  std::ptrdiff_t i = b0;
  for (;;) {
    const std::ptrdiff_t end = segment_end(pt, j + 1, segs, rc);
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

// Rilling's pass over one block: out = h - (u + l) / 2 and the counts of |mean| / amplitude
// above theta1 and theta2. Every element's operations are IEEE and the same on each path, and
// only counts accumulate, so the vector versions give the scalar version's results exactly.
struct RillingCounts {
  std::size_t over1 = 0, over2 = 0;
};
void rilling_block_base(const double* u, const double* l, const double* h, double* out,
                        std::size_t len, double theta1, double theta2, RillingCounts& c) noexcept {
  for (std::size_t r = 0; r < len; ++r) {
    const double mean = 0.5 * (u[r] + l[r]);
    out[r] = h[r] - mean;
    const double sx = std::abs(mean) / (0.5 * std::abs(u[r] - l[r]));
    c.over1 += static_cast<std::size_t>(sx > theta1);
    c.over2 += static_cast<std::size_t>(sx > theta2);
  }
}

#if SIFT_HHT_X86_DISPATCH
__attribute__((target("avx2"))) void rilling_block_avx2(const double* u, const double* l,
                                                        const double* h, double* out,
                                                        std::size_t len, double theta1,
                                                        double theta2, RillingCounts& c) noexcept {
  const __m256d half = _mm256_set1_pd(0.5);
  const __m256d sign = _mm256_set1_pd(-0.0);
  const __m256d t1 = _mm256_set1_pd(theta1), t2 = _mm256_set1_pd(theta2);
  std::size_t r = 0;
  std::size_t n1 = 0, n2 = 0;
  for (; r + 4 <= len; r += 4) {
    const __m256d uu = _mm256_loadu_pd(u + r), ll = _mm256_loadu_pd(l + r);
    const __m256d mean = _mm256_mul_pd(half, _mm256_add_pd(uu, ll));
    _mm256_storeu_pd(out + r, _mm256_sub_pd(_mm256_loadu_pd(h + r), mean));
    const __m256d amp = _mm256_mul_pd(half, _mm256_andnot_pd(sign, _mm256_sub_pd(uu, ll)));
    const __m256d sx = _mm256_div_pd(_mm256_andnot_pd(sign, mean), amp);
    n1 += static_cast<std::size_t>(__builtin_popcount(
        static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(sx, t1, _CMP_GT_OQ)))));
    n2 += static_cast<std::size_t>(__builtin_popcount(
        static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(sx, t2, _CMP_GT_OQ)))));
  }
  c.over1 += n1;
  c.over2 += n2;
  rilling_block_base(u + r, l + r, h + r, out + r, len - r, theta1, theta2, c);
}
#endif

using RillingFn = void (*)(const double*, const double*, const double*, double*, std::size_t,
                           double, double, RillingCounts&) noexcept;
using TermsFn = void (*)(const double*, const double*, const double*, double*, double*,
                         std::size_t) noexcept;
using RangeFn = void (*)(const double*, std::size_t, double&, double&) noexcept;

using EvalBlockFn = void (*)(const PiecewiseCubic&, std::size_t&, std::ptrdiff_t, std::ptrdiff_t,
                             double*, const double*, const double*) noexcept;
using CombineFn = void (*)(const double*, const double*, const double*, double*,
                           std::size_t) noexcept;

struct Kernels {
  EvalBlockFn eval = &eval_block_base<false>;
  EvalBlockFn eval_mean = &eval_block_base<true>;
  CombineFn combine = &combine_plain_base;
  RillingFn rilling = &rilling_block_base;
  TermsFn sd_terms = &sd_terms_base;
  TermsFn pyemd_terms = &pyemd_terms_base;
  RangeFn range = &range_base;
};

Kernels kernels() noexcept {
#if SIFT_HHT_X86_DISPATCH
  if (avx512_enabled()) {
    return {&eval_block_avx512<false>,
            &eval_block_avx512<true>,
            &combine_plain_avx2,
            &rilling_block_avx2,
            &sd_terms_avx2,
            &pyemd_terms_avx2,
            &range_avx2};
  }
  if (avx2_enabled()) {
    return {
        &eval_block_avx2<false>, &eval_block_avx2<true>, &combine_plain_avx2, &rilling_block_avx2,
        &sd_terms_avx2,          &pyemd_terms_avx2,      &range_avx2};
  }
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
  ExtremaScanner scanner(n, &eo, ws.rule);
  const Kernels kern = kernels();
  // A few-knot polynomial envelope (libeemd) is evaluated sample by sample (a few knots each).
  const bool newton = ws.upper_env.newton() || ws.lower_env.newton();
  std::size_t ju = newton ? 0 : first_segment(ws.upper_env);
  std::size_t jl = newton ? 0 : first_segment(ws.lower_env);
  double* ub = ws.upper_block.data();
  double* lb = ws.lower_block.data();
  double* terms = ws.terms.data();
  constexpr std::size_t kSums = kKind == PassKind::sd ? 2 : kKind == PassKind::pyemd ? 4 : 0;
  for (std::size_t k = 0; k < kSums; ++k) ws.sums[k].reset();
  PassOut o;
  for (std::size_t b0 = 0; b0 < n; b0 += Workspace::kBlock) {
    const std::size_t b1 = std::min(n, b0 + Workspace::kBlock);
    const std::size_t len = b1 - b0;
    const auto i0 = static_cast<std::ptrdiff_t>(b0), i1 = static_cast<std::ptrdiff_t>(b1);
    if (newton) {
      for (std::size_t r = 0; r < len; ++r) {
        const auto at = static_cast<double>(b0 + r);
        ub[r] = ws.upper_env(at);
        lb[r] = ws.lower_env(at);
      }
    } else {
      kern.eval(ws.upper_env, ju, i0, i1, ub, nullptr, nullptr);
      if (kKind == PassKind::plain && b1 + 8 <= n) {
        // The lower envelope straight into the output (h and out have the slack).
        kern.eval_mean(ws.lower_env, jl, i0, i1, out + b0, ub, h + b0);
        scanner.feed(out, b1);
        continue;
      }
      kern.eval(ws.lower_env, jl, i0, i1, lb, nullptr, nullptr);
    }
    if constexpr (kKind == PassKind::plain) {
      kern.combine(ub, lb, h + b0, out + b0, len);
    } else if constexpr (kKind == PassKind::rilling) {
      RillingCounts rc;
      kern.rilling(ub, lb, h + b0, out + b0, len, theta1, theta2, rc);
      o.over1 += rc.over1;
      o.over2 += rc.over2;
    } else {
      if constexpr (kKind == PassKind::sd) {
        kern.sd_terms(ub, lb, h + b0, out + b0, terms, len);
      } else {
        kern.pyemd_terms(ub, lb, h + b0, out + b0, terms, len);
        kern.range(h + b0, len, o.hmax, o.hmin);
      }
      for (std::size_t k = 0; k < kSums; ++k) ws.sums[k].feed(terms + k * Workspace::kBlock, len);
    }
    scanner.feed(out, b1);
  }
  counts = scanner.finish(out);
  if constexpr (kKind == PassKind::sd) {
    o.d2 = ws.sums[0].result();
    o.h2 = ws.sums[1].result();
  } else if constexpr (kKind == PassKind::pyemd) {
    o.new2 = ws.sums[0].result();
    o.d2 = ws.sums[1].result();
    o.q2 = ws.sums[2].result();
    o.h2 = ws.sums[3].result();
  }
  return o;
}

// Both envelopes of h from the extrema in pair ws.cur (counts c). False when the boundary
// cannot be built (emd.m's conventions), which ends the sifting.
bool build_envelopes(const double* h, Workspace& ws, const ExtremaCounts& c,
                     const EmdOptions& opts) {
  KnotBuffer& up = ws.upper[ws.cur];
  KnotBuffer& lo = ws.lower[ws.cur];
  if (opts.parabolic_extrema) {
    refine_parabolic(h, ws.n, up.interior_t(), up.interior_v(), c.maxima);
    refine_parabolic(h, ws.n, lo.interior_t(), lo.interior_v(), c.minima);
  }
  if (!add_boundary(h, ws.n, opts.boundary, opts.mirror_extrema, opts.convention, up, c.maxima, lo,
                    c.minima)) {
    return false;
  }
  Spline ku = opts.spline, kl = opts.spline;
  if (opts.convention == Convention::pyemd && opts.spline == Spline::not_a_knot) {
    // PyEMD's cubic_spline_3pts: three knots make a natural spline, not a parabola.
    if (up.count == 3) ku = Spline::natural;
    if (lo.count == 3) kl = Spline::natural;
  }
  if (opts.convention == Convention::libeemd) {
    // libeemd: fewer than four knots make GSL's interpolating polynomial, more its own spline.
    const auto one = [](PiecewiseCubic& env, Spline kind, const KnotBuffer& b) {
      if (b.count <= 3) {
        env.build_newton(b.knots_t(), b.knots_v(), b.count);
      } else if (kind == Spline::not_a_knot) {
        env.build_libeemd(b.knots_t(), b.knots_v(), b.count);
      } else {
        env.build(kind, b.knots_t(), b.knots_v(), b.count);
      }
    };
    if (up.count > 3 && lo.count > 3 && ku == Spline::not_a_knot && kl == Spline::not_a_knot) {
      PiecewiseCubic::build_libeemd_pair(ws.upper_env, up.knots_t(), up.knots_v(), up.count,
                                         ws.lower_env, lo.knots_t(), lo.knots_v(), lo.count);
    } else {
      one(ws.upper_env, ku, up);
      one(ws.lower_env, kl, lo);
    }
  } else if (ku == kl) {
    PiecewiseCubic::build_pair(ku, ws.upper_env, up.knots_t(), up.knots_v(), up.count, ws.lower_env,
                               lo.knots_t(), lo.knots_v(), lo.count);
  } else {
    ws.upper_env.build(ku, up.knots_t(), up.knots_v(), up.count);
    ws.lower_env.build(kl, lo.knots_t(), lo.knots_v(), lo.count);
  }
  return true;
}

inline std::size_t count_gap(const ExtremaCounts& c) noexcept {
  const std::size_t e = c.extrema(), z = c.zero_crossings;
  return e > z ? e - z : z - e;
}

inline std::size_t abs_diff(std::size_t a, std::size_t b) noexcept { return a > b ? a - b : b - a; }

// PyEMD's check_imf on the knots of h's envelopes (pair ws.cur) and the sums of the pass.
bool pyemd_check_imf(const Workspace& ws, const PassOut& p, const SiftingOptions& so) noexcept {
  const KnotBuffer& up = ws.upper[ws.cur];
  const KnotBuffer& lo = ws.lower[ws.cur];
  for (std::size_t i = 0; i < up.count; ++i) {
    if (up.knots_v()[i] < 0.0) return false;
  }
  for (std::size_t i = 0; i < lo.count; ++i) {
    if (lo.knots_v()[i] > 0.0) return false;
  }
  if (p.new2 < 1e-10) return false;
  if (p.d2 / (p.hmax - p.hmin) < so.svar_threshold) return true;
  if (p.q2 < so.sd_threshold) return true;
  return p.d2 / p.h2 < so.energy_ratio_threshold;
}

}  // namespace

ExtremaRule extrema_rule(Convention c) noexcept {
  switch (c) {
    case Convention::emdm:
      return ExtremaRule::emdm;
    case Convention::pyemd:
      return ExtremaRule::pyemd;
    case Convention::emd_package:
      return ExtremaRule::strict;
    case Convention::sift:
    case Convention::libeemd:
      break;
  }
  return ExtremaRule::sift;
}

bool siftable(const ExtremaCounts& c, const EmdOptions& opts) noexcept {
  switch (opts.convention) {
    case Convention::emd_package:
      return c.maxima >= 2 && c.minima >= 2;  // get_padded_extrema needs two of each
    case Convention::libeemd:
      // The end samples are knots of both envelopes: libeemd sifts whatever is left.
      if (opts.boundary == Boundary::linear_extrapolation || opts.boundary == Boundary::none) {
        return true;
      }
      break;
    case Convention::sift:
    case Convention::emdm:
    case Convention::pyemd:
      break;
  }
  return c.siftable();
}

ExtremaCounts scan_into(const double* x, Workspace& ws) noexcept {
  KnotBuffer& up = ws.upper[ws.cur];
  KnotBuffer& lo = ws.lower[ws.cur];
  return find_extrema(x, ws.n, {up.interior_t(), up.interior_v(), lo.interior_t(), lo.interior_v()},
                      ws.rule);
}

ExtremaCounts sift_once(const double* h, double* out, Workspace& ws, const ExtremaCounts& c,
                        const EmdOptions& opts) {
  (void)build_envelopes(h, ws, c, opts);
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
  if (!siftable(c, opts)) return res;
  res.extracted = true;

  // Ping-pong between the output and ws.h0; under the fixed rule the last sifting lands in
  // the output, which saves the final copy.
  const double* cur = r;
  const bool odd = so.rule != StopRule::fixed || so.fixed_siftings % 2 == 1;
  double* bufs[2] = {odd ? imf : ws.h0.data(), odd ? ws.h0.data() : imf};
  int which = 0;
  unsigned k = 0;
  unsigned s_run = 0;
  ExtremaCounts before;  // S-number: the counts one sifting earlier
  SiftStop why = SiftStop::max_siftings;
  for (;;) {
    if (!siftable(c, opts)) {
      why = SiftStop::few_extrema;
      break;
    }
    if (so.rule == StopRule::fix_h && k > 0) {
      s_run = count_gap(c) <= 1 ? s_run + 1 : 0;
      if (s_run >= so.s_number) {
        why = SiftStop::fix_h;
        break;
      }
    }
    if (so.rule == StopRule::s_number) {
      // libeemd 1.4.1: the counts of maxima, minima and zero crossings moved by at most one in
      // all since the last sifting, S times in a row, and then an IMF (the first sifting has
      // nothing to compare with).
      if (k > 0) {
        const std::size_t moved = abs_diff(c.maxima, before.maxima) +
                                  abs_diff(c.minima, before.minima) +
                                  abs_diff(c.zero_crossings, before.zero_crossings);
        s_run = moved <= 1 ? s_run + 1 : 0;
        if (s_run >= so.s_number && count_gap(c) <= 1) {
          why = SiftStop::s_number;
          break;
        }
      }
      before = c;
    }
    if (!build_envelopes(cur, ws, c, opts)) {
      why = SiftStop::few_extrema;  // emd.m: the envelope could not be built; cur is the IMF
      break;
    }
    double* next = bufs[which];
    bool stop_after = false;
    ExtremaCounts cn;
    switch (so.rule) {
      case StopRule::cauchy_sd: {
        const PassOut p = fused_pass<PassKind::sd>(cur, next, ws, 0.0, 0.0, cn);
        if (p.d2 / p.h2 < so.sd_threshold) {
          why = SiftStop::cauchy_sd;
          stop_after = true;
        }
        break;
      }
      case StopRule::rilling: {
        const PassOut p = fused_pass<PassKind::rilling>(cur, next, ws, so.theta1, so.theta2, cn);
        // emd.m: stop = ~((mean(sx > sd) > tol | any(sx > sd2)) ...) && ~(|nzm - nem| > 1)
        const bool small =
            !(static_cast<double>(p.over1) / static_cast<double>(n) > so.alpha || p.over2 > 0);
        if (small && count_gap(c) <= 1) {
          why = SiftStop::rilling;  // emd.m keeps the signal whose mean passed the test
        }
        break;
      }
      case StopRule::pyemd: {
        const PassOut p = fused_pass<PassKind::pyemd>(cur, next, ws, 0.0, 0.0, cn);
        if (pyemd_check_imf(ws, p, so) && count_gap(cn) < 2) {
          why = SiftStop::pyemd;
          stop_after = true;
        }
        break;
      }
      case StopRule::fixed:
      case StopRule::s_number:
      case StopRule::fix_h:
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
  if (max_imfs == 0) return auto_imf_count(n);
  // "Unlimited" still ends: a residue whose envelope mean is almost all of it (two tones of
  // very unequal amplitude, for one) can give IMF after IMF of nothing, each leaving the
  // residue as it was, without end (emd.m and PyEMD loop there too). Ten times the automatic
  // count is far beyond any decomposition that means something.
  const std::size_t hard = 10 * (auto_imf_count(n) + 1);
  return std::min(max_imfs, hard);
}

double sum_squares(const double* x, std::size_t n) noexcept {
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) s += x[i] * x[i];
  return s;
}

bool residue_ends(const double* r, std::size_t n, const EmdOptions& opts, double energy_x,
                  DecompositionStop& why) noexcept {
  if (opts.max_energy_ratio_db > 0.0) {
    const double er = sum_squares(r, n);
    if (er == 0.0 || energy_x > er * std::pow(10.0, opts.max_energy_ratio_db / 10.0)) {
      why = DecompositionStop::energy_ratio;
      return true;
    }
  }
  const bool power = opts.total_power_threshold > 0.0 && opts.convention != Convention::emd_package;
  if (opts.range_threshold > 0.0 || power) {
    // PyEMD's end_condition: max - min < range_thr, then sum |r| < total_power_thr.
    double hi = r[0], lo = r[0], l1 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      hi = std::max(hi, r[i]);
      lo = std::min(lo, r[i]);
      l1 += std::abs(r[i]);
    }
    if (hi - lo < opts.range_threshold || (power && l1 < opts.total_power_threshold)) {
      why = DecompositionStop::small_residue;
      return true;
    }
  }
  return false;
}

namespace {

// The residue after IMF number k (0-based), with its extrema found in the same pass (into pair
// ws.cur):
//   Sift, emd.m, libeemd: r -= imf;
//   PyEMD: r = x - np.sum(IMF, axis=0), which adds the IMFs in order: ((c0 + c1) + c2) ...;
//   emd 0.4: r = x - imf.sum(axis=1), numpy's row reduction: c0 + pairwise(c1, ..., ck).
ExtremaCounts next_residue(const double* x, double* r, std::size_t k, ImfSink& imfs, Workspace& ws,
                           Convention conv) {
  const std::size_t n = ws.n;
  KnotBuffer& up = ws.upper[ws.cur];
  KnotBuffer& lo = ws.lower[ws.cur];
  const ExtremaOut eo{up.interior_t(), up.interior_v(), lo.interior_t(), lo.interior_v()};
  ExtremaScanner scanner(n, &eo, ws.rule);
  const double* imf = imfs.column(k);
  const bool from_sum = conv == Convention::pyemd || conv == Convention::emd_package;
  if (from_sum && ws.imf_sum.size() != n) ws.imf_sum.assign(n, 0.0);
  double* acc = ws.imf_sum.data();
  std::vector<const double*> cols;
  if (conv == Convention::emd_package && k >= 8) {
    for (std::size_t j = 1; j <= k; ++j) cols.push_back(imfs.column(j));
  }
  const double* first = conv == Convention::emd_package ? imfs.column(0) : nullptr;
  for (std::size_t b0 = 0; b0 < n; b0 += Workspace::kBlock) {
    const std::size_t b1 = std::min(n, b0 + Workspace::kBlock);
    if (conv == Convention::pyemd) {
      for (std::size_t i = b0; i < b1; ++i) {
        acc[i] = k == 0 ? imf[i] : acc[i] + imf[i];
        r[i] = x[i] - acc[i];
      }
    } else if (conv == Convention::emd_package) {
      // acc holds pairwise(c1, ..., ck), 0 for k = 0: a running sum from 0 below eight terms.
      for (std::size_t i = b0; i < b1; ++i) {
        if (k == 0) {
          acc[i] = 0.0;
          r[i] = x[i] - first[i];
        } else {
          const auto at = [&cols, i](std::size_t j) { return cols[j][i]; };
          acc[i] = k < 8 ? acc[i] + imf[i] : numpy_pairwise(at, k);
          r[i] = x[i] - (first[i] + acc[i]);
        }
      }
    } else {
      for (std::size_t i = b0; i < b1; ++i) r[i] -= imf[i];
    }
    scanner.feed(r, b1);
  }
  return scanner.finish(r);
}

// PyEMD ends by dropping its last IMF when that IMF has at most two extrema (its "trend"); the
// residue is then x - the sum of the others.
void drop_pyemd_trend(const double* x, double* residual, std::size_t n, ImfSink& imfs,
                      std::vector<ImfStats>& stats) {
  if (stats.empty() || stats.back().maxima + stats.back().minima > 2) return;
  stats.pop_back();
  std::copy(x, x + n, residual);
  if (stats.empty()) return;
  std::vector<double> sum(imfs.column(0), imfs.column(0) + n);
  for (std::size_t k = 1; k < stats.size(); ++k) {
    const double* c = imfs.column(k);
    for (std::size_t i = 0; i < n; ++i) sum[i] += c[i];
  }
  for (std::size_t i = 0; i < n; ++i) residual[i] = x[i] - sum[i];
}

double max_abs(const double* x, std::size_t n) noexcept {
  double m = 0.0;
  for (std::size_t i = 0; i < n; ++i) m = std::max(m, std::abs(x[i]));
  return m;
}

}  // namespace

DecompositionStop decompose(const double* x, std::size_t n, std::size_t cap, const EmdOptions& opts,
                            Workspace& ws, ImfSink& imfs, double* residual,
                            std::vector<ImfStats>& stats) {
  std::copy(x, x + n, residual);
  stats.clear();
  if (n <= 3) return DecompositionStop::too_few_samples;
  const Convention conv = opts.convention;
  const double ex = opts.max_energy_ratio_db > 0.0 ? sum_squares(x, n) : 0.0;
  const double floor = opts.amplitude_floor > 0.0 ? opts.amplitude_floor * max_abs(x, n) : 0.0;
  ExtremaCounts next_counts;
  const ExtremaCounts* known = nullptr;  // extrema of the residue, if already found
  const auto finish = [&](DecompositionStop why) {
    if (conv == Convention::pyemd) drop_pyemd_trend(x, residual, n, imfs, stats);
    return why;
  };
  for (std::size_t k = 0;; ++k) {
    if (k >= cap) return finish(DecompositionStop::max_imfs);
    DecompositionStop why{};
    if (k > 0 && residue_ends(residual, n, opts, ex, why)) return finish(why);
    if (floor > 0.0 && max_abs(residual, n) < floor) {
      return finish(DecompositionStop::small_residue);  // emd.m: "too small amplitude"
    }
    double* imf = imfs.column(k);
    SiftResult s = sift_imf(residual, imf, ws, opts, known);
    if (!s.extracted) {
      if (conv != Convention::emd_package) return finish(DecompositionStop::few_extrema);
      // emd 0.4 returns the residue that has no envelopes as its last IMF, its trend.
      std::copy(residual, residual + n, imf);
      const ExtremaCounts c = known != nullptr ? *known : count_extrema(imf, n, ws.rule);
      s.stats = {.siftings = 0,
                 .stop = SiftStop::few_extrema,
                 .converged = true,
                 .maxima = c.maxima,
                 .minima = c.minima,
                 .zero_crossings = c.zero_crossings};
    } else if (conv == Convention::pyemd && s.stats.stop == SiftStop::few_extrema) {
      return finish(DecompositionStop::few_extrema);  // PyEMD drops a trend met mid-sifting
    }
    stats.push_back(s.stats);
    if (k + 1 < cap || conv == Convention::pyemd || conv == Convention::emd_package) {
      next_counts = next_residue(x, residual, k, imfs, ws, conv);
      known = &next_counts;
    } else {
      for (std::size_t i = 0; i < n; ++i) residual[i] -= imf[i];
    }
    if (conv == Convention::emd_package) {
      // get_next_imf's continue_flag (the sifting ran out of envelopes), then sift_thresh.
      if (s.stats.stop == SiftStop::few_extrema) return DecompositionStop::few_extrema;
      double l1 = 0.0;
      for (std::size_t i = 0; i < n; ++i) l1 += std::abs(imf[i]);
      if (l1 < opts.total_power_threshold) return DecompositionStop::small_residue;
    }
  }
}

}  // namespace sift::hht::detail
