// SPDX-License-Identifier: GPL-2.0-or-later
// Analysis windows and their correction factors (docs/conventions-fft.md, "Windows").
// Definitions follow scipy.signal.windows (checked against it to 1e-14 in window_test.cpp).
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace sift::fft {

/// Window shapes. With M = n - 1 (symmetric) or M = n (periodic) and k in [0, n):
/// rectangular 1; hann 0.5 - 0.5 cos(2 pi k/M); hamming 0.54 - 0.46 cos(2 pi k/M);
/// blackman 0.42 - 0.5 cos + 0.08 cos(2x); blackman_harris 4-term (0.35875, 0.48829, 0.14128,
/// 0.01168); flat_top 5-term (scipy's flattop); kaiser I0(beta sqrt(1 - (2k/M - 1)^2))/I0(beta);
/// tukey(alpha): cosine tapers over alpha*M/2 samples at each end, flat in between.
enum class Window {
  rectangular,
  hann,
  hamming,
  blackman,
  blackman_harris,
  flat_top,
  kaiser,
  tukey
};

/// `periodic` (DFT-even, scipy's fftbins=True, the default for spectral analysis: the n-point
/// window is the (n+1)-point symmetric one without its last sample) or `symmetric` (filter
/// design, w[k] == w[n-1-k]).
enum class Symmetry { periodic, symmetric };

/// A window with its parameters.
struct WindowSpec {
  Window kind = Window::hann;
  Symmetry symmetry = Symmetry::periodic;
  double beta = 8.6;   ///< Kaiser shape, [0, 100]; ignored by the other windows
  double alpha = 0.5;  ///< Tukey taper fraction, [0, 1] (0 = rectangular, 1 = Hann)
  /// Throws std::invalid_argument naming the field when beta or alpha is out of range.
  void validate() const;
};

/// The n samples of the window, n in [1, inf). n == 1 gives {1.0}.
[[nodiscard]] std::vector<double> make_window(const WindowSpec& spec, std::size_t n);

/// Sums and correction factors of a window w of length n (docs/conventions-fft.md).
struct WindowFactors {
  double sum = 0.0;            ///< S1 = sum w[k]
  double sum_squares = 0.0;    ///< S2 = sum w[k]^2
  double coherent_gain = 0.0;  ///< S1 / n: gain applied to a bin-centred tone's amplitude
  /// n / S1: multiply |X_k|/n by it (or |X_k| by 1/S1) to read a tone's amplitude.
  double amplitude_correction = 0.0;
  /// sqrt(n / S2): multiply a windowed RMS by it to restore the RMS of broadband signals.
  double energy_correction = 0.0;
  double enbw_bins = 0.0;  ///< equivalent noise bandwidth n S2 / S1^2, in bins (Hann: 1.5)
};
/// Throws std::invalid_argument if w is empty or sums to zero.
[[nodiscard]] WindowFactors window_factors(std::span<const double> w);

/// Name as used by the CLI and the docs: "rectangular", "hann", "hamming", "blackman",
/// "blackman_harris", "flat_top", "kaiser", "tukey".
[[nodiscard]] std::string to_string(Window w);
/// Inverse of to_string(); also accepts "boxcar", "rect", "hanning", "blackmanharris",
/// "flattop". Throws std::invalid_argument listing the names for an unknown one.
[[nodiscard]] Window parse_window(std::string_view name);
/// "periodic", "symmetric"; parse_symmetry() is its inverse and throws std::invalid_argument
/// listing the names.
[[nodiscard]] std::string to_string(Symmetry v);
[[nodiscard]] Symmetry parse_symmetry(std::string_view name);

}  // namespace sift::fft
