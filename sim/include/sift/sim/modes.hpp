// SPDX-License-Identifier: GPL-2.0-or-later
// Modal analysis of a LinearModel from the state-space complex eigenproblem (paper Eq. 6-7),
// eigenvalue sensitivities to the inertias (Eq. 8-11 as first-order perturbation theory), the
// transient natural frequencies of a system with a scheduled absorber (Fig. 18/19) and
// frequency responses between a torque and a coordinate.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sift/sim/network.hpp"

namespace sift::sim {

/// One mode: an eigenvalue of Im >= 0 (a conjugate pair) or a non-oscillating pair.
struct Mode {
  std::complex<double> eigenvalue;  ///< λ = h + iω_d, 1/s
  double frequency = 0.0;           ///< Im(λ)/2π, Hz; 0 for non-oscillating modes
  double damping_paper = 0.0;  ///< −Re(λ)/Im(λ) (the paper's ζ); +inf if Im(λ) = 0 and Re(λ) < 0
  double damping = 0.0;        ///< −Re(λ)/|λ| (the usual ζ); 0 for a rigid-body mode
  bool rigid = false;          ///< |λ| below the zero threshold: free rotation
  Eigen::VectorXcd shape;  ///< ψ̃ over the DOFs, scaled so the largest |entry| is 1 (real > 0)
};

struct ModalOptions {
  /// |λ| < zero_tolerance · max|λ| counts as zero (rigid body; a defective double zero splits by
  /// ~sqrt(eps)·max|λ|).
  double zero_tolerance = 1e-6;
};

/// The n modes of an n-DOF model, sorted by frequency (rigid and non-oscillating first).
[[nodiscard]] std::vector<Mode> modes(const LinearModel& model, const ModalOptions& opts = {});

/// dλ_r/dJ for every mode r (rows) and every physical node (columns, Network::nodes order):
/// dλ = −yᵀ(λ² dM)x / yᵀ(2λM + C)x with right eigenvector x = ψ̃ and left eigenvector y of
/// the quadratic problem; M, C, K are symmetric, so y = x (unconjugated). Rigid modes get 0.
[[nodiscard]] Eigen::MatrixXcd inertia_sensitivities(const Network& net, const LinearModel& model,
                                                     std::span<const Mode> m,
                                                     InertiaVariant variant);

/// Quantity measured by a frequency response.
enum class Response { angle, velocity, acceleration };

/// "angle", "velocity", "acceleration"; parse_response() is its inverse and throws
/// std::invalid_argument listing the names.
[[nodiscard]] std::string to_string(Response v);
[[nodiscard]] Response parse_response(std::string_view name);

/// Output coordinate: θ_a (b empty) or θ_a − θ_b of named nodes/absorbers.
struct Coordinate {
  std::string a, b;
};

/// H(f) = out(f) / T_in for a harmonic torque at node `input`, f in Hz (each > 0).
[[nodiscard]] std::vector<std::complex<double>> frf(const LinearModel& model,
                                                    const std::string& input,
                                                    const Coordinate& output,
                                                    std::span<const double> frequencies,
                                                    Response quantity = Response::angle);

/// Natural frequencies (Hz, oscillating modes only, ascending) at each time of an rpm track:
/// the absorbers are retuned to each rpm (their TuningScheme), the rest is fixed.
struct TransientFrequencies {
  std::vector<double> time, rpm;
  Eigen::MatrixXd frequency;  ///< rows = times, cols = oscillating modes (NaN where missing)
};
[[nodiscard]] TransientFrequencies transient_frequencies(const Network& net,
                                                         std::span<const double> time,
                                                         std::span<const double> rpm,
                                                         InertiaVariant variant);

}  // namespace sift::sim
