// SPDX-License-Identifier: GPL-2.0-or-later
// Peak interpolation after Smith & Serra, "PARSHL" (1987) / Gasior & Gonzalez, "Improving FFT
// frequency measurement resolution by parabolic and Gaussian interpolation" (CERN AB-Note-2004-
// 021), the Hann ratio estimator of Grandke, "Interpolation algorithms for discrete Fourier
// transforms of weighted signals", IEEE Trans. Instrum. Meas. 32(2), 1983, and ridge
// extraction by dynamic programming (Viterbi over the bins of the band).
#include "sift/fft/peaks.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "check.hpp"

namespace sift::fft {
namespace {

struct BinRange {
  std::size_t first = 0;  // first bin inside the band
  std::size_t last = 0;   // last bin inside the band (inclusive)
};

BinRange band_bins(std::span<const double> freqs, const Band& band, std::string_view where) {
  std::size_t first = freqs.size(), last = 0;
  for (std::size_t b = 0; b < freqs.size(); ++b) {
    if (freqs[b] < band.fmin || freqs[b] > band.fmax) continue;
    first = std::min(first, b);
    last = b;
  }
  detail::require(first < freqs.size(), where, "band.fmin", band.fmin,
                  "and band.fmax = " + detail::format_value(band.fmax) + " contain no bin");
  return {first, last};
}

double bin_to_frequency(std::span<const double> freqs, double bin) {
  if (freqs.size() < 2) return freqs.empty() ? 0.0 : freqs[0];
  return freqs[0] + bin * (freqs[1] - freqs[0]);
}

double clamp_offset(double d) { return std::isfinite(d) ? std::clamp(d, -0.5, 0.5) : 0.0; }

RefinedPeak parabolic(double a, double b, double c, std::size_t k) {
  const double den = a - 2.0 * b + c;
  const double d = den != 0.0 ? clamp_offset(0.5 * (a - c) / den) : 0.0;
  return {static_cast<double>(k) + d, b - 0.25 * (a - c) * d};
}

void check_spectrogram(const MagnitudeSpectrogram& s, std::string_view where) {
  detail::require_size(s.freqs.size(), s.bins(), where, "s.freqs");
  detail::require_size(s.times.size(), s.frames(), where, "s.times");
}

}  // namespace

RefinedPeak refine_peak(std::span<const double> m, std::size_t k, PeakInterpolation method) {
  detail::require(k < m.size(), "fft::refine_peak", "k", k,
                  "not in [0, magnitude.size() = " + detail::format_value(m.size()) + ")");
  const double b = m[k];
  if (method == PeakInterpolation::none || k == 0 || k + 1 >= m.size())
    return {static_cast<double>(k), b};
  const double a = m[k - 1], c = m[k + 1];
  switch (method) {
    case PeakInterpolation::none:
    case PeakInterpolation::parabolic:
      return parabolic(a, b, c, k);
    case PeakInterpolation::gaussian: {
      if (!(a > 0.0 && b > 0.0 && c > 0.0)) return parabolic(a, b, c, k);
      const RefinedPeak p = parabolic(std::log(a), std::log(b), std::log(c), k);
      return {p.bin, std::exp(p.value)};
    }
    case PeakInterpolation::hann: {
      if (!(b > 0.0)) return {static_cast<double>(k), b};
      const bool right = c >= a;
      const double r = (right ? c : a) / b;
      const double d = clamp_offset((right ? 1.0 : -1.0) * (2.0 * r - 1.0) / (r + 1.0));
      // Hann kernel |W(d)| / |W(0)| = sinc(d) / (1 - d^2): undo the scalloping loss.
      const double x = std::numbers::pi * d;
      const double kernel = d == 0.0 ? 1.0 : std::sin(x) / x / (1.0 - d * d);
      return {static_cast<double>(k) + d, b / kernel};
    }
  }
  return {static_cast<double>(k), b};
}

void PeakOptions::validate() const {
  band.validate("fft::PeakOptions");
  detail::require(max_peaks >= 1, "fft::PeakOptions", "max_peaks", max_peaks, "not in [1, inf)");
  detail::require(std::isfinite(min_prominence) && min_prominence >= 0.0, "fft::PeakOptions",
                  "min_prominence", min_prominence, "not in [0, inf)");
}

void DominantTrackOptions::validate() const { band.validate("fft::DominantTrackOptions"); }

void RidgeOptions::validate() const {
  band.validate("fft::RidgeOptions");
  detail::require(std::isfinite(max_rate) && max_rate >= 0.0, "fft::RidgeOptions", "max_rate",
                  max_rate, "not in [0, inf)");
  detail::require(std::isfinite(jump_penalty) && jump_penalty >= 0.0, "fft::RidgeOptions",
                  "jump_penalty", jump_penalty, "not in [0, inf)");
}

std::vector<Peak> find_peaks(std::span<const double> m, std::span<const double> freqs,
                             const PeakOptions& opts) {
  opts.validate();
  detail::require_size(freqs.size(), m.size(), "fft::find_peaks", "freqs");
  std::vector<Peak> peaks;
  if (m.size() < 3) return peaks;
  const BinRange range = band_bins(freqs, opts.band, "fft::find_peaks");
  for (std::size_t i = std::max<std::size_t>(range.first, 1); i <= range.last && i + 1 < m.size();
       ++i) {
    if (!(m[i] > m[i - 1] && m[i] >= m[i + 1])) continue;
    // Prominence: walk out each side until a higher sample (or the end); the higher of the
    // two minima found is the peak's base.
    double left_min = m[i], right_min = m[i];
    for (std::size_t j = i; j-- > 0 && m[j] <= m[i];) left_min = std::min(left_min, m[j]);
    for (std::size_t j = i + 1; j < m.size() && m[j] <= m[i]; ++j)
      right_min = std::min(right_min, m[j]);
    const double prominence = m[i] - std::max(left_min, right_min);
    if (prominence < opts.min_prominence) continue;
    const RefinedPeak r = refine_peak(m, i, opts.interpolation);
    peaks.push_back({i, bin_to_frequency(freqs, r.bin), r.value, prominence});
  }
  std::stable_sort(peaks.begin(), peaks.end(),
                   [](const Peak& a, const Peak& b) { return a.amplitude > b.amplitude; });
  if (peaks.size() > opts.max_peaks) peaks.resize(opts.max_peaks);
  return peaks;
}

namespace {
void append_point(RidgeTrack& t, const MagnitudeSpectrogram& s, std::size_t k, std::size_t bin,
                  PeakInterpolation method) {
  const std::span<const double> row(s.values.data() + k * s.bins(), s.bins());
  const RefinedPeak r = refine_peak(row, bin, method);
  t.times.push_back(s.times[k]);
  t.freqs.push_back(bin_to_frequency(s.freqs, r.bin));
  t.values.push_back(r.value);
}
}  // namespace

RidgeTrack dominant_track(const MagnitudeSpectrogram& s, const DominantTrackOptions& opts) {
  opts.validate();
  check_spectrogram(s, "fft::dominant_track");
  RidgeTrack t;
  if (s.frames() == 0) return t;
  const BinRange range = band_bins(s.freqs, opts.band, "fft::dominant_track");
  for (std::size_t k = 0; k < s.frames(); ++k) {
    const double* row = s.values.data() + k * s.bins();
    const auto best = std::max_element(row + range.first, row + range.last + 1) - row;
    append_point(t, s, k, static_cast<std::size_t>(best), opts.interpolation);
  }
  return t;
}

RidgeTrack track_ridge(const MagnitudeSpectrogram& s, const RidgeOptions& opts) {
  opts.validate();
  check_spectrogram(s, "fft::track_ridge");
  RidgeTrack t;
  const std::size_t frames = s.frames();
  if (frames == 0) return t;
  const BinRange range = band_bins(s.freqs, opts.band, "fft::track_ridge");
  const std::size_t width = range.last - range.first + 1;
  std::size_t jump = 1;
  if (opts.max_rate > 0.0 && frames > 1 && s.bins() > 1) {
    const double dt = s.times[1] - s.times[0], df = s.freqs[1] - s.freqs[0];
    jump = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(opts.max_rate * dt / df)));
  }
  // score(k, b) = ln A; best(k, b) = score + max_{|d| <= jump} best(k-1, b+d) - penalty d^2.
  constexpr double kFloor = 1e-300;  // ln of an exact zero stays finite
  std::vector<double> prev(width), cur(width);
  std::vector<std::size_t> from(frames * width, 0);
  const auto log_amp = [&](std::size_t k, std::size_t b) {
    return std::log(
        std::max(s.values(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(range.first + b)),
                 kFloor));
  };
  for (std::size_t b = 0; b < width; ++b) prev[b] = log_amp(0, b);
  for (std::size_t k = 1; k < frames; ++k) {
    for (std::size_t b = 0; b < width; ++b) {
      const std::size_t lo = b >= jump ? b - jump : 0, hi = std::min(width - 1, b + jump);
      double best = -std::numeric_limits<double>::infinity();
      std::size_t arg = b;
      for (std::size_t p = lo; p <= hi; ++p) {
        const double d = static_cast<double>(p) - static_cast<double>(b);
        const double v = prev[p] - opts.jump_penalty * d * d;
        if (v > best) {
          best = v;
          arg = p;
        }
      }
      cur[b] = best + log_amp(k, b);
      from[k * width + b] = arg;
    }
    std::swap(prev, cur);
  }
  std::vector<std::size_t> path(frames);
  path[frames - 1] =
      static_cast<std::size_t>(std::max_element(prev.begin(), prev.end()) - prev.begin());
  for (std::size_t k = frames - 1; k > 0; --k) path[k - 1] = from[k * width + path[k]];
  for (std::size_t k = 0; k < frames; ++k)
    append_point(t, s, k, range.first + path[k], opts.interpolation);
  return t;
}

namespace {
using InterpolationName = detail::Named<PeakInterpolation>;
constexpr std::array kInterpolationNames{
    InterpolationName{"none", PeakInterpolation::none},
    InterpolationName{"parabolic", PeakInterpolation::parabolic},
    InterpolationName{"gaussian", PeakInterpolation::gaussian},
    InterpolationName{"hann", PeakInterpolation::hann}};
}  // namespace

std::string to_string(PeakInterpolation m) { return detail::name_of(kInterpolationNames, m); }
PeakInterpolation parse_peak_interpolation(std::string_view name) {
  return detail::value_of(kInterpolationNames, name, "fft::parse_peak_interpolation");
}

}  // namespace sift::fft
