// SPDX-License-Identifier: GPL-2.0-or-later
// Spectral peaks: interpolated maxima, top-k peaks with prominence, the dominant-frequency track
// and a continuity-constrained ridge through a spectrogram (docs/conventions-fft.md, "Peaks").
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sift/fft/stft.hpp"
#include "sift/fft/types.hpp"

namespace sift::fft {

/// How a maximum at bin k is refined from |X| at k-1, k, k+1 (a, b, c):
/// - `none`: bin k itself;
/// - `parabolic`: vertex of the parabola through (a, b, c): d = (a - c) / (2 (a - 2b + c));
/// - `gaussian`: the same on ln|X| (exact for a Gaussian window; Hann: |error| <= 0.016 bin,
///   <= 0.0033 bin with 2x zero padding);
/// - `hann`: the Hann-kernel ratio d = +-(2r - 1)/(r + 1), r = larger neighbour / b (exact for a
///   Hann-windowed tone up to the leakage of its negative-frequency image; other windows: biased).
/// The offset d is clamped to [-0.5, 0.5]. Maxima at the first or last bin are not refined.
enum class PeakInterpolation { none, parabolic, gaussian, hann };
/// "none", "parabolic", "gaussian", "hann"; parse_peak_interpolation() is its inverse and throws
/// std::invalid_argument listing the names.
[[nodiscard]] std::string to_string(PeakInterpolation v);
[[nodiscard]] PeakInterpolation parse_peak_interpolation(std::string_view name);

/// A refined maximum: fractional bin and interpolated height (same units as the input).
struct RefinedPeak {
  double bin = 0.0;
  double value = 0.0;
};
/// Refines the sample `k` of `magnitude` (k < magnitude.size(), std::invalid_argument
/// otherwise). Values must be non-negative magnitudes (or any positive measure for
/// parabolic); gaussian falls back to parabolic when a neighbour is not positive.
[[nodiscard]] RefinedPeak refine_peak(std::span<const double> magnitude, std::size_t k,
                                      PeakInterpolation method);

/// One spectral peak.
struct Peak {
  std::size_t bin = 0;      ///< index of the local maximum
  double frequency = 0.0;   ///< Hz, interpolated
  double amplitude = 0.0;   ///< interpolated height, in the spectrum's units
  double prominence = 0.0;  ///< scipy.signal.peak_prominences' definition, spectrum's units
};

struct PeakOptions {
  Band band{};
  std::size_t max_peaks = 5;    ///< [1, inf): keep the k highest
  double min_prominence = 0.0;  ///< [0, inf): drop peaks less prominent than this
  PeakInterpolation interpolation = PeakInterpolation::gaussian;
  void validate() const;
};

/// The highest local maxima (x[i-1] < x[i] >= x[i+1]) of a one-sided magnitude spectrum whose
/// bin b is at freqs[b] (uniformly spaced; same size as magnitude), inside the band, with at
/// least min_prominence, sorted by decreasing amplitude, at most max_peaks of them.
[[nodiscard]] std::vector<Peak> find_peaks(std::span<const double> magnitude,
                                           std::span<const double> freqs,
                                           const PeakOptions& opts = {});

/// A frequency ridge over time, one point per frame (hht::RidgeTrack is its Hilbert-spectrum
/// counterpart, one point per time step).
struct RidgeTrack {
  std::vector<double> times;   ///< s
  std::vector<double> freqs;   ///< Hz, refined
  std::vector<double> values;  ///< the spectrogram's value there, refined, in its units
};

struct DominantTrackOptions {
  Band band{};
  PeakInterpolation interpolation = PeakInterpolation::gaussian;
  void validate() const;
};
/// Per frame, the largest bin inside the band, refined. Throws std::invalid_argument when no
/// bin lies inside the band.
[[nodiscard]] RidgeTrack dominant_track(const MagnitudeSpectrogram& s,
                                        const DominantTrackOptions& opts = {});

struct RidgeOptions {
  Band band{};
  /// Largest |df/dt| followed, Hz/s, [0, inf); converted to whole bins per frame
  /// (ceil(max_rate dt / df), at least 1). 0 = one bin per frame.
  double max_rate = 0.0;
  /// Cost per squared bin of jump, in units of ln(amplitude), [0, inf).
  double jump_penalty = 0.0;
  PeakInterpolation interpolation = PeakInterpolation::gaussian;
  void validate() const;
};
/// The ridge maximising sum_k ln(A_k(b_k)) - jump_penalty sum_k (b_k - b_{k-1})^2 subject to
/// |b_k - b_{k-1}| <= max jump (Viterbi / dynamic programming over the band's bins), then
/// refined per frame. O(frames x bins x jump).
[[nodiscard]] RidgeTrack track_ridge(const MagnitudeSpectrogram& s, const RidgeOptions& opts = {});

}  // namespace sift::fft
