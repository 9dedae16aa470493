// SPDX-License-Identifier: GPL-2.0-or-later
// Instantaneous amplitude, phase and frequency of intrinsic mode functions, by four methods:
//   analytic  the analytic signal z = x + i H{x} (FFT Hilbert transform, fft::analytic_signal);
//   nht       the normalised Hilbert transform (Huang, Wu, Long, Shen, Chen & Kuo 2009, "On
//             instantaneous frequency", Adv. Adapt. Data Anal. 1(2) 177-229, section 3): the IMF
//             is divided by the cubic-spline envelope of its absolute extrema until that envelope
//             is flat, and the Hilbert phase is taken of the normalised (FM) part;
//   dq        direct quadrature (same paper, section 4): phase = atan2(q, F) with F the
//             normalised part and q = +-sqrt(1 - F^2), the sign set by the quarter of the wave;
//   gzc       the generalised zero-crossing estimate (same paper, section 6): periods from the
//             zero crossings and extrema, averaged over the quarter, half and whole waves that
//             hold each point, with weights 4, 2, 1.
// Every convention (end treatment, reliability flags, units) is in docs/conventions-hht.md.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sift/hht/decomposition.hpp"
#include "sift/hht/options.hpp"

namespace sift::hht {

/// How the instantaneous attributes are estimated.
enum class FrequencyMethod { analytic, nht, dq, gzc };

/// How the frequency is taken from the phase (not used by gzc, whose frequency is direct).
enum class PhaseDerivative {
  central,  ///< (phi[i+1] - phi[i-1]) / (2 dt) on the unwrapped phase; one-sided at the ends
  robust,   ///< arg(z[i+1] conj z[i-1]) / (2 dt): no unwrapping needed; only for f < fs/4
};

/// What is done at the ends before the FFT Hilbert transform (analytic, nht).
enum class EndTreatment {
  none,    ///< the transform sees the samples as they are (periodic wrap-around)
  mirror,  ///< even reflection about the first and last extremum, end_extension samples per
           ///< side, removed after the transform (docs/conventions-hht.md, "Ends")
};

/// Reliability flags, one bit each (InstantaneousTrack::flags).
enum InstantaneousFlag : std::uint8_t {
  kNegativeFrequency = 1,  ///< f < 0: the phase ran backwards (riding waves, noise)
  kLowAmplitude = 2,       ///< a < amplitude_floor * max(a): the phase is dominated by noise
  kEnd = 4,                ///< within end_guard samples of either end
  kAboveNyquist = 8,       ///< f > fs / 2: not a resolvable frequency
  kInterpolated = 16,      ///< dq only: phase interpolated across an extremum (not unreliable)
};
/// The flags that make a sample unreliable (all but kInterpolated).
inline constexpr std::uint8_t kUnreliable =
    kNegativeFrequency | kLowAmplitude | kEnd | kAboveNyquist;

struct InstantaneousOptions {
  FrequencyMethod method = FrequencyMethod::analytic;
  double sample_rate = 1.0;  ///< Hz, (0, inf)
  PhaseDerivative derivative = PhaseDerivative::central;
  EndTreatment end_treatment = EndTreatment::mirror;
  /// Samples added at each end by EndTreatment::mirror, [0, inf); 0 = automatic: n / 2, capped
  /// by what one reflection about the end extremum can supply.
  std::size_t end_extension = 0;
  /// Samples flagged kEnd at each end, [0, inf); kAutoEndGuard = one mean period of the IMF
  /// (2 n / zero crossings, at most n / 4).
  std::size_t end_guard = kAutoEndGuard;
  /// Relative amplitude below which kLowAmplitude is set, [0, 1).
  double amplitude_floor = 0.01;
  /// Centred moving average of the frequency over this many samples (odd), [1, inf); 1 = none.
  /// The window shrinks symmetrically near the ends.
  std::size_t smoothing = 1;
  /// nht/dq: stop normalising when max |envelope - 1| <= this, (0, 1).
  double normalisation_tolerance = 1e-6;
  /// nht/dq: at most this many normalisation passes, [1, 100].
  unsigned normalisation_iterations = 10;
  /// nht/dq/gzc amplitude: the interpolant through the absolute extrema.
  Spline envelope_spline = Spline::not_a_knot;
  /// dq: samples with |F| > this get their phase interpolated linearly from the neighbouring
  /// samples (the arcsine is ill-conditioned near an extremum), (0, 1].
  double dq_limit = 0.95;

  static constexpr std::size_t kAutoEndGuard = static_cast<std::size_t>(-1);
  /// Throws std::invalid_argument("hht::InstantaneousOptions: <field> = <value> not in ...").
  void validate() const;
};

/// The instantaneous attributes of one IMF, one value per sample.
struct InstantaneousTrack {
  std::vector<double> amplitude;    ///< signal units, >= 0
  std::vector<double> phase;        ///< rad, unwrapped (x ~ a cos(phase))
  std::vector<double> frequency;    ///< Hz
  std::vector<std::uint8_t> flags;  ///< InstantaneousFlag bits
};

/// The instantaneous attributes of every IMF: n x K matrices, column k for IMF k.
struct Instantaneous {
  Eigen::MatrixXd amplitude;  ///< signal units
  Eigen::MatrixXd phase;      ///< rad, unwrapped
  Eigen::MatrixXd frequency;  ///< Hz
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic> flags;
  double sample_rate = 1.0;  ///< Hz
  [[nodiscard]] std::size_t samples() const noexcept {
    return static_cast<std::size_t>(amplitude.rows());
  }
  [[nodiscard]] std::size_t imfs() const noexcept {
    return static_cast<std::size_t>(amplitude.cols());
  }
  [[nodiscard]] bool reliable(std::size_t i, std::size_t k) const noexcept {
    return (flags(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) & kUnreliable) == 0;
  }
};

/// The attributes of one IMF (finite samples; std::invalid_argument otherwise). n = 0 gives
/// empty vectors; n <= 2 gives zero frequency, flagged kEnd.
[[nodiscard]] InstantaneousTrack instantaneous(std::span<const double> imf,
                                               const InstantaneousOptions& opts = {});
/// The attributes of every column of `imfs` (n x K).
[[nodiscard]] Instantaneous instantaneous(const Eigen::Ref<const Eigen::MatrixXd>& imfs,
                                          const InstantaneousOptions& opts = {});
/// The attributes of every IMF of a decomposition (the residue is not included).
[[nodiscard]] Instantaneous instantaneous(const Decomposition& d,
                                          const InstantaneousOptions& opts = {});

/// The normalisation of Huang et al. (2009): x = amplitude * fm with |fm| <= 1 (clipped), the
/// amplitude being the product of the successive envelopes.
struct Normalised {
  std::vector<double> amplitude;
  std::vector<double> fm;
  unsigned iterations = 0;  ///< envelopes divided out
};
[[nodiscard]] Normalised normalise(std::span<const double> imf,
                                   const InstantaneousOptions& opts = {});

/// "analytic", "nht", "dq", "gzc"; parse_frequency_method() is its inverse and throws
/// std::invalid_argument listing the names.
[[nodiscard]] std::string to_string(FrequencyMethod v);
[[nodiscard]] FrequencyMethod parse_frequency_method(std::string_view name);
/// "central", "robust"; parse_phase_derivative() is its inverse and throws std::invalid_argument
/// listing the names.
[[nodiscard]] std::string to_string(PhaseDerivative v);
[[nodiscard]] PhaseDerivative parse_phase_derivative(std::string_view name);
/// "none", "mirror"; parse_end_treatment() is its inverse and throws std::invalid_argument listing
/// the names.
[[nodiscard]] std::string to_string(EndTreatment v);
[[nodiscard]] EndTreatment parse_end_treatment(std::string_view name);

}  // namespace sift::hht
