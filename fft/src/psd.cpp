// SPDX-License-Identifier: GPL-2.0-or-later
// Welch, "The use of fast Fourier transform for the estimation of power spectra", IEEE Trans.
// Audio Electroacoust. 15(2), 1967; scaling as in Heinzel, Rüdiger & Schilling (2002).
#include "sift/fft/psd.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "check.hpp"
#include "frames.hpp"

namespace sift::fft {
namespace {

/// Bias of the median of K chi-square(2) samples relative to their mean (scipy's
/// _median_bias): 1 - 1/2 + 1/3 - ... over 2 floor((K-1)/2) + 1 terms.
double median_bias(std::size_t k) {
  double b = 1.0;
  for (std::size_t i = 1; i <= (k - 1) / 2; ++i) {
    const auto even = static_cast<double>(2 * i);
    b += 1.0 / (even + 1.0) - 1.0 / even;
  }
  return b;
}

double median_of(std::vector<double>& v) {
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), v.end());
  const double hi = v[m];
  if (v.size() % 2 == 1) return hi;
  const double lo = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m));
  return 0.5 * (lo + hi);
}

}  // namespace

void WelchOptions::validate() const {
  constexpr const char* where = "fft::WelchOptions";
  detail::require(segment_size >= 1 && segment_size <= (1U << 31) - 1, where, "segment_size",
                  segment_size, "not in [1, 2^31)");
  detail::require(hop_size <= segment_size, where, "hop_size", hop_size,
                  "not 0 or in [1, segment_size = " + detail::format_value(segment_size) + "]");
  detail::require(nfft == 0 || (nfft >= segment_size && nfft <= (1U << 31) - 1), where, "nfft",
                  nfft,
                  "not 0 or in [segment_size = " + detail::format_value(segment_size) + ", 2^31)");
  detail::require(std::isfinite(sample_rate) && sample_rate > 0.0, where, "sample_rate",
                  sample_rate, "not in (0, inf)");
  window.validate();
}

StftOptions WelchOptions::framing() const {
  StftOptions o;
  o.frame_size = segment_size;
  o.hop_size = hop_size != 0 ? hop_size : segment_size - segment_size / 2;
  o.nfft = nfft;
  o.window = window;
  o.center = false;
  o.pad_end = false;
  o.detrend = detrend;
  o.sample_rate = sample_rate;
  return o;
}

AveragedSpectrum welch(std::span<const double> x, const WelchOptions& opts,
                       SpectrumScaling scaling) {
  opts.validate();
  detail::require(x.size() >= opts.segment_size, "fft::welch", "x.size()", x.size(),
                  "is shorter than segment_size = " + detail::format_value(opts.segment_size));
  const StftOptions framing = opts.framing();
  detail::FrameAnalyzer an(x, framing);
  const auto& g = an.geometry();
  const std::size_t bins = framing.bins();
  const double factor =
      an.window_sum() * an.window_sum() / (opts.sample_rate * an.window_sum_squares());
  // Amplitude outputs average the squared amplitude and take the root at the end.
  const bool amplitude = is_amplitude(scaling);
  std::vector<std::complex<double>> z(bins);
  std::vector<double> acc(bins, 0.0);
  std::vector<double> all;  // frames x bins, median only
  if (opts.average == Average::median) all.resize(g.frames * bins);
  for (std::size_t k = 0; k < g.frames; ++k) {
    an.analyze(k, z);
    for (std::size_t b = 0; b < bins; ++b) {
      double v = detail::scaled_value(z[b], b, g.nfft, scaling, factor);
      if (amplitude) v *= v;
      if (opts.average == Average::median)
        all[b * g.frames + k] = v;
      else
        acc[b] += v;
    }
  }
  AveragedSpectrum out;
  out.scaling = scaling;
  out.segments = g.frames;
  out.freqs = rfft_frequencies(g.nfft, opts.sample_rate);
  out.values.resize(bins);
  const double bias = median_bias(g.frames);
  for (std::size_t b = 0; b < bins; ++b) {
    double v = 0.0;
    if (opts.average == Average::median) {
      std::vector<double> column(all.begin() + static_cast<std::ptrdiff_t>(b * g.frames),
                                 all.begin() + static_cast<std::ptrdiff_t>((b + 1) * g.frames));
      v = median_of(column) / bias;
    } else {
      v = acc[b] / static_cast<double>(g.frames);
    }
    out.values[b] = amplitude ? std::sqrt(v) : v;
  }
  return out;
}

AveragedSpectrum averaged_amplitude_spectrum(std::span<const double> x, const WelchOptions& opts,
                                             SpectrumScaling scaling) {
  detail::require(is_amplitude(scaling), "fft::averaged_amplitude_spectrum", "scaling",
                  to_string(scaling), "must be peak, rms or magnitude");
  return welch(x, opts, scaling);
}

namespace {
constexpr std::array kAverageNames{detail::Named<Average>{"mean", Average::mean},
                                   detail::Named<Average>{"median", Average::median}};
}  // namespace

std::string to_string(Average a) { return detail::name_of(kAverageNames, a); }
Average parse_average(std::string_view name) {
  return detail::value_of(kAverageNames, name, "fft::parse_average");
}

}  // namespace sift::fft
