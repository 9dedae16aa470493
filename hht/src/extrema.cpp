// SPDX-License-Identifier: GPL-2.0-or-later
// Extrema search.
//
// General scan: the loop carries the sign of the last non-zero first difference and the start
// of the current flat run. A change of that sign closes a run that is a maximum (+ to -) or a
// minimum (- to +), located at the run's middle.
//
// Fast path, for signals with no two equal neighbours and no exact zero (white noise, and
// every sifted candidate in practice): the samples go in words of 64. For each word, SSE2
// compares give three bit masks, P (x[i + 1] > x[i]), S (x[i] < 0) and whether any difference
// or sample is zero. A maximum at i is then bit i of (P << 1) & ~P, a minimum bit i of
// (~P << 1) & P, a zero crossing bit i of S ^ (S << 1), each with the bit carried over from the
// previous word. The extrema are written by walking the set bits: the work per word is a fixed
// sequence of vector operations plus a few instructions per extremum, with no data-dependent
// branch per sample. A word with a zero difference or sample makes the whole search fall back
// to the general scan, which agrees with the fast path wherever both apply.
#include "extrema.hpp"

#include <bit>
#include <cmath>

#include "sift/hht/extrema.hpp"
#include "simd.hpp"

namespace sift::hht::detail {
namespace {

inline int sign_of(double v) noexcept {
  return static_cast<int>(v > 0.0) - static_cast<int>(v < 0.0);
}

// Bits of one full word starting at x (reads x[0..64]).
struct WordBits {
  std::uint64_t p;  // bit k: x[k + 1] - x[k] > 0
  std::uint64_t s;  // bit k: x[k] < 0 (sign bit; zeros are reported in `special`)
  bool special;     // some x[k + 1] - x[k] or x[k] is zero, k < 64
};

WordBits word_bits_base(const double* x) noexcept {
#if defined(__SSE2__)
  const __m128d zero = _mm_setzero_pd();
  std::uint64_t p = 0, s = 0;
  __m128d z = zero;
#pragma GCC unroll 32
  for (int k = 0; k < 64; k += 2) {
    const __m128d a = _mm_loadu_pd(x + k);
    const __m128d d = _mm_sub_pd(_mm_loadu_pd(x + k + 1), a);
    p |= static_cast<std::uint64_t>(_mm_movemask_pd(_mm_cmpgt_pd(d, zero))) << k;
    s |= static_cast<std::uint64_t>(_mm_movemask_pd(a)) << k;
    z = _mm_or_pd(z, _mm_or_pd(_mm_cmpeq_pd(d, zero), _mm_cmpeq_pd(a, zero)));
  }
  return {p, s, _mm_movemask_pd(z) != 0};
#else
  std::uint64_t p = 0, s = 0;
  bool special = false;
  for (int k = 0; k < 64; ++k) {
    const double d = x[k + 1] - x[k];
    p |= static_cast<std::uint64_t>(d > 0.0) << k;
    s |= static_cast<std::uint64_t>(x[k] < 0.0) << k;
    special |= (d == 0.0) | (x[k] == 0.0);
  }
  return {p, s, special};
#endif
}

#if SIFT_HHT_X86_DISPATCH
__attribute__((target("avx2"))) WordBits word_bits_avx2(const double* x) noexcept {
  const __m256d zero = _mm256_setzero_pd();
  std::uint64_t p = 0, s = 0;
  __m256d z = zero;
#pragma GCC unroll 16
  for (int k = 0; k < 64; k += 4) {
    const __m256d a = _mm256_loadu_pd(x + k);
    const __m256d d = _mm256_sub_pd(_mm256_loadu_pd(x + k + 1), a);
    p |= static_cast<std::uint64_t>(_mm256_movemask_pd(_mm256_cmp_pd(d, zero, _CMP_GT_OQ))) << k;
    s |= static_cast<std::uint64_t>(_mm256_movemask_pd(a)) << k;
    z = _mm256_or_pd(
        z, _mm256_or_pd(_mm256_cmp_pd(d, zero, _CMP_EQ_OQ), _mm256_cmp_pd(a, zero, _CMP_EQ_OQ)));
  }
  return {p, s, _mm256_movemask_pd(z) != 0};
}
#endif

using WordBitsFn = WordBits (*)(const double*) noexcept;

WordBitsFn word_bits_fn() noexcept {
#if SIFT_HHT_X86_DISPATCH
  if (avx2_enabled()) return &word_bits_avx2;
#endif
  return &word_bits_base;
}

// Set bits of v (std::popcount is a library call on the x86-64 baseline, without POPCNT).
inline std::size_t popcount64(std::uint64_t v) noexcept {
  v = v - ((v >> 1) & 0x5555555555555555ULL);
  v = (v & 0x3333333333333333ULL) + ((v >> 2) & 0x3333333333333333ULL);
  v = (v + (v >> 4)) & 0x0F0F0F0F0F0F0F0FULL;
  return static_cast<std::size_t>((v * 0x0101010101010101ULL) >> 56);
}

// Writes x's samples at the set bits of `bits` (bit k = sample base + k) to t/v from count.
inline void emit(std::uint64_t bits, std::size_t base, const double* x, double* t, double* v,
                 std::size_t& count) noexcept {
  while (bits != 0) {
    const std::size_t i = base + static_cast<std::size_t>(std::countr_zero(bits));
    t[count] = static_cast<double>(i);
    v[count] = x[i];
    ++count;
    bits &= bits - 1;
  }
}

}  // namespace

namespace {

// Where the flat run x[first..last] (first < last, or a single sample) between a rise and a
// fall puts its extremum, under `rule`; < 0 means the run is no extremum.
inline double run_extremum(ExtremaRule rule, std::size_t first, std::size_t last,
                           bool pyemd_skip) noexcept {
  if (first == last) return static_cast<double>(first);
  switch (rule) {
    case ExtremaRule::sift:
      return 0.5 * static_cast<double>(first + last);
    case ExtremaRule::emdm:
      return static_cast<double>((first + last + 1) / 2);
    case ExtremaRule::pyemd: {
      if (pyemd_skip) return -1.0;
      const std::size_t s = first + last;
      const std::size_t h = s / 2;
      return static_cast<double>(s % 2 == 0 || h % 2 == 0 ? h : h + 1);  // half to even
    }
    case ExtremaRule::strict:
      return -1.0;
  }
  return -1.0;
}

}  // namespace

ExtremaCounts find_extrema_general(const double* x, std::size_t n, const ExtremaOut* out,
                                   ExtremaRule rule) noexcept {
  ExtremaCounts c;
  if (n == 0) return c;
  const bool tool_zeros = rule == ExtremaRule::emdm || rule == ExtremaRule::pyemd;
  int last = 0;           // sign of the last non-zero difference
  std::size_t run = 0;    // first index of the current flat run
  bool seen_run = false;  // a flat run (equal neighbours) was already met (PyEMD's debs[0])
  bool skip_run = false;  // the current flat run is PyEMD's ignored first one
  // PyEMD judges a flat run that starts at sample 0 by d[-1], the last difference.
  if (rule == ExtremaRule::pyemd && n >= 3 && x[1] == x[0]) {
    last = sign_of(x[n - 1] - x[n - 2]);
  }
  int zsign = sign_of(x[0]);
  if (tool_zeros && x[0] == 0.0) ++c.zero_crossings;
  for (std::size_t i = 1; i < n; ++i) {
    const int s = sign_of(x[i] - x[i - 1]);
    if (s == 0 && run + 1 == i) {
      // a flat run starts at i - 1
      skip_run = rule == ExtremaRule::pyemd && !seen_run && i - 1 == 1;
      seen_run = true;
    }
    const bool turn = (s != 0) & (s == -last);
    if (turn) {
      const double pos = run_extremum(rule, run, i - 1, skip_run);
      if (pos >= 0.0) {
        if (out != nullptr) {
          const double val = x[i - 1];
          if (last > 0) {
            out->max_t[c.maxima] = pos;
            out->max_v[c.maxima] = val;
          } else {
            out->min_t[c.minima] = pos;
            out->min_v[c.minima] = val;
          }
        }
        c.maxima += static_cast<std::size_t>(last > 0);
        c.minima += static_cast<std::size_t>(last < 0);
      }
    }
    run = s != 0 ? i : run;
    last = s != 0 ? s : last;
    if (tool_zeros) {
      // emd.m / PyEMD: x[i-1] x[i] < 0, and one per run of exact zeros.
      c.zero_crossings += static_cast<std::size_t>(x[i - 1] * x[i] < 0.0);
      c.zero_crossings += static_cast<std::size_t>(x[i] == 0.0 && x[i - 1] != 0.0);
    } else {
      const int zs = sign_of(x[i]);
      c.zero_crossings += static_cast<std::size_t>((zs != 0) & (zs == -zsign));
      zsign = zs != 0 ? zs : zsign;
    }
  }
  return c;
}

void ExtremaScanner::feed(const double* x, std::size_t avail) noexcept {
  // A word at w0 needs x[w0 .. w0 + 64].
  if (next_ + 65 > avail) return;
  const WordBitsFn word_bits = word_bits_fn();
  while (next_ + 65 <= avail) {
    const std::size_t w0 = next_;
    const WordBits b = word_bits(x + w0);
    special_ |= b.special;
    if (w0 == 0) prev_s_ = b.s & 1U;  // no crossing into sample 0
    const std::uint64_t fall = ~b.p;
    const std::uint64_t maxb = ((b.p << 1) | prev_p_) & fall;
    const std::uint64_t minb = ((fall << 1) | prev_n_) & b.p;
    c_.zero_crossings += popcount64(b.s ^ ((b.s << 1) | prev_s_));
    if (out_ != nullptr) {
      emit(maxb, w0, x, out_->max_t, out_->max_v, c_.maxima);
      emit(minb, w0, x, out_->min_t, out_->min_v, c_.minima);
    } else {
      c_.maxima += popcount64(maxb);
      c_.minima += popcount64(minb);
    }
    prev_p_ = b.p >> 63;
    prev_n_ = fall >> 63;
    prev_s_ = b.s >> 63;
    next_ = w0 + 64;
  }
}

ExtremaCounts ExtremaScanner::finish(const double* x) noexcept {
  const std::size_t n = n_;
  if (n < 3) return find_extrema_general(x, n, out_, rule_);
  feed(x, n);
  // The last, partial word: samples w0 .. n - 1 (1 to 64 of them), differences w0 .. n - 2.
  const std::size_t w0 = next_;
  const std::size_t r = n - w0;
  std::uint64_t p = 0, fall = 0, s = 0;
  for (std::size_t k = 0; k < r; ++k) {
    const double v = x[w0 + k];
    s |= static_cast<std::uint64_t>(v < 0.0) << k;
    special_ |= v == 0.0;
    if (k + 1 < r) {
      const double d = x[w0 + k + 1] - v;
      p |= static_cast<std::uint64_t>(d > 0.0) << k;
      fall |= static_cast<std::uint64_t>(d < 0.0) << k;
      special_ |= d == 0.0;
    }
  }
  if (special_) return find_extrema_general(x, n, out_, rule_);
  if (w0 == 0) prev_s_ = s & 1U;
  const std::uint64_t maxb = ((p << 1) | prev_p_) & fall;
  const std::uint64_t minb = ((fall << 1) | prev_n_) & p;
  const std::uint64_t valid = r >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << r) - 1;
  c_.zero_crossings += popcount64((s ^ ((s << 1) | prev_s_)) & valid);
  if (out_ != nullptr) {
    emit(maxb, w0, x, out_->max_t, out_->max_v, c_.maxima);
    emit(minb, w0, x, out_->min_t, out_->min_v, c_.minima);
  } else {
    c_.maxima += popcount64(maxb);
    c_.minima += popcount64(minb);
  }
  next_ = n;
  return c_;
}

ExtremaCounts find_extrema(const double* x, std::size_t n, const ExtremaOut& out,
                           ExtremaRule rule) noexcept {
  ExtremaScanner s(n, &out, rule);
  return s.finish(x);
}

ExtremaCounts count_extrema(const double* x, std::size_t n, ExtremaRule rule) noexcept {
  ExtremaScanner s(n, nullptr, rule);
  return s.finish(x);
}

void refine_parabolic(const double* x, std::size_t n, double* t, double* v,
                      std::size_t count) noexcept {
  for (std::size_t k = 0; k < count; ++k) {
    const double p = t[k];
    if (p != std::floor(p)) continue;  // even plateau: half-integer middle
    const auto i = static_cast<std::size_t>(p);
    if (i == 0 || i + 1 >= n) continue;
    const double a = x[i - 1], b = x[i], c = x[i + 1];
    if (a == b || c == b) continue;  // odd plateau middle
    const double den = a - 2.0 * b + c;
    if (den == 0.0) continue;
    const double delta = 0.5 * (a - c) / den;  // in (-1/2, 1/2) for a strict extremum
    t[k] = p + delta;
    v[k] = b - 0.25 * (a - c) * delta;
  }
}

}  // namespace sift::hht::detail

namespace sift::hht {

Extrema find_extrema(std::span<const double> x, bool parabolic) {
  const std::size_t n = x.size();
  const std::size_t cap = n / 2 + 2;
  Extrema e;
  e.max_pos.resize(cap);
  e.max_val.resize(cap);
  e.min_pos.resize(cap);
  e.min_val.resize(cap);
  const detail::ExtremaCounts c = detail::find_extrema(
      x.data(), n, {e.max_pos.data(), e.max_val.data(), e.min_pos.data(), e.min_val.data()});
  if (parabolic) {
    detail::refine_parabolic(x.data(), n, e.max_pos.data(), e.max_val.data(), c.maxima);
    detail::refine_parabolic(x.data(), n, e.min_pos.data(), e.min_val.data(), c.minima);
  }
  e.max_pos.resize(c.maxima);
  e.max_val.resize(c.maxima);
  e.min_pos.resize(c.minima);
  e.min_val.resize(c.minima);
  e.zero_crossings = c.zero_crossings;
  return e;
}

}  // namespace sift::hht
