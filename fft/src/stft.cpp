// SPDX-License-Identifier: GPL-2.0-or-later
// STFT / ISTFT. Framing follows scipy.signal.stft (boundary extension by frame_size/2, optional
// zero padding of the tail); the inverse is the weighted overlap-add of Griffin & Lim, "Signal
// estimation from modified short-time Fourier transform", IEEE Trans. ASSP 32(2), 1984,
// normalised by the summed squared window, which inverts any NOLA window/hop pair.
#include "sift/fft/stft.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "check.hpp"
#include "frames.hpp"

namespace sift::fft {
namespace {

using cplx = std::complex<double>;
constexpr std::size_t kMaxLength = static_cast<std::size_t>(std::numeric_limits<int>::max());

/// Mirror index into [0, n) without repeating the end samples, for any integer i.
std::size_t reflect_index(std::ptrdiff_t i, std::size_t n) noexcept {
  if (n == 1) return 0;
  const auto period = static_cast<std::ptrdiff_t>(2 * (n - 1));
  std::ptrdiff_t r = i % period;
  if (r < 0) r += period;
  if (r >= static_cast<std::ptrdiff_t>(n)) r = period - r;
  return static_cast<std::size_t>(r);
}

}  // namespace

// --------------------------------------------------------------------------------- options
void StftOptions::validate() const {
  constexpr const char* where = "fft::StftOptions";
  detail::require(frame_size >= 1 && frame_size <= kMaxLength, where, "frame_size", frame_size,
                  "not in [1, 2^31)");
  if (hop_size == 0)
    detail::require(overlap < frame_size, where, "overlap", overlap,
                    "not in [0, frame_size - 1 = " + detail::format_value(frame_size - 1) + "]");
  else
    detail::require(hop_size <= frame_size, where, "hop_size", hop_size,
                    "not in [1, frame_size = " + detail::format_value(frame_size) + "]");
  detail::require(nfft == 0 || (nfft >= frame_size && nfft <= kMaxLength), where, "nfft", nfft,
                  "not 0 or in [frame_size = " + detail::format_value(frame_size) + ", 2^31)");
  detail::require(std::isfinite(sample_rate) && sample_rate > 0.0, where, "sample_rate",
                  sample_rate, "not in (0, inf)");
  window.validate();
}

std::size_t StftOptions::hop() const noexcept {
  return hop_size != 0 ? hop_size : frame_size - overlap;
}

std::size_t StftOptions::fft_size() const noexcept { return nfft != 0 ? nfft : frame_size; }

StftOptions StftOptions::scipy(std::size_t nperseg, double sample_rate) {
  StftOptions o;
  o.frame_size = nperseg;
  o.hop_size = nperseg - nperseg / 2;  // noverlap = nperseg // 2
  o.nfft = 0;
  o.window = WindowSpec{.kind = Window::hann, .symmetry = Symmetry::periodic};
  o.center = true;
  o.padding = Padding::zeros;
  o.pad_end = true;
  o.detrend = Detrend::none;
  o.sample_rate = sample_rate;
  return o;
}

// --------------------------------------------------------------------------------- framing
namespace detail {

FrameGeometry frame_geometry(std::size_t n, const StftOptions& opts) {
  FrameGeometry g;
  g.n = n;
  g.frame = opts.frame_size;
  g.hop = opts.hop();
  g.nfft = opts.fft_size();
  g.left = opts.center ? opts.frame_size / 2 : 0;
  if (n == 0) return g;
  const std::size_t extended = n + 2 * g.left;
  if (extended < g.frame)
    g.frames = opts.pad_end ? 1 : 0;
  else if (opts.pad_end)
    g.frames = (extended - g.frame + g.hop - 1) / g.hop + 1;
  else
    g.frames = (extended - g.frame) / g.hop + 1;
  return g;
}

std::vector<double> frame_times(const FrameGeometry& g, double sample_rate) {
  std::vector<double> t(g.frames);
  const double offset = g.left > 0 ? 0.0 : static_cast<double>(g.frame) / 2.0;
  for (std::size_t k = 0; k < g.frames; ++k)
    t[k] = (static_cast<double>(k * g.hop) + offset) / sample_rate;
  return t;
}

FrameAnalyzer::FrameAnalyzer(std::span<const double> x, const StftOptions& opts)
    : x_(x),
      g_(frame_geometry(x.size(), opts)),
      padding_(opts.padding),
      detrend_(opts.detrend),
      window_(make_window(opts.window, opts.frame_size)),
      buffer_(opts.fft_size(), 0.0),
      plan_(cached_real_plan(opts.fft_size(), opts.rigor)) {
  for (double w : window_) {
    sum_ += w;
    sum_sq_ += w * w;
  }
  require(sum_ > 0.0, "fft::stft", "sum(window)", sum_, "must be positive");
  for (double& w : window_) w /= sum_;
}

void FrameAnalyzer::analyze(std::size_t k, std::span<cplx> out) {
  const std::size_t frame = g_.frame;
  const auto start = static_cast<std::ptrdiff_t>(k * g_.hop) - static_cast<std::ptrdiff_t>(g_.left);
  const auto n = static_cast<std::ptrdiff_t>(g_.n);
  const double* src = nullptr;
  if (start >= 0 && start + static_cast<std::ptrdiff_t>(frame) <= n) {
    src = x_.data() + start;  // interior frame: read the signal in place
  } else {
    // Edge frame: gather through the centring pad and the zero tail into the buffer.
    const auto pad_end = n + static_cast<std::ptrdiff_t>(g_.left);
    for (std::size_t j = 0; j < frame; ++j) {
      const std::ptrdiff_t i = start + static_cast<std::ptrdiff_t>(j);
      double v = 0.0;
      if (i >= 0 && i < n)
        v = x_[static_cast<std::size_t>(i)];
      else if (padding_ == Padding::reflect && i < pad_end)
        v = x_[reflect_index(i, g_.n)];
      buffer_[j] = v;
    }
    src = buffer_.data();
  }
  double mean = 0.0;
  if (detrend_ == Detrend::constant) {
    for (std::size_t j = 0; j < frame; ++j) mean += src[j];
    mean /= static_cast<double>(frame);
  }
  for (std::size_t j = 0; j < frame; ++j) buffer_[j] = (src[j] - mean) * window_[j];
  plan_->forward(buffer_, out, Scaling::none);
}

}  // namespace detail

std::size_t frame_count(std::size_t n, const StftOptions& opts) {
  opts.validate();
  return detail::frame_geometry(n, opts).frames;
}

// --------------------------------------------------------------------------------- forward
void stft(std::span<const double> x, const StftOptions& opts, Spectrogram& out) {
  opts.validate();
  detail::FrameAnalyzer an(x, opts);
  const auto& g = an.geometry();
  const auto bins = static_cast<Eigen::Index>(opts.bins());
  out.values.resize(static_cast<Eigen::Index>(g.frames), bins);  // no-op when the shape holds
  for (std::size_t k = 0; k < g.frames; ++k)
    an.analyze(k, {out.values.data() + k * opts.bins(), opts.bins()});
  out.times = detail::frame_times(g, opts.sample_rate);
  out.freqs = rfft_frequencies(g.nfft, opts.sample_rate);
}

Spectrogram stft(std::span<const double> x, const StftOptions& opts) {
  Spectrogram s;
  stft(x, opts, s);
  return s;
}

double scale_magnitude(double abs_z, std::size_t bin, std::size_t nfft, SpectrumScaling scaling,
                       double psd_factor) noexcept {
  const bool interior = bin > 0 && !(nfft % 2 == 0 && bin == nfft / 2);
  switch (scaling) {
    case SpectrumScaling::peak:
      return interior ? 2.0 * abs_z : abs_z;
    case SpectrumScaling::rms:
      return interior ? std::numbers::sqrt2 * abs_z : abs_z;
    case SpectrumScaling::power:
      return (interior ? 2.0 : 1.0) * abs_z * abs_z;
    case SpectrumScaling::psd:
      return (interior ? 2.0 : 1.0) * abs_z * abs_z * psd_factor;
    case SpectrumScaling::magnitude:
      return abs_z;
  }
  return abs_z;
}

namespace {
using ScalingName = detail::Named<SpectrumScaling>;
constexpr std::array kScalingNames{
    ScalingName{"peak", SpectrumScaling::peak}, ScalingName{"rms", SpectrumScaling::rms},
    ScalingName{"power", SpectrumScaling::power}, ScalingName{"psd", SpectrumScaling::psd},
    ScalingName{"magnitude", SpectrumScaling::magnitude}};
constexpr std::array kPaddingNames{detail::Named<Padding>{"zeros", Padding::zeros},
                                   detail::Named<Padding>{"reflect", Padding::reflect}};
constexpr std::array kDetrendNames{detail::Named<Detrend>{"none", Detrend::none},
                                   detail::Named<Detrend>{"constant", Detrend::constant}};
}  // namespace

std::string to_string(SpectrumScaling s) { return detail::name_of(kScalingNames, s); }
SpectrumScaling parse_spectrum_scaling(std::string_view name) {
  return detail::value_of(kScalingNames, name, "fft::parse_spectrum_scaling");
}
std::string to_string(Padding p) { return detail::name_of(kPaddingNames, p); }
Padding parse_padding(std::string_view name) {
  return detail::value_of(kPaddingNames, name, "fft::parse_padding");
}
std::string to_string(Detrend d) { return detail::name_of(kDetrendNames, d); }
Detrend parse_detrend(std::string_view name) {
  return detail::value_of(kDetrendNames, name, "fft::parse_detrend");
}

namespace {
double psd_factor(const std::vector<double>& w, double sample_rate) {
  const auto f = window_factors(w);
  return f.sum * f.sum / (sample_rate * f.sum_squares);
}
}  // namespace

MagnitudeSpectrogram spectrogram(std::span<const double> x, const StftOptions& opts,
                                 SpectrumScaling scaling) {
  opts.validate();
  detail::FrameAnalyzer an(x, opts);
  const auto& g = an.geometry();
  const double factor =
      an.window_sum() * an.window_sum() / (opts.sample_rate * an.window_sum_squares());
  MagnitudeSpectrogram m;
  m.scaling = scaling;
  const std::size_t bins = opts.bins();
  m.values.resize(static_cast<Eigen::Index>(g.frames), static_cast<Eigen::Index>(bins));
  std::vector<cplx> z(bins);
  for (std::size_t k = 0; k < g.frames; ++k) {
    an.analyze(k, z);
    double* row = m.values.data() + k * bins;
    for (std::size_t b = 0; b < bins; ++b)
      row[b] = detail::scaled_value(z[b], b, g.nfft, scaling, factor);
  }
  m.times = detail::frame_times(g, opts.sample_rate);
  m.freqs = rfft_frequencies(g.nfft, opts.sample_rate);
  return m;
}

MagnitudeSpectrogram magnitude(const Spectrogram& s, const StftOptions& opts,
                               SpectrumScaling scaling) {
  opts.validate();
  detail::require_size(s.bins(), opts.bins(), "fft::magnitude", "s.values.cols()");
  const double factor = psd_factor(make_window(opts.window, opts.frame_size), opts.sample_rate);
  MagnitudeSpectrogram m;
  m.scaling = scaling;
  m.values.resize(s.values.rows(), s.values.cols());
  for (Eigen::Index k = 0; k < s.values.rows(); ++k)
    for (Eigen::Index b = 0; b < s.values.cols(); ++b)
      m.values(k, b) = detail::scaled_value(s.values(k, b), static_cast<std::size_t>(b),
                                            opts.fft_size(), scaling, factor);
  m.times = s.times;
  m.freqs = s.freqs;
  return m;
}

// --------------------------------------------------------------------------------- inverse
bool satisfies_nola(std::span<const double> window, std::size_t hop) {
  if (window.empty() || hop == 0 || hop > window.size()) return false;
  double peak = 0.0;
  for (double w : window) peak = std::max(peak, w * w);
  if (peak == 0.0) return false;
  for (std::size_t j = 0; j < hop; ++j) {
    double s = 0.0;
    for (std::size_t i = j; i < window.size(); i += hop) s += window[i] * window[i];
    if (!(s > 1e-10 * peak)) return false;
  }
  return true;
}

bool satisfies_cola(std::span<const double> window, std::size_t hop) {
  if (window.empty() || hop == 0 || hop > window.size()) return false;
  std::vector<double> sums(hop, 0.0);
  for (std::size_t i = 0; i < window.size(); ++i) sums[i % hop] += window[i];
  const auto [lo, hi] = std::minmax_element(sums.begin(), sums.end());
  return *hi > 0.0 && (*hi - *lo) <= 1e-10 * *hi;
}

std::vector<double> istft(const Spectrogram& s, const StftOptions& opts,
                          std::optional<std::size_t> length) {
  opts.validate();
  detail::require_size(s.bins(), opts.bins(), "fft::istft", "s.values.cols()");
  const std::vector<double> w = make_window(opts.window, opts.frame_size);
  const std::size_t hop = opts.hop(), frame = opts.frame_size, nfft = opts.fft_size();
  detail::require(satisfies_nola(w, hop), "fft::istft", "hop", hop,
                  "violates NOLA for this window (sum of shifted squared windows vanishes)");
  const double wsum = window_factors(w).sum;
  const std::size_t frames = s.frames();
  const std::size_t covered = frames == 0 ? 0 : (frames - 1) * hop + frame;
  const std::size_t left = opts.center ? frame / 2 : 0;
  const std::size_t natural = covered > 2 * left ? covered - 2 * left : 0;
  const std::size_t n_out = length.value_or(opts.center ? natural : covered);

  std::vector<double> acc(covered, 0.0), norm(covered, 0.0);
  std::vector<cplx> spectrum(opts.bins());
  std::vector<double> y(nfft);
  const auto plan = cached_real_plan(nfft, opts.rigor);
  for (std::size_t k = 0; k < frames; ++k) {
    const cplx* row = s.values.data() + k * opts.bins();
    for (std::size_t b = 0; b < spectrum.size(); ++b) spectrum[b] = row[b] * wsum;
    plan->inverse(spectrum, y, Scaling::backward);
    double* a = acc.data() + k * hop;
    double* nn = norm.data() + k * hop;
    for (std::size_t j = 0; j < frame; ++j) {
      a[j] += w[j] * y[j];
      nn[j] += w[j] * w[j];
    }
  }
  double peak = 0.0;
  for (double v : w) peak = std::max(peak, v * v);
  std::vector<double> out(n_out, 0.0);
  for (std::size_t i = 0; i < n_out && i + left < covered; ++i)
    if (norm[i + left] > 1e-10 * peak) out[i] = acc[i + left] / norm[i + left];
  return out;
}

}  // namespace sift::fft
