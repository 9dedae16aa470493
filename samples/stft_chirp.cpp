// SPDX-License-Identifier: GPL-2.0-or-later
// sift::fft: the STFT of a linear chirp beside a steady tone, the chirp's ridge, and Parseval.
//
//   x(t) = cos(2 pi (f0 t + r t^2 / 2)) + 0.5 cos(2 pi 300 t),  f0 = 50 Hz, r = 50 Hz/s,
//   sampled at fs = 1000 Hz for 2 s, so the chirp's frequency f0 + r t runs 50 -> 150 Hz.
//
// A Hann STFT (256 samples, hop 64, peak scaling: a tone of amplitude A reads A) feeds a
// continuity-constrained ridge in 20-200 Hz, which should follow f0 + r t to a small fraction of
// the 3.9 Hz bin spacing, and the strongest peak in 250-350 Hz, which should read 300 Hz, 0.5.
// Parseval's theorem for the one-sided spectrum X of the whole signal (n even):
//   sum x_j^2 = (|X_0|^2 + 2 sum_{0<k<n/2} |X_k|^2 + |X_{n/2}|^2) / n,
// the two sides agreeing to rounding.
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <vector>

#include "sift/fft/peaks.hpp"
#include "sift/fft/plan.hpp"
#include "sift/fft/stft.hpp"

namespace fft = sift::fft;

int main() {
  constexpr double fs = 1000.0, f0 = 50.0, rate = 50.0, tone = 300.0;
  constexpr std::size_t n = 2000;
  std::vector<double> x(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double t = static_cast<double>(j) / fs;
    x[j] = std::cos(2.0 * std::numbers::pi * (f0 * t + 0.5 * rate * t * t)) +
           0.5 * std::cos(2.0 * std::numbers::pi * tone * t);
  }

  // The magnitude spectrogram, frames x bins, and the two readings taken from it.
  const fft::StftOptions opts{.frame_size = 256, .hop_size = 64, .sample_rate = fs};
  const auto s = fft::spectrogram(x, opts, fft::SpectrumScaling::peak);
  const auto ridge =
      fft::track_ridge(s, {.band = {.fmin = 20.0, .fmax = 200.0}, .max_rate = 100.0});
  const auto steady = fft::dominant_track(s, {.band = {.fmin = 250.0, .fmax = 350.0}});

  std::printf("stft: %zu frames x %zu bins, bin spacing %.6f Hz\n", s.frames(), s.bins(),
              s.freqs[1]);
  std::printf("time_s ridge_hz chirp_hz\n");
  double worst = 0.0;
  for (std::size_t k = 0; k < s.frames(); ++k) {
    const double t = ridge.times[k];
    if (t < 0.2 || t > 1.8) continue;  // frames that reach into the padding at either end
    const double truth = f0 + rate * t;
    worst = std::max(worst, std::abs(ridge.freqs[k] - truth));
    if (k % 8 == 0) std::printf("%.3f %.6f %.6f\n", t, ridge.freqs[k], truth);
  }
  std::printf("ridge: largest error over 0.2-1.8 s %.6f Hz\n", worst);
  const std::size_t mid = s.frames() / 2;
  std::printf("tone: %.6f Hz, amplitude %.6f at t = %.3f s\n", steady.freqs[mid],
              steady.values[mid], steady.times[mid]);

  // Parseval on the whole signal, with a plan (forward unscaled: X_k = sum_j x_j e^{-2 pi i jk/n}).
  const fft::RealPlan plan(n);
  std::vector<std::complex<double>> spectrum(plan.spectrum_size());
  plan.forward(x, spectrum);
  double time_energy = 0.0, spectrum_energy = 0.0;
  for (double v : x) time_energy += v * v;
  for (std::size_t k = 0; k < spectrum.size(); ++k) {
    const double weight = (k == 0 || k == n / 2) ? 1.0 : 2.0;
    spectrum_energy += weight * std::norm(spectrum[k]);
  }
  spectrum_energy /= static_cast<double>(n);
  const bool parseval_ok = std::abs(time_energy - spectrum_energy) <= 1e-12 * time_energy;
  std::printf("parseval: sum x^2 = %.9f, spectrum = %.9f, %s\n", time_energy, spectrum_energy,
              parseval_ok ? "equal to rounding" : "DIFFERENT");
  return parseval_ok ? 0 : 1;
}
