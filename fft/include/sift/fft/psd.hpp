// SPDX-License-Identifier: GPL-2.0-or-later
// Welch's averaged periodogram and the averaged amplitude spectrum.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sift/fft/stft.hpp"
#include "sift/fft/window.hpp"

namespace sift::fft {

/// How the segment spectra are combined: the arithmetic mean, or the median divided by its
/// bias for chi-square(2) data (scipy.signal.welch average='median').
enum class Average { mean, median };
/// "mean", "median"; parse_average() is its inverse and throws std::invalid_argument listing the
/// names.
[[nodiscard]] std::string to_string(Average v);
[[nodiscard]] Average parse_average(std::string_view name);

/// Welch segmentation; defaults are scipy.signal.welch's (segments are never centred or padded:
/// the samples after the last whole segment are not used).
struct WelchOptions {
  std::size_t segment_size = 256;  ///< nperseg, samples, [1, 2^31)
  std::size_t hop_size = 0;        ///< [1, segment_size]; 0 = segment_size - segment_size/2
  std::size_t nfft = 0;            ///< [segment_size, 2^31); 0 = segment_size
  WindowSpec window{};             ///< periodic Hann
  Detrend detrend = Detrend::constant;
  double sample_rate = 1.0;  ///< Hz, (0, inf)
  Average average = Average::mean;
  /// Throws std::invalid_argument("fft::WelchOptions: <field> = <value> not in <range>").
  void validate() const;
  /// The equivalent STFT framing (center = false, pad_end = false).
  [[nodiscard]] StftOptions framing() const;
};

/// An averaged one-sided spectrum.
struct AveragedSpectrum {
  std::vector<double> freqs;   ///< Hz, b * sample_rate / nfft
  std::vector<double> values;  ///< in `scaling` units, one per bin
  SpectrumScaling scaling = SpectrumScaling::psd;
  std::size_t segments = 0;  ///< segments averaged
};

/// Welch estimate. `psd` (default) gives V^2/Hz (scipy scaling='density'), `power` V^2 per bin
/// (scipy scaling='spectrum'); `peak` / `rms` / `magnitude` give the averaged amplitude
/// spectrum, the square root of the averaged squared amplitude in that unit (a stationary tone
/// A on a bin centre reads A or A/sqrt(2) in peak or rms). Throws std::invalid_argument if x has
/// fewer than segment_size samples.
[[nodiscard]] AveragedSpectrum welch(std::span<const double> x, const WelchOptions& opts = {},
                                     SpectrumScaling scaling = SpectrumScaling::psd);

/// The averaged amplitude spectrum: welch(x, opts, scaling) with scaling peak (default), rms or
/// magnitude (std::invalid_argument otherwise).
[[nodiscard]] AveragedSpectrum averaged_amplitude_spectrum(
    std::span<const double> x, const WelchOptions& opts = {},
    SpectrumScaling scaling = SpectrumScaling::peak);

}  // namespace sift::fft
