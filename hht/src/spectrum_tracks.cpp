// SPDX-License-Identifier: GPL-2.0-or-later
// Reading the Hilbert spectrum: the dominant-frequency track (a Viterbi ridge over the
// non-empty cells of each step) and the engine-order view (docs/conventions-hht.md).
#include <algorithm>
#include <cmath>
#include <limits>

#include "check.hpp"
#include "sift/hht/spectrum.hpp"

namespace sift::hht {
namespace {

using detail::fail;

// One candidate of a step: a bin inside the band with the IMFs' entries merged.
struct Cell {
  std::uint32_t bin = 0;
  double energy = 0.0;
  double freq_sum = 0.0;  // sum of value * frequency
  int imf = -1;           // the IMF with the largest value in the bin
  double imf_value = 0.0;
  double score = 0.0;  // Viterbi: best ln-energy sum of a ridge ending here
  std::ptrdiff_t back = -1;
};

void cells_of(std::span<const SpectrumEntry> step, const DominantTrackOptions& o,
              std::vector<Cell>& out) {
  for (const auto& e : step) {  // sorted by bin: equal bins are adjacent
    if (e.frequency < o.band.fmin || e.frequency > o.band.fmax || !(e.value > 0.0)) continue;
    if (out.empty() || out.back().bin != e.bin) {
      out.push_back({e.bin, 0.0, 0.0, -1, 0.0, 0.0, -1});
    }
    Cell& c = out.back();
    c.energy += e.value;
    c.freq_sum += e.value * e.frequency;
    if (e.value > c.imf_value) {
      c.imf_value = e.value;
      c.imf = static_cast<int>(e.imf);
    }
  }
}

}  // namespace

void DominantTrackOptions::validate() const {
  band.validate("hht::DominantTrackOptions");
  if (!(jump_penalty >= 0.0) || !std::isfinite(jump_penalty)) {
    fail("hht::DominantTrackOptions", "jump_penalty", jump_penalty, "not in [0, inf)");
  }
}

RidgeTrack dominant_track(const HilbertSpectrum& s, const DominantTrackOptions& opts) {
  opts.validate();
  const std::size_t steps = s.steps();
  RidgeTrack t;
  t.times = s.times;
  t.freqs.assign(steps, std::numeric_limits<double>::quiet_NaN());
  t.values.assign(steps, 0.0);
  t.imf.assign(steps, -1);

  // All candidates, step by step; first[j] .. first[j + 1] belong to step j.
  std::vector<Cell> cells;
  std::vector<std::size_t> first(steps + 1, 0);
  for (std::size_t j = 0; j < steps; ++j) {
    std::vector<Cell> here;
    cells_of(s.step(j), opts, here);
    cells.insert(cells.end(), here.begin(), here.end());
    first[j + 1] = cells.size();
  }
  const auto cost = [&](std::uint32_t a, std::uint32_t b) {
    const double d = std::abs(static_cast<double>(a) - static_cast<double>(b));
    const double capped = opts.max_jump > 0 ? std::min(d, static_cast<double>(opts.max_jump)) : d;
    return opts.jump_penalty * capped * capped;
  };
  // Forward pass. An empty step breaks the ridge: the next one starts afresh.
  for (std::size_t j = 0; j < steps; ++j) {
    for (std::size_t c = first[j]; c < first[j + 1]; ++c) {
      Cell& cell = cells[c];
      cell.score = std::log(cell.energy);
      if (j == 0 || opts.jump_penalty == 0.0) continue;
      double best = -std::numeric_limits<double>::infinity();
      for (std::size_t p = first[j - 1]; p < first[j]; ++p) {
        const double v = cells[p].score - cost(cells[p].bin, cell.bin);
        if (v > best) {
          best = v;
          cell.back = static_cast<std::ptrdiff_t>(p);
        }
      }
      if (cell.back >= 0) cell.score += best;
    }
  }
  // Backward pass: from the best cell at the end of each run of non-empty steps.
  auto pick = [&](std::size_t j, std::size_t c) {
    const Cell& cell = cells[c];
    t.freqs[j] = cell.freq_sum / cell.energy;
    t.values[j] = cell.energy;
    t.imf[j] = cell.imf;
  };
  for (std::size_t j = steps; j-- > 0;) {
    // Skip empty steps and steps already on a ridge picked from a later step.
    if (first[j] == first[j + 1] || !std::isnan(t.freqs[j])) continue;
    std::size_t best = first[j];
    for (std::size_t c = first[j]; c < first[j + 1]; ++c) {
      if (cells[c].score > cells[best].score) best = c;
    }
    auto c = static_cast<std::ptrdiff_t>(best);
    for (std::size_t i = j + 1; i-- > 0 && c >= 0;) {
      pick(i, static_cast<std::size_t>(c));
      c = cells[static_cast<std::size_t>(c)].back;
    }
  }
  return t;
}

void OrderSpectrumOptions::validate() const {
  orders.validate();
  if (orders.fmax == 0.0) fail("hht::OrderSpectrumOptions", "orders.fmax", 0, "not in (fmin, inf)");
  if (!(rpm_min >= 0.0) || !std::isfinite(rpm_min)) {
    fail("hht::OrderSpectrumOptions", "rpm_min", rpm_min, "not in [0, rpm_max)");
  }
  if (rpm_max != 0.0 && (!std::isfinite(rpm_max) || !(rpm_max > rpm_min))) {
    fail("hht::OrderSpectrumOptions", "rpm_max", rpm_max, "not in (rpm_min, inf) or 0");
  }
  if (rpm_bins < 1 || rpm_bins >= (std::size_t{1} << 31)) {
    fail("hht::OrderSpectrumOptions", "rpm_bins", rpm_bins, "not in [1, 2^31)");
  }
  if (value != SpectrumValue::energy && value != SpectrumValue::amplitude) {
    fail("hht::OrderSpectrumOptions", "value", static_cast<int>(value),
         "not in {energy, amplitude}");
  }
}

OrderSpectrum order_spectrum(const Instantaneous& inst, std::span<const double> rpm,
                             const OrderSpectrumOptions& opts) {
  opts.validate();
  const std::size_t n = inst.samples();
  if (rpm.size() != n) fail("hht::order_spectrum", "rpm.size()", rpm.size(), "not in {samples}");
  const auto usable = [](double r) { return std::isfinite(r) && r > 0.0; };
  double lo = opts.rpm_min, hi = opts.rpm_max;
  if (hi == 0.0) {
    double dmin = std::numeric_limits<double>::infinity(), dmax = 0.0;
    for (double r : rpm) {
      if (!usable(r)) continue;
      dmin = std::min(dmin, r);
      dmax = std::max(dmax, r);
    }
    if (dmax == 0.0) fail("hht::order_spectrum", "max(rpm)", 0, "not in (0, inf): no usable rpm");
    hi = dmax;
    if (lo == 0.0) lo = dmin;
    if (!(hi > lo)) hi = lo * (1.0 + 1e-9) + 1e-9;  // a constant speed: one narrow range
  }
  const FrequencyGrid rgrid{lo, hi, opts.rpm_bins, FrequencyScale::linear};
  OrderSpectrum o;
  o.rpm = rgrid.centres();
  o.orders = opts.orders.centres();
  o.values = fft::RowMatrix<double>::Zero(static_cast<Eigen::Index>(opts.rpm_bins),
                                          static_cast<Eigen::Index>(opts.orders.bins));
  o.counts.assign(opts.rpm_bins, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!usable(rpm[i])) continue;
    const std::ptrdiff_t rb = rgrid.bin_of(rpm[i]);
    if (rb < 0) continue;
    ++o.counts[static_cast<std::size_t>(rb)];
    const double shaft_hz = rpm[i] / 60.0;
    const auto row = static_cast<Eigen::Index>(i);
    for (Eigen::Index k = 0; k < inst.amplitude.cols(); ++k) {
      if ((inst.flags(row, k) & opts.exclude) != 0) continue;
      const double a = inst.amplitude(row, k);
      const std::ptrdiff_t ob = opts.orders.bin_of(inst.frequency(row, k) / shaft_hz);
      if (ob < 0) continue;
      o.values(rb, ob) += opts.value == SpectrumValue::energy ? 0.5 * a * a : a;
    }
  }
  for (std::size_t r = 0; r < opts.rpm_bins; ++r) {
    if (o.counts[r] > 0)
      o.values.row(static_cast<Eigen::Index>(r)) /= static_cast<double>(o.counts[r]);
  }
  return o;
}

}  // namespace sift::hht
