// SPDX-License-Identifier: GPL-2.0-or-later
#include "pipeline/tracks.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string_view>

#include "pipeline/errors.hpp"
#include "pipeline/inputs.hpp"
#include "sift/fft/window.hpp"

namespace sift::cli {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Orders the ridges by their summed energy, largest first (ties keep extraction order).
void sort_by_energy(Ridges& r) {
  std::vector<double> total(r.freqs.size(), 0.0);
  for (std::size_t k = 0; k < total.size(); ++k) {
    for (double e : r.energy[k]) total[k] += std::isfinite(e) ? e : 0.0;
  }
  std::vector<std::size_t> order(total.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return total[a] > total[b]; });
  Ridges sorted;
  sorted.times = std::move(r.times);
  for (std::size_t k : order) {
    sorted.freqs.push_back(std::move(r.freqs[k]));
    sorted.energy.push_back(std::move(r.energy[k]));
    if (!r.imf.empty()) sorted.imf.push_back(std::move(r.imf[k]));
  }
  r = std::move(sorted);
}

// Linear interpolation of per-sample values v at sample position x (clamped to the ends).
double at_position(std::span<const double> v, double x) {
  if (v.empty()) return kNaN;
  if (!(x > 0.0)) return v.front();
  const double last = static_cast<double>(v.size() - 1);
  if (x >= last) return v.back();
  const auto i = static_cast<std::size_t>(x);
  const double u = x - static_cast<double>(i);
  return (1.0 - u) * v[i] + u * v[i + 1];
}

}  // namespace

Ridges hht_ridges(const hht::HilbertSpectrum& s, const hht::DominantTrackOptions& o,
                  std::size_t count, double gap_hz) {
  const std::vector<double> edges = s.grid.edges();
  const std::vector<double> centres = s.grid.centres();
  hht::HilbertSpectrum work = s;
  Ridges r;
  r.times = s.times;
  for (std::size_t k = 0; k < count; ++k) {
    hht::RidgeTrack t = hht::dominant_track(work, o);
    for (std::size_t j = 0; j < work.steps(); ++j) {
      const double f = t.freqs[j];
      if (std::isnan(f)) continue;
      const std::ptrdiff_t own = s.grid.bin_of(f);
      double gap = gap_hz;
      if (gap <= 0.0 && own >= 0) {
        const auto b = static_cast<std::size_t>(own);
        gap = kRidgeGapBins * (edges[b + 1] - edges[b]);
      }
      for (std::size_t e = work.offsets[j]; e < work.offsets[j + 1]; ++e) {
        hht::SpectrumEntry& entry = work.entries[e];
        if (static_cast<std::ptrdiff_t>(entry.bin) == own ||
            std::abs(centres[entry.bin] - f) <= gap) {
          entry.value = 0.0;
        }
      }
    }
    r.freqs.push_back(std::move(t.freqs));
    r.energy.push_back(std::move(t.values));
    r.imf.push_back(std::move(t.imf));
  }
  sort_by_energy(r);
  return r;
}

Ridges stft_ridges(const fft::MagnitudeSpectrogram& s, const StftRidgeOptions& o, std::size_t count,
                   double gap_hz) {
  const std::size_t frames = s.frames(), bins = s.bins();
  const double f0 = bins > 0 ? s.freqs[0] : 0.0;
  const double df = bins > 1 ? s.freqs[1] - s.freqs[0] : 1.0;
  const double gap = gap_hz > 0.0 ? gap_hz : kRidgeGapBins * df;
  fft::MagnitudeSpectrogram work = s;
  Ridges r;
  r.times = s.times;
  for (std::size_t k = 0; k < count; ++k) {
    // Bins only: the refinement is done on s, whose neighbours the clearing has not touched.
    fft::RidgeTrack t;
    if (o.jump_penalty > 0.0) {
      fft::RidgeOptions ro;
      ro.band = o.band;
      ro.jump_penalty = o.jump_penalty;
      ro.max_rate = o.max_rate;
      ro.interpolation = fft::PeakInterpolation::none;
      t = fft::track_ridge(work, ro);
    } else {
      fft::DominantTrackOptions d;
      d.band = o.band;
      d.interpolation = fft::PeakInterpolation::none;
      t = fft::dominant_track(work, d);
    }
    std::vector<double> freq(frames, kNaN), energy(frames, 0.0);
    for (std::size_t j = 0; j < frames; ++j) {
      const auto row = static_cast<Eigen::Index>(j);
      const double x = std::round((t.freqs[j] - f0) / df);
      if (!(x >= 0.0) || x >= static_cast<double>(bins)) continue;
      const auto b = static_cast<std::size_t>(x);
      if (!(work.values(row, static_cast<Eigen::Index>(b)) > 0.0)) continue;  // nothing left here
      const std::span<const double> values(s.values.data() + j * bins, bins);
      const fft::RefinedPeak p = fft::refine_peak(values, b, fft::PeakInterpolation::gaussian);
      freq[j] = f0 + p.bin * df;
      energy[j] = p.value;
      for (std::size_t c = 0; c < bins; ++c) {
        if (c == b || std::abs(s.freqs[c] - freq[j]) <= gap) {
          work.values(row, static_cast<Eigen::Index>(c)) = 0.0;
        }
      }
    }
    r.freqs.push_back(std::move(freq));
    r.energy.push_back(std::move(energy));
  }
  sort_by_energy(r);
  return r;
}

std::vector<Order> parse_orders(const std::string& text, const std::string& option) {
  std::vector<Order> out;
  for (const ListedNumber& v : parse_number_list(
           text, [](double x) { return x > 0.0; },
           [&](std::string_view item) {
             return InputError(fmt::format(
                 "{} '{}': '{}' is not an engine order above 0; write the orders as {} 2,4", option,
                 text, item, option));
           })) {
    for (const Order& o : out) {
      if (o.value == v.value) {
        throw InputError(fmt::format("{} '{}': order {} is listed twice; give each once", option,
                                     text, v.value));
      }
    }
    out.push_back({std::string(v.text), v.value});
  }
  return out;
}

OrderCut stft_order_cut(const fft::MagnitudeSpectrogram& s, const fft::StftOptions& opts,
                        std::span<const double> rpm, std::span<const Order> orders,
                        double width_hz) {
  const double fs = opts.sample_rate;
  const std::size_t bins = s.bins();
  const double df = fs / static_cast<double>(opts.fft_size());
  const fft::WindowFactors wf = fft::window_factors(fft::make_window(opts.window, opts.frame_size));
  // ENBW in bins of the nfft-point DFT: the sum over one side of |X_b|^2 (peak scaling) of a
  // tone of amplitude A is enbw A^2 (Parseval).
  const double enbw =
      wf.enbw_bins * static_cast<double>(opts.fft_size()) / static_cast<double>(opts.frame_size);
  const double half_frame = 0.5 * static_cast<double>(opts.frame_size);
  OrderCut c;
  c.times = s.times;
  c.rpm.resize(s.frames());
  c.amplitude.assign(orders.size(), std::vector<double>(s.frames(), kNaN));
  for (std::size_t k = 0; k < s.frames(); ++k) {
    const double centre = s.times[k] * fs;  // sample position of the frame's centre
    const double speed = at_position(rpm, centre);
    const double speed_change =
        std::abs(at_position(rpm, centre + half_frame) - at_position(rpm, centre - half_frame));
    c.rpm[k] = speed;
    if (!(speed > 0.0)) continue;
    const std::span<const double> row(s.values.data() + k * bins, bins);
    for (std::size_t i = 0; i < orders.size(); ++i) {
      const double f = orders[i].value * speed / 60.0;
      if (!(f < 0.5 * fs)) continue;
      const double width =
          width_hz > 0.0 ? width_hz : 4.0 * df + orders[i].value * speed_change / 60.0;
      double sum = 0.0;
      for (std::size_t b = 0; b < bins; ++b) {
        if (std::abs(s.freqs[b] - f) <= 0.5 * width) sum += row[b] * row[b];
      }
      c.amplitude[i][k] = std::sqrt(sum / enbw);
    }
  }
  return c;
}

OrderCut hht_order_cut(const hht::HilbertSpectrum& s, std::span<const double> rpm,
                       std::span<const Order> orders, double width_hz) {
  const std::vector<double> edges = s.grid.edges();
  const bool energy = s.value == hht::SpectrumValue::energy;
  OrderCut c;
  c.times = s.times;
  c.rpm.resize(s.steps());
  c.amplitude.assign(orders.size(), std::vector<double>(s.steps(), kNaN));
  for (std::size_t j = 0; j < s.steps(); ++j) {
    const std::size_t first = j * s.decimation;
    const std::size_t n = s.block_size(j);
    if (n == 0 || first + n > rpm.size()) {
      c.rpm[j] = kNaN;
      continue;
    }
    double mean = 0.0;
    for (std::size_t i = first; i < first + n; ++i) mean += rpm[i];
    mean /= static_cast<double>(n);
    c.rpm[j] = mean;
    if (!(mean > 0.0)) continue;
    for (std::size_t i = 0; i < orders.size(); ++i) {
      const double f = orders[i].value * mean / 60.0;
      const std::ptrdiff_t own = s.grid.bin_of(f);
      if (own < 0 || !(f < 0.5 * s.sample_rate)) continue;
      const auto b = static_cast<std::size_t>(own);
      // Half an order on either side (the IF of an IMF wobbles where a neighbour leaks into
      // it), and never less than 4 bins.
      const double width =
          width_hz > 0.0 ? width_hz : std::max(mean / 60.0, 4.0 * (edges[b + 1] - edges[b]));
      double sum = 0.0;
      for (const hht::SpectrumEntry& e : s.step(j)) {
        if (std::abs(e.frequency - f) <= 0.5 * width) sum += e.value;
      }
      c.amplitude[i][j] = energy ? std::sqrt(2.0 * sum) : sum;
    }
  }
  return c;
}

std::vector<MarginalPeak> marginal_peaks(const hht::MarginalSpectrum& m,
                                         const hht::FrequencyGrid& g, std::size_t count) {
  const std::vector<double>& v = m.values;
  double total = 0.0;
  for (double x : v) total += x;
  std::vector<std::size_t> maxima;
  for (std::size_t b = 1; b + 1 < v.size(); ++b) {
    if (v[b] > v[b - 1] && v[b] >= v[b + 1]) maxima.push_back(b);
  }
  std::stable_sort(maxima.begin(), maxima.end(),
                   [&](std::size_t a, std::size_t b) { return v[a] > v[b]; });
  if (maxima.size() > count) maxima.resize(count);
  std::vector<MarginalPeak> out;
  const auto bins = static_cast<double>(g.bins);
  for (std::size_t b : maxima) {
    const double x = fft::refine_peak(v, b, fft::PeakInterpolation::parabolic).bin + 0.5;
    const double f = g.scale == hht::FrequencyScale::linear
                         ? g.fmin + x * (g.fmax - g.fmin) / bins
                         : g.fmin * std::pow(g.fmax / g.fmin, x / bins);
    out.push_back({f, v[b], total > 0.0 ? v[b] / total : 0.0});
  }
  return out;
}

}  // namespace sift::cli
