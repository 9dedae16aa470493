// SPDX-License-Identifier: GPL-2.0-or-later
#include "study/analysis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <string_view>

#include "pipeline/figures.hpp"
#include "sift/fft/peaks.hpp"
#include "sift/hht/spectrum.hpp"
#include "study/study.hpp"

namespace sift::cli::study {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

TimeFrequency stft_analysis(std::span<const double> x, const Grid& g) {
  fft::StftOptions so;
  so.frame_size = g.frame;
  so.hop_size = g.hop;
  so.sample_rate = g.fs;
  const fft::MagnitudeSpectrogram s = fft::spectrogram(x, so, fft::SpectrumScaling::power);
  std::size_t keep = 0;
  while (keep < s.freqs.size() && s.freqs[keep] <= g.fmax + 1e-9) ++keep;
  TimeFrequency r;
  r.label = fmt::format("STFT (Hann {}, hop {})", g.frame, g.hop);
  r.freqs.assign(s.freqs.begin(), s.freqs.begin() + static_cast<std::ptrdiff_t>(keep));
  r.map = s.values.leftCols(static_cast<Eigen::Index>(keep));
  for (const double t : s.times) r.times.push_back(t + g.t0);
  fft::DominantTrackOptions d;
  d.band = {g.band_lo, g.band_hi};
  const fft::RidgeTrack tr = fft::dominant_track(s, d);
  for (const double t : tr.times) r.track_t.push_back(t + g.t0);
  r.track_f = tr.freqs;
  r.marginal.assign(keep, 0.0);
  for (Eigen::Index i = 0; i < r.map.rows(); ++i)
    for (std::size_t b = 0; b < keep; ++b)
      r.marginal[b] += r.map(i, static_cast<Eigen::Index>(b)) / static_cast<double>(r.map.rows());
  return r;
}

TimeFrequency hht_analysis(std::span<const double> x, const Grid& g, const EmdArgs& emd,
                           const std::string& label, std::span<const double> rpm) {
  SpectrumArgs sa;
  sa.value = "energy";
  sa.fmin = 0.0;
  sa.fmax = g.fmax;
  const double df = g.hht_bin_hz > 0.0 ? g.hht_bin_hz : g.fs / static_cast<double>(g.frame);
  sa.bins = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(g.fmax / df)));
  sa.decimate = g.hop;
  // Each sample spread over the bins its frequency passes on the way to the next: an IMF that
  // holds two orders swings through about ten bins per beat, faster than one bin a sample, and
  // where the beat's period is near a whole number of samples every cycle of a step skips the
  // same bins, so the step shows zero cells and the map vertical stripes (--keep-unreliable
  // leaves them: they are not flagged samples).
  sa.spread = true;
  io::Channel ch;
  ch.name = label;
  ch.sample_rate = g.fs;
  ch.samples.assign(x.begin(), x.end());
  const Globals quiet{.quiet = true, .command_line = {}};
  const HhtRun h = run_hht(ch, emd, sa, quiet, rpm);
  TimeFrequency r;
  r.label = label;
  r.imfs = h.decomposition.size();
  for (const double t : h.spectrum.times) r.times.push_back(t + g.t0);
  r.freqs = h.spectrum.grid.centres();
  r.map = smoothed(h.spectrum.dense(), g.hht_smooth);
  hht::DominantTrackOptions o;
  o.band.fmin = g.band_lo;
  o.band.fmax = g.band_hi;
  const hht::RidgeTrack t = hht::dominant_track(h.spectrum, o);
  for (const double tt : t.times) r.track_t.push_back(tt + g.t0);
  r.track_f = t.freqs;
  r.marginal = hht::marginal_spectrum(h.spectrum).values;
  const std::string_view spec(emd.mask);
  if (spec.starts_with("orders:") && !rpm.empty()) {
    std::vector<double> orders;
    std::size_t at = 7;
    while (at < spec.size()) {
      const std::size_t comma = std::min(spec.find(',', at), spec.size());
      orders.push_back(std::stod(std::string(spec.substr(at, comma - at))));
      at = comma + 1;
    }
    const hht::Instantaneous& in = h.instantaneous;
    for (std::size_t k = 0; k < orders.size() && k < in.imfs(); ++k) {
      std::vector<double> dev;
      for (std::size_t i = 0; i < in.samples(); ++i) {
        const double fo = orders[k] * rpm[i] / 60.0;
        if (!in.reliable(i, k) || !(fo > 0.0)) continue;
        dev.push_back(
            std::abs(in.frequency(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) -
                     fo) /
            fo);
      }
      r.order_deviation.push_back(percentile(dev, 50.0));
    }
  }
  return r;
}

std::vector<double> channel(const sim::Channels& ch, const std::string& name) {
  for (std::size_t i = 0; i < ch.names.size(); ++i)
    if (ch.names[i] == name) return ch.columns[i];
  throw std::logic_error("study: the simulation has no channel " + name);
}

double track_mode(std::span<const double> f, double resolution) {
  std::map<long, std::size_t> count;
  for (const double v : f) {
    if (std::isfinite(v)) ++count[std::lround(v / resolution)];
  }
  if (count.empty()) return kNaN;
  const auto best = std::max_element(
      count.begin(), count.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  return static_cast<double>(best->first) * resolution;
}

double percentile(std::span<const double> v, double p) {
  std::vector<double> f;
  for (const double x : v)
    if (std::isfinite(x)) f.push_back(x);
  if (f.empty()) return kNaN;
  std::sort(f.begin(), f.end());
  const double pos = std::clamp(p, 0.0, 100.0) / 100.0 * static_cast<double>(f.size() - 1);
  const auto i = static_cast<std::size_t>(pos);
  const double w = pos - static_cast<double>(i);
  return i + 1 < f.size() ? f[i] * (1.0 - w) + f[i + 1] * w : f[i];
}

std::vector<double> strongest_peaks(std::span<const double> freqs, std::span<const double> values,
                                    double lo, double hi, std::size_t k) {
  // Peaks that stand on their own: prominence at least half their height (a shoulder or a
  // ragged top of a larger peak is not a second peak).
  fft::PeakOptions o;
  o.band = {lo, hi};
  o.max_peaks = values.size();
  std::vector<double> out;
  for (const auto& p : fft::find_peaks(values, freqs, o)) {
    if (p.prominence >= 0.5 * p.amplitude && out.size() < k) out.push_back(p.frequency);
  }
  return out;
}

Envelope envelope(std::span<const double> t, std::span<const double> y, std::size_t columns) {
  Envelope e;
  const std::size_t n = std::min(t.size(), y.size());
  columns = std::min(columns, n);
  for (std::size_t c = 0; c < columns; ++c) {
    const std::size_t a = c * n / columns, b = (c + 1) * n / columns;
    const auto [lo, hi] = std::minmax_element(y.begin() + static_cast<std::ptrdiff_t>(a),
                                              y.begin() + static_cast<std::ptrdiff_t>(b));
    e.t.push_back(0.5 * (t[a] + t[b - 1]));
    e.lo.push_back(*lo);
    e.hi.push_back(*hi);
  }
  return e;
}

plot::Line envelope_line(const Envelope& e) {
  plot::Line l{.width = 1.0};
  for (std::size_t c = 0; c < e.t.size(); ++c) {
    // Alternate the order so that the polyline zig-zags through each column's range.
    l.x.push_back(e.t[c]);
    l.x.push_back(e.t[c]);
    l.y.push_back(c % 2 == 0 ? e.lo[c] : e.hi[c]);
    l.y.push_back(c % 2 == 0 ? e.hi[c] : e.lo[c]);
  }
  return l;
}

plot::Line envelope_line(std::span<const double> t, std::span<const double> y,
                         std::size_t columns) {
  const std::size_t n = std::min(t.size(), y.size());
  if (n > 2 * columns) return envelope_line(envelope(t, y, columns));
  plot::Line l;
  l.x.assign(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(n));
  l.y.assign(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(n));
  return l;
}

std::string slug(const std::string& label) {
  std::string s;
  for (const char ch : label) {
    const auto u = static_cast<unsigned char>(ch);
    if (std::isalnum(u) != 0) {
      s += static_cast<char>(std::tolower(u));
    } else if (!s.empty() && s.back() != '_') {
      s += '_';
    }
  }
  while (!s.empty() && s.back() == '_') s.pop_back();
  return s;
}

plot::Panel map_panel(const TimeFrequency& a, const std::string& title, double db_range) {
  PlotArgs pa;
  pa.db_range = db_range;
  plot::Heatmap h =
      time_frequency_map(a.map, a.times, a.freqs, plot::ZScale::power_db, pa, "power (dB)");
  plot::Panel p = time_frequency_panel(std::move(h), title);
  p.lines.push_back({.x = a.track_t,
                     .y = a.track_f,
                     .color = plot::Color{1.0, 0.2, 0.2},
                     .width = 1.5,
                     .label = "dominant"});
  return p;
}

ShiftPlan paper_sequence(const Context& c) {
  ShiftPlan s;
  s.rpm = 100.0 * 30.0 / std::numbers::pi;  // 100 rad/s, Section 3.1
  const double every = c.duration(6.0, 1.5);
  const double first = c.duration(15.0, 1.0);
  for (std::size_t k = 0; k + 1 < s.gears.size(); ++k)
    s.times.push_back(first + every * static_cast<double>(k));
  s.duration = s.times.back() + every;
  return s;
}

}  // namespace sift::cli::study
