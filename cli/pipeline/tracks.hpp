// SPDX-License-Identifier: GPL-2.0-or-later
// More than one reading of a time-frequency map, for `sift dominant --tracks / --orders` and
// `sift marginal --peaks`: the K strongest ridges (extract one with the library's tracker,
// clear a neighbourhood around it, extract the next), engine-order cuts along a shaft speed,
// and the K largest maxima of a marginal spectrum. Glue over hht::dominant_track,
// fft::dominant_track, fft::track_ridge and fft::refine_peak; no I/O.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "sift/fft/peaks.hpp"
#include "sift/fft/stft.hpp"
#include "sift/hht/spectrum.hpp"

namespace sift::cli {

/// The automatic ridge gap, in widths of the bin a ridge lies in (see ridge_gap below).
inline constexpr double kRidgeGapBins = 3.0;

/// K ridges on one time axis, strongest first: ridge r is freqs[r] / energy[r] (/ imf[r]).
/// "Strongest" is the largest sum of energy over the steps. A step where a ridge found nothing
/// above zero has freq NaN and energy 0 (imf -1).
struct Ridges {
  std::vector<double> times;                ///< s, one per step
  std::vector<std::vector<double>> freqs;   ///< Hz, per ridge, per step
  std::vector<std::vector<double>> energy;  ///< the value the ridge follows, per ridge, per step
  std::vector<std::vector<int>> imf;        ///< hht: 0-based IMF (or -1) per ridge; stft: empty
};

/// hht: `count` ridges of the Hilbert spectrum. Ridge 1 is hht::dominant_track(s, o); before
/// each further ridge, the cells of every step whose bin centre lies within `gap_hz` of the
/// previous ridge's frequency there (and always the ridge's own bin) are set to zero, so the
/// tracker cannot return to them. gap_hz = 0: kRidgeGapBins widths of the ridge's bin.
[[nodiscard]] Ridges hht_ridges(const hht::HilbertSpectrum& s, const hht::DominantTrackOptions& o,
                                std::size_t count, double gap_hz);

/// How `sift dominant --method stft` follows a ridge.
struct StftRidgeOptions {
  fft::Band band{};
  /// 0: per frame the largest bin left (fft::dominant_track); above 0: fft::track_ridge
  /// with this jump penalty and max_rate.
  double jump_penalty = 0.0;
  double max_rate = 0.0;  ///< Hz/s, fft::RidgeOptions::max_rate
};

/// stft: `count` ridges of the (power) spectrogram s, by the same extract-and-clear rule as
/// hht_ridges on the bins of s (gap_hz = 0: kRidgeGapBins bins, 3 fs / nfft). Each ridge's
/// bin is found on the cleared copy and refined (Gaussian interpolation) on s itself, so ridge 1
/// equals the single track of fft::dominant_track / fft::track_ridge.
[[nodiscard]] Ridges stft_ridges(const fft::MagnitudeSpectrogram& s, const StftRidgeOptions& o,
                                 std::size_t count, double gap_hz);

/// An engine order of --orders: the text as written (for the column name) and its value.
struct Order {
  std::string name;
  double value = 0.0;
};
/// "2,4,0.5" -> {2, 4, 0.5}; InputError naming `option` for an empty item, a value that is
/// not a finite number above 0, or an order listed twice.
[[nodiscard]] std::vector<Order> parse_orders(const std::string& text, const std::string& option);

/// Order cuts: per step, the shaft speed and each order's amplitude (NaN where unmeasurable).
struct OrderCut {
  std::vector<double> times;                   ///< s
  std::vector<double> rpm;                     ///< rpm at each step
  std::vector<std::vector<double>> amplitude;  ///< per order, per step
};

/// stft: s must be peak-scaled (a tone of amplitude A reads A at its bin) and made with
/// `opts` from samples whose shaft speed is rpm (one value per sample). Frame k: rpm
/// interpolated at its centre time, f_o = o rpm / 60, amplitude sqrt(sum_b s_b^2 / ENBW) over
/// the bins b with |f_b - f_o| <= width / 2 (ENBW in bins of the window: 1.5 for Hann; the sum
/// of the squares over a whole tone's lobe is ENBW A^2). width_hz = 0: the Hann main lobe,
/// 4 fs / nfft, plus how far f_o moves during the frame. NaN where rpm <= 0 or f_o >= fs / 2.
[[nodiscard]] OrderCut stft_order_cut(const fft::MagnitudeSpectrogram& s,
                                      const fft::StftOptions& opts, std::span<const double> rpm,
                                      std::span<const Order> orders, double width_hz);

/// hht: step j's rpm is the mean over its block of samples; the order's value is the sum of
/// the step's entries whose frequency lies within width / 2 of f_o, as an amplitude:
/// sqrt(2 E) for an energy spectrum (E = a^2 / 2 per tone), the sum itself for an amplitude
/// spectrum. width_hz = 0: one order, rpm / 60 Hz (half an order on either side, since the
/// instantaneous frequency of an IMF wobbles where a neighbour leaks into it), or 4 widths of
/// the bin holding f_o if that is wider. NaN where rpm <= 0 or f_o lies outside the
/// spectrum's grid or at or above fs / 2.
[[nodiscard]] OrderCut hht_order_cut(const hht::HilbertSpectrum& s, std::span<const double> rpm,
                                     std::span<const Order> orders, double width_hz);

/// One maximum of a marginal spectrum.
struct MarginalPeak {
  double freq = 0.0;   ///< Hz, refined by parabolic interpolation over the bin and its neighbours
  double value = 0.0;  ///< the bin's own value (energy or amplitude)
  double share = 0.0;  ///< value over the sum of all bins (0 when that sum is 0)
};
/// The `count` largest local maxima (m[b-1] < m[b] >= m[b+1]; the first and last bins never
/// count) of a marginal spectrum on grid g, largest first (ties: lower frequency first).
/// Fewer when the spectrum has fewer maxima. The fractional bin b + d of the parabola's vertex
/// (fft::refine_peak, |d| <= 0.5) is mapped through the grid: linear fmin + (b + d + 0.5)
/// width, log fmin ratio^(b + d + 0.5).
[[nodiscard]] std::vector<MarginalPeak> marginal_peaks(const hht::MarginalSpectrum& m,
                                                       const hht::FrequencyGrid& g,
                                                       std::size_t count);

}  // namespace sift::cli
