// SPDX-License-Identifier: GPL-2.0-or-later
// The frame loop shared by stft(), spectrogram() and welch(): frame geometry, edge padding,
// detrending and windowing into one scratch buffer, and the forward FFT of one frame.
#pragma once

#include <cmath>
#include <complex>
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "sift/fft/plan.hpp"
#include "sift/fft/stft.hpp"

namespace sift::fft::detail {

/// Where the frames of an n-sample signal lie.
struct FrameGeometry {
  std::size_t n = 0;       ///< signal length
  std::size_t frame = 0;   ///< frame_size
  std::size_t hop = 0;     ///< effective hop
  std::size_t nfft = 0;    ///< DFT length
  std::size_t left = 0;    ///< samples of centring pad before x[0] (frame/2 or 0)
  std::size_t frames = 0;  ///< number of frames
  /// Length of the padded signal the frames tile: left + n + right pad + end padding.
  [[nodiscard]] std::size_t covered() const noexcept {
    return frames == 0 ? 0 : (frames - 1) * hop + frame;
  }
};
[[nodiscard]] FrameGeometry frame_geometry(std::size_t n, const StftOptions& opts);

/// Times of the frames, s (scipy's convention: k hop / fs when centred, else
/// (k hop + frame/2) / fs with frame/2 taken as a real number).
[[nodiscard]] std::vector<double> frame_times(const FrameGeometry& g, double sample_rate);

/// Computes Z_k = DFT(w x_k) / sum(w) for frame k, one frame at a time, with one cached plan
/// and one scratch buffer (not thread-safe: one analyser per thread).
class FrameAnalyzer {
 public:
  FrameAnalyzer(std::span<const double> x, const StftOptions& opts);
  [[nodiscard]] const FrameGeometry& geometry() const noexcept { return g_; }
  [[nodiscard]] double window_sum() const noexcept { return sum_; }
  [[nodiscard]] double window_sum_squares() const noexcept { return sum_sq_; }
  /// Writes the opts.bins() bins of frame k into out.
  void analyze(std::size_t k, std::span<std::complex<double>> out);

 private:
  std::span<const double> x_;
  FrameGeometry g_;
  Padding padding_;
  Detrend detrend_;
  std::vector<double> window_;  // pre-divided by sum(w)
  std::vector<double> buffer_;  // nfft samples; the tail beyond frame_size stays zero
  std::shared_ptr<const RealPlan> plan_;
  double sum_ = 0.0;
  double sum_sq_ = 0.0;
};

/// scale_magnitude() from the complex value: power modes use |z|^2 directly and amplitude
/// modes sqrt(|z|^2) (std::abs calls hypot, several times slower, and overflow cannot occur
/// for finite frames of finite samples scaled by 1/sum(w)).
[[nodiscard]] inline double scaled_value(std::complex<double> z, std::size_t bin, std::size_t nfft,
                                         SpectrumScaling scaling, double psd_factor) noexcept {
  const double p = std::norm(z);
  const bool interior = bin > 0 && !(nfft % 2 == 0 && bin == nfft / 2);
  const double c = interior ? 2.0 : 1.0;
  switch (scaling) {
    case SpectrumScaling::peak:
      return c * std::sqrt(p);
    case SpectrumScaling::rms:
      return std::sqrt(c * p);
    case SpectrumScaling::power:
      return c * p;
    case SpectrumScaling::psd:
      return c * p * psd_factor;
    case SpectrumScaling::magnitude:
      return std::sqrt(p);
  }
  return p;
}

}  // namespace sift::fft::detail
