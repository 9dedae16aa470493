// SPDX-License-Identifier: GPL-2.0-or-later
// The generalised zero-crossing (GZC) estimate of Huang et al. (2009), "On instantaneous
// frequency", section 6. The critical points c_0 < c_1 < ... (extrema and zero crossings, in
// samples) cut the IMF into quarter waves. Every quarter [c_j, c_j+1] lies in one quarter wave,
// two half waves ([c_j-1, c_j+1] and [c_j, c_j+2]: one from zero crossing to zero crossing,
// one from extremum to extremum) and four whole waves ([c_s, c_s+4], s = j-3 .. j, one starting
// at each kind of point). Each gives a frequency 1 / period; their mean with weights 4, 2, 1
// (Huang's 1/12 {4 f_q + 2 (f_h1 + f_h2) + (f_w1 + ... + f_w4)}) is the frequency at the middle
// of the quarter. Near the ends the waves that would run past the first or last critical point
// are left out and the weights renormalised. Between the quarter middles the frequency is
// interpolated linearly, and held constant beyond the first and last.
#include "instantaneous_gzc.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "instantaneous_detail.hpp"

namespace sift::hht::detail {

void gzc(std::span<const double> x, const InstantaneousOptions& opts, InstantaneousTrack& t) {
  const std::size_t n = x.size();
  const double fs = opts.sample_rate;
  const std::vector<CriticalPoint> cp = critical_points(x);
  std::vector<CriticalPoint> extrema;
  for (const auto& p : cp) {
    if (p.quarter % 2 == 0) extrema.push_back(p);
  }
  abs_envelope(x, extrema, opts.envelope_spline, 0.0, t.amplitude);
  t.frequency.assign(n, 0.0);
  t.phase.assign(n, 0.0);
  const std::size_t m = cp.size();
  if (m < 2) return;

  // Frequency (cycles per sample) at the middle of each quarter.
  std::vector<double> mid(m - 1), freq(m - 1);
  auto span_of = [&](std::size_t a, std::size_t b) { return cp[b].pos - cp[a].pos; };
  for (std::size_t j = 0; j + 1 < m; ++j) {
    double sum = 4.0 * (1.0 / (4.0 * span_of(j, j + 1)));
    double weight = 4.0;
    for (std::size_t s = (j >= 1 ? j - 1 : j); s <= j; ++s) {
      if (s + 2 < m) {
        sum += 2.0 / (2.0 * span_of(s, s + 2));
        weight += 2.0;
      }
    }
    for (std::size_t s = (j >= 3 ? j - 3 : 0); s <= j; ++s) {
      if (s + 4 < m) {
        sum += 1.0 / span_of(s, s + 4);
        weight += 1.0;
      }
    }
    mid[j] = 0.5 * (cp[j].pos + cp[j + 1].pos);
    freq[j] = sum / weight;
  }

  // Linear interpolation between the quarter middles, constant beyond.
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto ti = static_cast<double>(i);
    while (j + 1 < mid.size() && mid[j + 1] <= ti) ++j;
    double f = freq[j];
    if (j + 1 < mid.size() && ti > mid[j]) {
      const double w = (ti - mid[j]) / (mid[j + 1] - mid[j]);
      f = (1.0 - w) * freq[j] + w * freq[j + 1];
    }
    t.frequency[i] = f * fs;
  }

  // Phase: the trapezoidal integral of 2 pi f, anchored so that the first critical point has
  // the phase of its kind (0 maximum, pi/2 down crossing, pi minimum, 3 pi/2 up crossing).
  for (std::size_t i = 1; i < n; ++i) {
    t.phase[i] = t.phase[i - 1] + std::numbers::pi * (t.frequency[i - 1] + t.frequency[i]) / fs;
  }
  const double c0 = std::clamp(cp[0].pos, 0.0, static_cast<double>(n - 1));
  const auto i0 = std::min(static_cast<std::size_t>(c0), n - 2);
  const double w = c0 - static_cast<double>(i0);
  const double at_c0 = (1.0 - w) * t.phase[i0] + w * t.phase[i0 + 1];
  const double offset = 0.5 * std::numbers::pi * cp[0].quarter - at_c0;
  for (double& p : t.phase) p += offset;
}

}  // namespace sift::hht::detail
