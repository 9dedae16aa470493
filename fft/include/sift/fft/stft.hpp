// SPDX-License-Identifier: GPL-2.0-or-later
// Short-time Fourier transform, its inverse and magnitude spectrograms.
// Every convention (framing, centring, padding, scaling) is in docs/conventions-fft.md.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sift/fft/plan.hpp"
#include "sift/fft/types.hpp"
#include "sift/fft/window.hpp"

namespace sift::fft {

/// What fills the samples outside [0, n) that a centred frame reaches.
/// `zeros`: 0 (scipy boundary='zeros'); `reflect`: mirror about the end samples without
/// repeating them, x[-i] = x[i], x[n-1+i] = x[n-1-i] (numpy 'reflect', scipy 'even').
enum class Padding { zeros, reflect };

/// Per-frame detrending before the window is applied: `constant` subtracts the frame mean.
enum class Detrend { none, constant };

/// "zeros", "reflect"; parse_padding() is its inverse and throws std::invalid_argument listing the
/// names.
[[nodiscard]] std::string to_string(Padding v);
[[nodiscard]] Padding parse_padding(std::string_view name);
/// "none", "constant"; parse_detrend() is its inverse and throws std::invalid_argument listing the
/// names.
[[nodiscard]] std::string to_string(Detrend v);
[[nodiscard]] Detrend parse_detrend(std::string_view name);

/// Scaling of a magnitude spectrogram, for a one-sided spectrum of real input
/// (docs/conventions-fft.md, "Output scalings"). With Z = DFT(w x) / sum(w) and
/// c_k = 2 for 0 < k < nfft/2 (1 for DC and, when nfft is even, the Nyquist bin):
/// - `peak`:  c_k |Z_k|; a tone A cos(2 pi f t) on a bin centre reads A;
/// - `rms`:   c_k |Z_k| / sqrt(2) for 0 < k < nfft/2, |Z_k| on DC and Nyquist; the tone
///            reads A/sqrt(2), a DC offset reads itself;
/// - `power`: rms^2, units V^2 (a tone's mean-square power A^2/2);
/// - `psd`:   c_k |DFT(w x)_k|^2 / (fs sum(w^2)), V^2/Hz (scipy's 'density'); summing it times
///            fs/nfft over the bins gives the mean-square value of broadband input;
/// - `magnitude`: |Z_k| itself, abs() of scipy.signal.stft's output (no one-sided factor).
enum class SpectrumScaling { peak, rms, power, psd, magnitude };

/// "peak", "rms", "power", "psd", "magnitude".
[[nodiscard]] std::string to_string(SpectrumScaling s);
/// Inverse of to_string(); throws std::invalid_argument listing the names otherwise.
[[nodiscard]] SpectrumScaling parse_spectrum_scaling(std::string_view name);
/// True for the scalings in units of amplitude (peak, rms, magnitude), false for power and psd.
[[nodiscard]] constexpr bool is_amplitude(SpectrumScaling s) noexcept {
  return s == SpectrumScaling::peak || s == SpectrumScaling::rms || s == SpectrumScaling::magnitude;
}

/// STFT framing and windowing. Frame k covers samples [k hop - c, k hop - c + frame_size),
/// where c = frame_size/2 (integer division) when `center`, else 0.
struct StftOptions {
  std::size_t frame_size = 1024;       ///< window length, samples, [1, 2^31)
  std::size_t hop_size = 256;          ///< samples between frames, [1, frame_size]; 0 = use overlap
  std::size_t overlap = 0;             ///< [0, frame_size), only read when hop_size == 0
  std::size_t nfft = 0;                ///< DFT length, [frame_size, 2^31); 0 = frame_size
  WindowSpec window{};                 ///< periodic Hann by default
  bool center = true;                  ///< frames centred on k*hop; pad frame_size/2 at both ends
  Padding padding = Padding::reflect;  ///< content of the centring pad
  bool pad_end = false;  ///< zero-fill the tail so the last partial frame is kept (scipy padded)
  Detrend detrend = Detrend::none;
  double sample_rate = 1.0;  ///< Hz, (0, inf); only scales the axes and the PSD
  /// Planner rigour of the frame FFT: `measure` times candidate algorithms once per size (use
  /// with import_wisdom/export_wisdom to keep the result between runs). Results agree to
  /// rounding either way; only speed differs.
  Rigor rigor = Rigor::estimate;

  /// Throws std::invalid_argument("fft::StftOptions: <field> = <value> not in <range>").
  void validate() const;
  /// The effective hop: hop_size, or frame_size - overlap when hop_size == 0.
  [[nodiscard]] std::size_t hop() const noexcept;
  /// The effective DFT length: nfft, or frame_size when nfft == 0.
  [[nodiscard]] std::size_t fft_size() const noexcept;
  /// Number of one-sided bins, fft_size()/2 + 1.
  [[nodiscard]] std::size_t bins() const noexcept { return fft_size() / 2 + 1; }

  /// scipy.signal.stft's defaults: nperseg samples, noverlap = nperseg/2, periodic Hann,
  /// boundary='zeros', padded=True, detrend=False, complex scaling 'spectrum' (1/sum(w)).
  [[nodiscard]] static StftOptions scipy(std::size_t nperseg = 256, double sample_rate = 1.0);
};

/// Complex STFT: `values` is frames x bins (row-major, one contiguous row per frame), scaled
/// like scipy.signal.stft's default: Z[k][b] = DFT_b(w * frame_k) / sum(w).
/// So `values` equals scipy's Zxx transposed.
struct Spectrogram {
  RowMatrix<std::complex<double>> values;
  std::vector<double> times;  ///< s, one per frame: the frame-centre time (see conventions)
  std::vector<double> freqs;  ///< Hz, one per bin: b * sample_rate / nfft
  [[nodiscard]] std::size_t frames() const noexcept {
    return static_cast<std::size_t>(values.rows());
  }
  [[nodiscard]] std::size_t bins() const noexcept {
    return static_cast<std::size_t>(values.cols());
  }
};

/// Magnitude spectrogram in one of the SpectrumScaling units, frames x bins, row-major.
struct MagnitudeSpectrogram {
  RowMatrix<double> values;
  std::vector<double> times;  ///< s
  std::vector<double> freqs;  ///< Hz
  SpectrumScaling scaling = SpectrumScaling::peak;
  [[nodiscard]] std::size_t frames() const noexcept {
    return static_cast<std::size_t>(values.rows());
  }
  [[nodiscard]] std::size_t bins() const noexcept {
    return static_cast<std::size_t>(values.cols());
  }
};

/// Number of frames the STFT of n samples has under `opts` (0 when no full frame fits and
/// pad_end is false; the empty signal has 0 frames).
[[nodiscard]] std::size_t frame_count(std::size_t n, const StftOptions& opts);

/// The complex STFT of x (any length; NaN/Inf propagate to the frames holding them). One cached
/// plan, no allocation per frame.
[[nodiscard]] Spectrogram stft(std::span<const double> x, const StftOptions& opts = {});
/// Same, into `out`, reusing its storage when the shape is unchanged (no allocation then).
void stft(std::span<const double> x, const StftOptions& opts, Spectrogram& out);

/// A magnitude spectrogram of x, computed frame by frame without storing the complex STFT.
[[nodiscard]] MagnitudeSpectrogram spectrogram(std::span<const double> x,
                                               const StftOptions& opts = {},
                                               SpectrumScaling scaling = SpectrumScaling::peak);
/// Converts a complex STFT (made with `opts`) to a magnitude spectrogram.
[[nodiscard]] MagnitudeSpectrogram magnitude(const Spectrogram& s, const StftOptions& opts,
                                             SpectrumScaling scaling);

/// Inverse STFT by weighted overlap-add: each frame's inverse DFT (first frame_size samples)
/// is multiplied by the window and summed; the sum is divided by sum_k w^2(t - k hop). This
/// inverts stft() exactly whenever that sum is non-zero (NOLA), COLA or not. Returns `length`
/// samples (default: every sample the frames cover, minus the centring pad); samples no frame
/// covers with a non-zero window weight are 0. Detrending cannot be undone.
/// Throws std::invalid_argument if s does not have opts.bins() columns or the window/hop
/// violate NOLA.
[[nodiscard]] std::vector<double> istft(const Spectrogram& s, const StftOptions& opts,
                                        std::optional<std::size_t> length = std::nullopt);

/// True when sum_k w^2[j + k hop] > 1e-10 max(w^2) for every j (istft can invert).
[[nodiscard]] bool satisfies_nola(std::span<const double> window, std::size_t hop);
/// True when sum_k w[j + k hop] is the same for every j to a relative 1e-10.
[[nodiscard]] bool satisfies_cola(std::span<const double> window, std::size_t hop);

/// Scales a one-sided magnitude |Z_b| (Z = DFT(w x)/sum(w)) of bin b (of `bins`, for a DFT of
/// length nfft) into `scaling` units. `psd_factor` = sum(w)^2 / (fs sum(w^2)).
[[nodiscard]] double scale_magnitude(double abs_z, std::size_t bin, std::size_t nfft,
                                     SpectrumScaling scaling, double psd_factor) noexcept;

}  // namespace sift::fft
