// SPDX-License-Identifier: GPL-2.0-or-later
// What several study stages do to a simulated trace: the Hilbert spectrum and the STFT on one
// grid with their dominant-frequency tracks, summary statistics of a track, and min/max
// envelopes that draw a long trace at figure resolution.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "pipeline/decompose.hpp"
#include "sift/fft/stft.hpp"
#include "sift/plot/figure.hpp"
#include "sift/sim/simulate.hpp"

namespace sift::cli::study {

/// A time-frequency analysis of one signal: the map (frames x bins) and its dominant track.
struct TimeFrequency {
  std::string label;                     ///< "STFT", "HHT (emd)", ...
  std::vector<double> times;             ///< s, map columns
  std::vector<double> freqs;             ///< Hz, map rows
  fft::RowMatrix<double> map;            ///< frames x bins, energy (HHT) or power (STFT)
  std::vector<double> track_t, track_f;  ///< dominant frequency per step (NaN: nothing in band)
  std::size_t imfs = 0;                  ///< HHT only
  std::vector<double> marginal;          ///< HHT: marginal spectrum on `freqs`; STFT: mean power
  /// HHT with order masks: per IMF (one per order, in the order listed), the median over the
  /// reliable samples of |IF - o rpm / 60| / (o rpm / 60), how closely the IMF follows its
  /// order line.
  std::vector<double> order_deviation;
};

struct Grid {
  double fs = 0.0;
  double t0 = 0.0;           ///< time of sample 0, s
  std::size_t frame = 1024;  ///< STFT frame; the Hilbert spectrum uses the same bin width
  std::size_t hop = 128;     ///< STFT hop = Hilbert spectrum step
  double fmax = 0.0;         ///< Hz, top of both maps (<= fs/2)
  double band_lo = 0.0, band_hi = 0.0;  ///< Hz, where the dominant track looks
  double hht_bin_hz = 0.0;  ///< the Hilbert spectrum's bin width; 0 = the STFT's, fs / frame
  SmoothArgs hht_smooth{};  ///< display smoothing of the Hilbert map (sift hht --smooth-*)
};

/// STFT (Hann, power) and its largest-bin track inside the band.
[[nodiscard]] TimeFrequency stft_analysis(std::span<const double> x, const Grid& g);
/// EMD-family decomposition, analytic-signal instantaneous frequency, Hilbert energy
/// spectrum on the STFT's bin width and hop, and its dominant track (no continuity penalty).
/// `rpm` (one value per sample) is the shaft speed order masks (emd.mask = "orders:...")
/// follow; with them, order_deviation is filled. The map is smoothed as g.hht_smooth asks; the
/// track and the marginal come from the unsmoothed spectrum.
[[nodiscard]] TimeFrequency hht_analysis(std::span<const double> x, const Grid& g,
                                         const EmdArgs& emd, const std::string& label,
                                         std::span<const double> rpm = {});

/// A simulated channel by name (the names of sim::channels); std::logic_error if absent.
[[nodiscard]] std::vector<double> channel(const sim::Channels& ch, const std::string& name);

/// The most frequent value of the finite entries, in bins of `resolution` Hz (the value the
/// track sits on longest); NaN if none.
[[nodiscard]] double track_mode(std::span<const double> f, double resolution = 0.5);
/// The p-th percentile (0..100) of the finite entries; NaN if none.
[[nodiscard]] double percentile(std::span<const double> v, double p);
/// The `k` strongest local maxima of `values` over `freqs` inside [lo, hi] whose prominence is
/// at least half their height, strongest first, as frequencies (Hz).
[[nodiscard]] std::vector<double> strongest_peaks(std::span<const double> freqs,
                                                  std::span<const double> values, double lo,
                                                  double hi, std::size_t k);

/// A long trace reduced to the minimum and maximum of each of `columns` slices (centre times
/// in t), so that a 300 000-sample signal draws as its envelope rather than as aliased samples.
struct Envelope {
  std::vector<double> t, lo, hi;
};
[[nodiscard]] Envelope envelope(std::span<const double> t, std::span<const double> y,
                                std::size_t columns = 1500);
/// The envelope as one polyline zig-zagging through each column's range.
[[nodiscard]] plot::Line envelope_line(const Envelope& e);
/// envelope_line(envelope(t, y, columns)); short traces are drawn sample by sample.
[[nodiscard]] plot::Line envelope_line(std::span<const double> t, std::span<const double> y,
                                       std::size_t columns = 1500);

/// A file-name part from a label: lower-case letters and digits, runs of anything else as one
/// '_' ("STFT (Hann 512, hop 64)" -> "stft_hann_512_hop_64").
[[nodiscard]] std::string slug(const std::string& label);

/// A heat-map panel of a TimeFrequency (dB), with its dominant track drawn over it.
[[nodiscard]] plot::Panel map_panel(const TimeFrequency& a, const std::string& title,
                                    double db_range = 60.0);

}  // namespace sift::cli::study

namespace sift::cli::study {

class Context;

/// The 1 -> 6 shift sequence of Fig. 10-12 at the paper's 100 rad/s: one shift every 6 s, the
/// 2 -> 3 shift starting at 21 s as in Fig. 12 (quick: every 1.5 s).
struct ShiftPlan {
  std::vector<int> gears{1, 2, 3, 4, 5, 6};
  std::vector<double> times;  ///< start of each shift, s
  double duration = 0.0;      ///< s
  double rpm = 0.0;           ///< constant engine speed
  double fs = 2000.0;         ///< output rate, Hz
};
[[nodiscard]] ShiftPlan paper_sequence(const Context& c);

}  // namespace sift::cli::study
