// SPDX-License-Identifier: GPL-2.0-or-later
// The analytic signal through the FFT, with scipy.signal.hilbert's definition.
#pragma once

#include <complex>
#include <span>
#include <vector>

namespace sift::fft {

/// Analytic signal z = x + i H{x} of real x (length n in [1, inf)):
/// z = ifft(fft(x) * h) with h[0] = 1; h[k] = 2 for 1 <= k < n/2 (n even) or k <= (n-1)/2
/// (n odd); h[n/2] = 1 for even n; h = 0 for the negative frequencies. This is
/// scipy.signal.hilbert's definition: Re z == x exactly up to rounding, and for a tone that
/// completes a whole number of periods cos -> cos + i sin. Uses cached plans; thread-safe.
[[nodiscard]] std::vector<std::complex<double>> analytic_signal(std::span<const double> x);
/// Allocation-free form: `out` must have x.size() elements (std::invalid_argument otherwise).
void analytic_signal(std::span<const double> x, std::span<std::complex<double>> out);

/// The Hilbert transform H{x} = Im(analytic_signal(x)).
[[nodiscard]] std::vector<double> hilbert_transform(std::span<const double> x);

}  // namespace sift::fft
