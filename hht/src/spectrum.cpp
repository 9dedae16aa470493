// SPDX-License-Identifier: GPL-2.0-or-later
// The sparse Hilbert spectrum: frequency grids, accumulation, dense views, display smoothing,
// the marginal spectrum and the energies against time (docs/conventions-hht.md).
#include "sift/hht/spectrum.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "check.hpp"

namespace sift::hht {
namespace {

using detail::fail;

constexpr std::size_t kMaxBins = std::size_t{1} << 31;

constexpr std::array kScaleNames{detail::Named<FrequencyScale>{"linear", FrequencyScale::linear},
                                 detail::Named<FrequencyScale>{"log", FrequencyScale::log}};
constexpr std::array kValueNames{
    detail::Named<SpectrumValue>{"energy", SpectrumValue::energy},
    detail::Named<SpectrumValue>{"amplitude", SpectrumValue::amplitude}};

// Sorts the block by (bin, imf), merges equal keys, and appends it, turning the sums into a
// mean over `count` samples and the frequency sums into weighted means.
void flush_block(std::vector<SpectrumEntry>& block, std::size_t count,
                 std::vector<SpectrumEntry>& out) {
  std::sort(block.begin(), block.end(), [](const SpectrumEntry& a, const SpectrumEntry& b) {
    return a.bin != b.bin ? a.bin < b.bin : a.imf < b.imf;
  });
  const double inv = 1.0 / static_cast<double>(count);
  for (std::size_t i = 0; i < block.size();) {
    SpectrumEntry e = block[i];
    std::size_t j = i + 1;
    for (; j < block.size() && block[j].bin == e.bin && block[j].imf == e.imf; ++j) {
      e.frequency += block[j].frequency;
      e.value += block[j].value;
    }
    e.frequency /= e.value;
    e.value *= inv;
    out.push_back(e);
    i = j;
  }
  block.clear();
}

}  // namespace

void FrequencyGrid::validate() const {
  const char* kType = "hht::FrequencyGrid";
  if (bins < 1 || bins >= kMaxBins) fail(kType, "bins", bins, "not in [1, 2^31)");
  if (!std::isfinite(fmin) || fmin < 0.0) fail(kType, "fmin", fmin, "not in [0, fmax)");
  if (scale == FrequencyScale::log && !(fmin > 0.0)) {
    fail(kType, "fmin", fmin, "not in (0, fmax) for a log grid");
  }
  if (fmax != 0.0 && (!std::isfinite(fmax) || !(fmax > fmin))) {
    fail(kType, "fmax", fmax, "not in (fmin, inf) or 0");
  }
  if (scale != FrequencyScale::linear && scale != FrequencyScale::log) {
    fail(kType, "scale", static_cast<int>(scale), "not in {" + detail::names_of(kScaleNames) + "}");
  }
}

FrequencyGrid FrequencyGrid::resolved(double sample_rate) const {
  FrequencyGrid g = *this;
  if (g.fmax == 0.0) g.fmax = 0.5 * sample_rate;
  g.validate();
  if (g.fmax == 0.0) fail("hht::FrequencyGrid", "fmax", g.fmax, "not in (fmin, inf)");
  return g;
}

std::ptrdiff_t FrequencyGrid::bin_of(double f) const noexcept {
  if (!(f >= fmin && f <= fmax)) return -1;  // also NaN
  const double u = scale == FrequencyScale::linear ? (f - fmin) / (fmax - fmin)
                                                   : std::log(f / fmin) / std::log(fmax / fmin);
  const auto b = static_cast<std::ptrdiff_t>(u * static_cast<double>(bins));
  return std::clamp<std::ptrdiff_t>(b, 0, static_cast<std::ptrdiff_t>(bins) - 1);
}

std::vector<double> FrequencyGrid::edges() const {
  std::vector<double> e(bins + 1);
  const auto nb = static_cast<double>(bins);
  for (std::size_t b = 0; b <= bins; ++b) {
    const double u = static_cast<double>(b) / nb;
    e[b] = scale == FrequencyScale::linear ? fmin + u * (fmax - fmin)
                                           : fmin * std::pow(fmax / fmin, u);
  }
  e[bins] = fmax;
  return e;
}

std::vector<double> FrequencyGrid::centres() const {
  const auto e = edges();
  std::vector<double> c(bins);
  for (std::size_t b = 0; b < bins; ++b) {
    c[b] = scale == FrequencyScale::linear ? 0.5 * (e[b] + e[b + 1]) : std::sqrt(e[b] * e[b + 1]);
  }
  return c;
}

void HilbertSpectrumOptions::validate() const {
  grid.validate();
  if (decimation < 1)
    fail("hht::HilbertSpectrumOptions", "decimation", decimation, "not in [1, inf)");
  if (value != SpectrumValue::energy && value != SpectrumValue::amplitude) {
    fail("hht::HilbertSpectrumOptions", "value", static_cast<int>(value),
         "not in {" + detail::names_of(kValueNames) + "}");
  }
}

std::span<const SpectrumEntry> HilbertSpectrum::step(std::size_t j) const {
  if (j >= steps()) {
    fail("hht::HilbertSpectrum::step", "j", j, "not in [0, steps())");
  }
  return {entries.data() + offsets[j], offsets[j + 1] - offsets[j]};
}

std::size_t HilbertSpectrum::block_size(std::size_t j) const noexcept {
  const std::size_t begin = j * decimation;
  return begin >= samples ? 0 : std::min(decimation, samples - begin);
}

fft::RowMatrix<double> HilbertSpectrum::dense() const {
  fft::RowMatrix<double> m = fft::RowMatrix<double>::Zero(static_cast<Eigen::Index>(steps()),
                                                          static_cast<Eigen::Index>(grid.bins));
  for (std::size_t j = 0; j < steps(); ++j) {
    for (const auto& e : step(j)) m(static_cast<Eigen::Index>(j), e.bin) += e.value;
  }
  return m;
}

fft::RowMatrix<double> HilbertSpectrum::dense(const FrequencyGrid& g) const {
  g.validate();
  if (g.fmax == 0.0) fail("hht::HilbertSpectrum::dense", "g.fmax", g.fmax, "not in (fmin, inf)");
  fft::RowMatrix<double> m = fft::RowMatrix<double>::Zero(static_cast<Eigen::Index>(steps()),
                                                          static_cast<Eigen::Index>(g.bins));
  for (std::size_t j = 0; j < steps(); ++j) {
    for (const auto& e : step(j)) {
      const std::ptrdiff_t b = g.bin_of(e.frequency);
      if (b >= 0) m(static_cast<Eigen::Index>(j), b) += e.value;
    }
  }
  return m;
}

double HilbertSpectrum::total() const noexcept {
  double sum = 0.0;
  for (std::size_t j = 0; j + 1 < offsets.size(); ++j) {
    double s = 0.0;
    for (std::size_t e = offsets[j]; e < offsets[j + 1]; ++e) s += entries[e].value;
    sum += s * static_cast<double>(block_size(j));
  }
  return sum;
}

HilbertSpectrumBuilder::HilbertSpectrumBuilder(std::size_t samples, std::size_t imfs,
                                               double sample_rate,
                                               const HilbertSpectrumOptions& opts)
    : opts_(opts) {
  opts.validate();
  s_.grid = opts.grid.resolved(sample_rate);
  s_.value = opts.value;
  s_.sample_rate = sample_rate;
  s_.decimation = opts.decimation;
  s_.samples = samples;
  s_.imfs = imfs;
  const std::size_t n = samples, d = s_.decimation;
  const std::size_t steps = (n + d - 1) / d;
  s_.times.resize(steps);
  s_.offsets.assign(steps + 1, 0);
  for (std::size_t j = 0; j < steps; ++j) {
    const std::size_t begin = j * d, count = std::min(d, n - begin);
    s_.times[j] =
        (static_cast<double>(begin) + 0.5 * static_cast<double>(count - 1)) / s_.sample_rate;
  }
  last_.assign(imfs, -1);
  if (opts.spread) edges_ = s_.grid.edges();
}

void HilbertSpectrumBuilder::add_sample(std::uint32_t bin, std::uint32_t imf, double f, double c) {
  // Consecutive samples of one IMF in the same bin are merged on the fly (the common case),
  // the rest by flush_block().
  const std::ptrdiff_t at = last_[imf];
  if (at >= 0 && block_[static_cast<std::size_t>(at)].bin == bin) {
    auto& e = block_[static_cast<std::size_t>(at)];
    e.frequency += c * f;
    e.value += c;
    return;
  }
  last_[imf] = static_cast<std::ptrdiff_t>(block_.size());
  block_.push_back({bin, imf, c * f, c});
}

void HilbertSpectrumBuilder::add(const Instantaneous& inst, std::size_t first, std::size_t last) {
  constexpr const char* kWhere = "hht::HilbertSpectrumBuilder::add";
  if (inst.imfs() > s_.imfs) fail(kWhere, "inst.imfs()", inst.imfs(), "exceeds the builder's imfs");
  if (first > last || last > inst.samples()) {
    fail(kWhere, "last", last, "not in [first, inst.samples()]");
  }
  if (last - first > s_.samples - next_) {
    fail(kWhere, "last - first", last - first, "exceeds the samples still to add");
  }
  const std::size_t n = s_.samples, d = s_.decimation, k = inst.imfs();
  const auto rows = static_cast<Eigen::Index>(inst.samples());
  const auto kept = [&](Eigen::Index row, Eigen::Index col) {
    if ((inst.flags(row, col) & opts_.exclude) != 0) return false;
    return inst.amplitude(row, col) > 0.0;
  };
  for (std::size_t r = first; r < last;) {
    const std::size_t j = next_ / d, begin = j * d, end = std::min(begin + d, n);
    const std::size_t take = std::min(last - r, end - next_);
    if (next_ == begin) std::fill(last_.begin(), last_.end(), -1);
    for (std::size_t c = 0; c < k; ++c) {
      const auto col = static_cast<Eigen::Index>(c);
      for (std::size_t i = r; i < r + take; ++i) {
        const auto row = static_cast<Eigen::Index>(i);
        if ((inst.flags(row, col) & opts_.exclude) != 0) continue;
        const double a = inst.amplitude(row, col);
        const double v = opts_.value == SpectrumValue::energy ? 0.5 * a * a : a;
        if (!(v > 0.0)) continue;
        const double f = inst.frequency(row, col);
        const std::ptrdiff_t b = s_.grid.bin_of(f);
        // The next sample of the signal, when it is in inst.
        if (opts_.spread && next_ + (i - r) + 1 < n && row + 1 < rows && kept(row + 1, col)) {
          const double g = inst.frequency(row + 1, col);
          const std::ptrdiff_t bg = s_.grid.bin_of(g);
          if (bg != b || b < 0) {
            // The path [min(f, g), max(f, g)] over the bins it overlaps.
            const double lo = std::min(f, g), hi = std::max(f, g);
            const auto from = static_cast<std::size_t>(
                std::upper_bound(edges_.begin(), edges_.end(), lo) - edges_.begin());
            for (std::size_t e = from == 0 ? 0 : from - 1; e + 1 < edges_.size(); ++e) {
              const double a0 = std::max(lo, edges_[e]), a1 = std::min(hi, edges_[e + 1]);
              if (edges_[e] >= hi) break;
              if (!(a1 > a0)) continue;
              add_sample(static_cast<std::uint32_t>(e), static_cast<std::uint32_t>(c),
                         0.5 * (a0 + a1), v * (a1 - a0) / (hi - lo));
            }
            continue;
          }
        }
        if (b < 0) continue;
        add_sample(static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(c), f, v);
      }
    }
    r += take;
    next_ += take;
    if (next_ == end) {
      flush_block(block_, end - begin, s_.entries);
      s_.offsets[j + 1] = s_.entries.size();
    }
  }
}

HilbertSpectrum HilbertSpectrumBuilder::finish() {
  if (next_ != s_.samples) {
    fail("hht::HilbertSpectrumBuilder::finish", "samples added", next_,
         "must be " + detail::format_value(s_.samples));
  }
  return std::move(s_);
}

HilbertSpectrum hilbert_spectrum(const Instantaneous& inst, const HilbertSpectrumOptions& opts) {
  opts.validate();
  HilbertSpectrumBuilder b(inst.samples(), inst.imfs(), inst.sample_rate, opts);
  b.reserve(b.steps() * inst.imfs());
  b.add(inst, 0, inst.samples());
  return b.finish();
}

fft::RowMatrix<double> gaussian_smooth(const fft::RowMatrix<double>& map, double sigma_steps,
                                       double sigma_bins) {
  if (!(sigma_steps >= 0.0) || !std::isfinite(sigma_steps)) {
    fail("hht::gaussian_smooth", "sigma_steps", sigma_steps, "not in [0, inf)");
  }
  if (!(sigma_bins >= 0.0) || !std::isfinite(sigma_bins)) {
    fail("hht::gaussian_smooth", "sigma_bins", sigma_bins, "not in [0, inf)");
  }
  // One pass along one axis of a row-major map: `len` cells `stride` apart, `lines` lines.
  auto pass = [](const fft::RowMatrix<double>& in, double sigma, bool along_rows) {
    fft::RowMatrix<double> out = in;
    if (sigma == 0.0) return out;
    const auto radius = static_cast<std::ptrdiff_t>(std::ceil(3.0 * sigma));
    std::vector<double> w(static_cast<std::size_t>(2 * radius + 1));
    for (std::ptrdiff_t r = -radius; r <= radius; ++r) {
      const double u = static_cast<double>(r) / sigma;
      w[static_cast<std::size_t>(r + radius)] = std::exp(-0.5 * u * u);
    }
    const Eigen::Index len = along_rows ? in.rows() : in.cols();
    const Eigen::Index lines = along_rows ? in.cols() : in.rows();
    for (Eigen::Index l = 0; l < lines; ++l) {
      for (Eigen::Index i = 0; i < len; ++i) {
        double sum = 0.0, wsum = 0.0;
        for (std::ptrdiff_t r = -radius; r <= radius; ++r) {
          const Eigen::Index q = i + r;
          if (q < 0 || q >= len) continue;
          const double wr = w[static_cast<std::size_t>(r + radius)];
          sum += wr * (along_rows ? in(q, l) : in(l, q));
          wsum += wr;
        }
        (along_rows ? out(i, l) : out(l, i)) = sum / wsum;
      }
    }
    return out;
  };
  return pass(pass(map, sigma_steps, true), sigma_bins, false);
}

MarginalSpectrum marginal_spectrum(const HilbertSpectrum& s) {
  MarginalSpectrum m;
  m.freqs = s.grid.centres();
  m.values.assign(s.grid.bins, 0.0);
  if (s.samples == 0) return m;
  for (std::size_t j = 0; j < s.steps(); ++j) {
    const auto w = static_cast<double>(s.block_size(j));
    for (const auto& e : s.step(j)) m.values[e.bin] += w * e.value;
  }
  for (double& v : m.values) v /= static_cast<double>(s.samples);
  return m;
}

std::vector<double> band_energy(const HilbertSpectrum& s, const fft::Band& band) {
  if (s.value != SpectrumValue::energy) {
    fail("hht::band_energy", "s.value", to_string(s.value), "not in {energy}");
  }
  band.validate("hht::band_energy");
  std::vector<double> out(s.steps(), 0.0);
  for (std::size_t j = 0; j < s.steps(); ++j) {
    for (const auto& e : s.step(j)) {
      if (e.frequency >= band.fmin && e.frequency <= band.fmax) out[j] += e.value;
    }
  }
  return out;
}

std::vector<double> instantaneous_energy(const HilbertSpectrum& s) { return band_energy(s, {}); }

std::string to_string(FrequencyScale s) { return detail::name_of(kScaleNames, s); }
FrequencyScale parse_frequency_scale(std::string_view name) {
  return detail::value_of(kScaleNames, name, "hht::parse_frequency_scale");
}
std::string to_string(SpectrumValue v) { return detail::name_of(kValueNames, v); }
SpectrumValue parse_spectrum_value(std::string_view name) {
  return detail::value_of(kValueNames, name, "hht::parse_spectrum_value");
}

}  // namespace sift::hht
