// SPDX-License-Identifier: GPL-2.0-or-later
// Critical points of an IMF and the envelope of its absolute extrema.
//
// Extremum refinement. Three samples y_-1, y_0, y_1 of A cos(w (k - tau)) satisfy
// y_-1 + y_1 = 2 y_0 cos w and y_1 - y_-1 = 2 A sin w sin(w tau), so with c = cos w,
// B = (y_1 - y_-1) / (2 sin w): tan(w tau) = B / y_0 and A = sign(y_0) hypot(y_0, B). This is
// exact for a sampled sinusoid at any sampling density, where the parabola's vertex is low by
// O((w)^2 tau^2) relative: at 20 samples a period that is 1e-3 relative, enough to spoil the
// direct-quadrature phase near every extremum (docs/conventions-hht.md).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "instantaneous_detail.hpp"
#include "sift/hht/extrema.hpp"
#include "sift/hht/interpolation.hpp"

namespace sift::hht::detail {
namespace {

// Refines the strict extremum at integer position i (0 < i < n - 1).
CriticalPoint refine(std::span<const double> x, std::size_t i, int quarter) {
  const double ym = x[i - 1], y0 = x[i], yp = x[i + 1];
  CriticalPoint p{static_cast<double>(i), quarter, y0};
  if (y0 != 0.0) {
    const double c = (ym + yp) / (2.0 * y0);
    if (c > -1.0 && c < 1.0) {
      const double w = std::acos(c);
      const double b = (yp - ym) / (2.0 * std::sin(w));
      const double tau = std::atan(b / y0) / w;
      // A sinusoid sampled at 3 or more points a period has |w tau| <= w / 2 <= pi / 3, so
      // |A| = |y0| / cos(w tau) <= 2 |y0|; a fit above that (a cusp, a step beside the
      // extremum) is not a cosine.
      if (std::abs(tau) <= 0.5 && std::hypot(y0, b) <= 2.0 * std::abs(y0)) {
        p.pos += tau;
        p.value = std::copysign(std::hypot(y0, b), y0);
        return p;
      }
    }
  }
  const double den = ym - 2.0 * y0 + yp;
  if (den != 0.0) {
    const double d = std::clamp(0.5 * (ym - yp) / den, -0.5, 0.5);
    p.pos += d;
    p.value = y0 - 0.25 * (ym - yp) * d;
  }
  return p;
}

// The most a vertex may rise above its sample for a cosine whose period is the spacing to the
// nearest extremum of the same kind: the vertex lies within half a sample, so |A| <= |y0| /
// cos(w / 2) with w = 2 pi / period. A margin of 1.5 in w allows for a chirp's changing period.
// Next to an amplitude step a three-sample fit is not that cosine (it reads a period of a few
// samples and can add 15 %); normalisation passes would then divide by the excess again and
// again, so such a vertex keeps its sample instead.
double vertex_limit(const std::vector<double>& pos, std::size_t j) {
  double period = std::numeric_limits<double>::infinity();
  if (j > 0) period = pos[j] - pos[j - 1];
  if (j + 1 < pos.size()) period = std::min(period, pos[j + 1] - pos[j]);
  if (!std::isfinite(period)) return 2.0;  // a lone extremum of its kind: refine's own bound
  const double half_w = std::min(0.75 * 2.0 * std::numbers::pi / period, std::numbers::pi / 3.0);
  return 1.0 / std::cos(half_w);
}

void add_refined(std::span<const double> x, const std::vector<double>& pos,
                 const std::vector<double>& val, int quarter, std::vector<CriticalPoint>& out) {
  for (std::size_t j = 0; j < pos.size(); ++j) {
    const double p = pos[j];
    const auto i = static_cast<std::size_t>(p);
    if (static_cast<double>(i) == p && i > 0 && i + 1 < x.size() && x[i - 1] != x[i] &&
        x[i + 1] != x[i]) {
      const CriticalPoint r = refine(x, i, quarter);
      if (std::abs(r.value) <= vertex_limit(pos, j) * std::abs(x[i])) {
        out.push_back(r);
      } else {
        out.push_back({p, quarter, x[i]});
      }
    } else {
      out.push_back({p, quarter, val[j]});  // plateau middle
    }
  }
}

}  // namespace

double wrap_angle(double a) noexcept {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  a = std::remainder(a, kTwoPi);  // [-pi, pi]
  return a <= -std::numbers::pi ? a + kTwoPi : a;
}

std::vector<CriticalPoint> refined_extrema(std::span<const double> x) {
  const Extrema e = find_extrema(x, false);
  std::vector<CriticalPoint> out;
  out.reserve(e.max_pos.size() + e.min_pos.size());
  add_refined(x, e.max_pos, e.max_val, 0, out);
  add_refined(x, e.min_pos, e.min_val, 2, out);
  std::sort(out.begin(), out.end(),
            [](const CriticalPoint& a, const CriticalPoint& b) { return a.pos < b.pos; });
  return out;
}

std::vector<CriticalPoint> zero_crossings(std::span<const double> x) {
  std::vector<CriticalPoint> out;
  std::size_t last = 0;  // last non-zero sample
  bool have_last = false;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] == 0.0) continue;
    if (have_last && (x[i] > 0.0) != (x[last] > 0.0)) {
      double pos = 0.0;
      if (i == last + 1) {
        pos = static_cast<double>(last) + x[last] / (x[last] - x[i]);
      } else {
        pos = 0.5 * static_cast<double>(last + i);
      }
      out.push_back({pos, x[i] > 0.0 ? 3 : 1, 0.0});
    }
    last = i;
    have_last = true;
  }
  return out;
}

std::vector<CriticalPoint> critical_points(std::span<const double> x) {
  std::vector<CriticalPoint> a = refined_extrema(x);
  const std::vector<CriticalPoint> z = zero_crossings(x);
  std::vector<CriticalPoint> out(a.size() + z.size());
  std::merge(a.begin(), a.end(), z.begin(), z.end(), out.begin(),
             [](const CriticalPoint& p, const CriticalPoint& q) { return p.pos < q.pos; });
  return out;
}

void abs_envelope(std::span<const double> x, const std::vector<CriticalPoint>& extrema, Spline kind,
                  double floor, std::vector<double>& out) {
  const std::size_t n = x.size();
  out.assign(n, 0.0);
  if (n == 0) return;
  if (extrema.empty()) {
    double peak = 0.0;
    for (double v : x) peak = std::max(peak, std::abs(v));
    std::fill(out.begin(), out.end(), std::max(peak, floor));
    return;
  }
  const double last = static_cast<double>(n - 1);
  std::vector<double> t, v;
  t.reserve(extrema.size() + 4);
  v.reserve(extrema.size() + 4);
  // Mirror the two extrema nearest each end about the end sample (only those strictly inside,
  // so the knots stay strictly increasing).
  const std::size_t m = extrema.size();
  for (std::size_t j = std::min<std::size_t>(2, m); j-- > 0;) {
    if (extrema[j].pos > 0.0) {
      t.push_back(-extrema[j].pos);
      v.push_back(std::abs(extrema[j].value));
    }
  }
  for (const auto& e : extrema) {
    if (!t.empty() && e.pos <= t.back()) continue;
    t.push_back(e.pos);
    v.push_back(std::abs(e.value));
  }
  for (std::size_t j = m; j-- > (m > 2 ? m - 2 : 0);) {
    const double p = 2.0 * last - extrema[j].pos;
    if (extrema[j].pos < last && p > t.back()) {
      t.push_back(p);
      v.push_back(std::abs(extrema[j].value));
    }
  }
  std::vector<double> query(n);
  for (std::size_t i = 0; i < n; ++i) query[i] = static_cast<double>(i);
  out = interpolate(kind, t, v, query);
  // Between two knots the envelope is held at or below the larger of their values. A cubic
  // spline next to a sharp drop (an amplitude step) overshoots there; the normalisation divides
  // by that overshoot, the next pass finds the same knots and overshoots again, and over ten
  // passes the amplitude compounds by 3^10. Clamped, the envelope is bounded by its extrema,
  // as an envelope should be, and each pass leaves the extrema at 1.
  const bool clamp = t.size() >= 2;
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double q = static_cast<double>(i);
    if (clamp) {
      while (j + 2 < t.size() && t[j + 1] <= q) ++j;
      if (q >= t[j] && q <= t[j + 1]) out[i] = std::min(out[i], std::max(v[j], v[j + 1]));
    }
    out[i] = std::max(out[i], floor);
  }
}

}  // namespace sift::hht::detail
