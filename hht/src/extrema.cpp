// SPDX-License-Identifier: GPL-2.0-or-later
// Extrema search. The loop carries two pieces of state: the sign of the last non-zero first
// difference and the start of the current flat run. A change of that sign closes a run that is
// a maximum (+ to -) or a minimum (- to +), located at the run's middle. Both candidate slots
// are written on every sample and the counts advance by 0 or 1, so there is no data-dependent
// branch: white noise (an extremum every 1.5 samples) runs as fast as a smooth signal.
#include "extrema.hpp"

#include <cmath>

#include "sift/hht/extrema.hpp"

namespace sift::hht::detail {
namespace {

inline int sign_of(double v) noexcept {
  return static_cast<int>(v > 0.0) - static_cast<int>(v < 0.0);
}

template <bool kStore>
ExtremaCounts scan(const double* x, std::size_t n, const ExtremaOut* out) noexcept {
  ExtremaCounts c;
  if (n == 0) return c;
  int last = 0;         // sign of the last non-zero difference
  std::size_t run = 0;  // first index of the current flat run
  int zsign = sign_of(x[0]);
  for (std::size_t i = 1; i < n; ++i) {
    const int s = sign_of(x[i] - x[i - 1]);
    const bool turn = (s != 0) & (s == -last);
    if constexpr (kStore) {
      const double pos = 0.5 * static_cast<double>(run + i - 1);
      const double val = x[i - 1];
      out->max_t[c.maxima] = pos;
      out->max_v[c.maxima] = val;
      out->min_t[c.minima] = pos;
      out->min_v[c.minima] = val;
    }
    c.maxima += static_cast<std::size_t>(turn & (last > 0));
    c.minima += static_cast<std::size_t>(turn & (last < 0));
    run = s != 0 ? i : run;
    last = s != 0 ? s : last;
    const int zs = sign_of(x[i]);
    c.zero_crossings += static_cast<std::size_t>((zs != 0) & (zs == -zsign));
    zsign = zs != 0 ? zs : zsign;
  }
  return c;
}

// The common case, about twice as fast: no two neighbours equal and no sample exactly zero,
// so an extremum is a strict sign change of the first difference and a crossing a change of
// sign bit. Returns false (and the general scan runs instead) when it meets either.
template <bool kStore>
bool scan_fast(const double* x, std::size_t n, const ExtremaOut* out, ExtremaCounts& c) noexcept {
  std::size_t nmax = 0, nmin = 0;
  std::size_t zc = static_cast<std::size_t>((x[0] < 0.0) != (x[1] < 0.0));
  double cur = x[1];
  double dp = cur - x[0];
  bool special = (x[0] == 0.0) | (cur == 0.0) | (dp == 0.0);
  double pos = 1.0;
  for (std::size_t i = 1; i + 1 < n; ++i, pos += 1.0) {
    const double nx = x[i + 1];
    const double dn = nx - cur;
    const bool is_max = (dp > 0.0) & (dn < 0.0);
    const bool is_min = (dp < 0.0) & (dn > 0.0);
    if constexpr (kStore) {
      out->max_t[nmax] = pos;
      out->max_v[nmax] = cur;
      out->min_t[nmin] = pos;
      out->min_v[nmin] = cur;
    }
    nmax += static_cast<std::size_t>(is_max);
    nmin += static_cast<std::size_t>(is_min);
    special |= (dn == 0.0) | (nx == 0.0);
    zc += static_cast<std::size_t>((cur < 0.0) != (nx < 0.0));
    dp = dn;
    cur = nx;
  }
  c = {nmax, nmin, zc};
  return !special;
}

template <bool kStore>
ExtremaCounts scan_any(const double* x, std::size_t n, const ExtremaOut* out) noexcept {
  ExtremaCounts c;
  if (n >= 3 && scan_fast<kStore>(x, n, out, c)) return c;
  return scan<kStore>(x, n, out);
}

}  // namespace

ExtremaCounts find_extrema(const double* x, std::size_t n, const ExtremaOut& out) noexcept {
  return scan_any<true>(x, n, &out);
}

ExtremaCounts count_extrema(const double* x, std::size_t n) noexcept {
  return scan_any<false>(x, n, nullptr);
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
