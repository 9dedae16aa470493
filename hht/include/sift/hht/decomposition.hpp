// SPDX-License-Identifier: GPL-2.0-or-later
// The result of an EMD-family decomposition: IMFs column-wise, the residue apart, and the
// diagnostics of each IMF and of the whole.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace sift::hht {

/// Why the sifting of one IMF ended.
enum class SiftStop {
  fixed,         ///< the fixed number of siftings was done
  s_number,      ///< the S-number criterion held (stable counts S times, then an IMF)
  cauchy_sd,     ///< Cauchy SD fell below its threshold
  rilling,       ///< Rilling's theta1/theta2/alpha criterion held
  max_siftings,  ///< the cap was reached first (not converged)
  few_extrema,   ///< the candidate had too few extrema for envelopes (fewer than three; under
                 ///< emd.m's conventions also too few to mirror, under emd 0.4's fewer than two
                 ///< maxima or minima)
  fix_h,         ///< |extrema - zero crossings| <= 1 held for S siftings in a row
  pyemd,         ///< PyEMD's check_imf and extrema/zero-crossing test held
};
inline constexpr std::size_t kSiftStopCount = 8;

/// Why the decomposition ended.
enum class DecompositionStop {
  too_few_samples,  ///< n <= 3: nothing to sift
  max_imfs,         ///< the IMF count reached max_imfs (or the automatic count)
  few_extrema,      ///< the residue is monotone or has fewer than three extrema
  energy_ratio,     ///< the signal-to-residue energy ratio exceeded max_energy_ratio_db
  small_residue,    ///< the residue (or, emd 0.4, the last IMF) fell below amplitude_floor,
                    ///< range_threshold or total_power_threshold
};
inline constexpr std::size_t kDecompositionStopCount = 5;

/// The enumerators' own spellings ("max_siftings", "few_extrema", ...); parse_<enum>() is the
/// inverse and throws std::invalid_argument listing the names.
[[nodiscard]] std::string to_string(SiftStop v);
[[nodiscard]] SiftStop parse_sift_stop(std::string_view name);
[[nodiscard]] std::string to_string(DecompositionStop v);
[[nodiscard]] DecompositionStop parse_decomposition_stop(std::string_view name);

struct ImfStats {
  /// Siftings done. Ensembles: the largest count over members.
  unsigned siftings = 0;
  /// The rule that fired. Ensembles: the one that fired for most members.
  SiftStop stop = SiftStop::max_siftings;
  /// False if the cap was reached (ensembles: for any member).
  bool converged = false;
  std::size_t maxima = 0;          ///< of the returned IMF
  std::size_t minima = 0;          ///< of the returned IMF
  std::size_t zero_crossings = 0;  ///< of the returned IMF
  /// sum imf^2 / sum over all components (IMFs and residue) of sum c^2, in [0, 1].
  double energy_share = 0.0;
};

/// IMFs stored column-wise: imfs.col(k) is IMF k + 1 (the fastest first), contiguous.
struct Decomposition {
  Eigen::MatrixXd imfs;         ///< n x K
  Eigen::VectorXd residual;     ///< n; imfs.rowwise().sum() + residual == input (to rounding)
  std::vector<ImfStats> stats;  ///< one per IMF
  /// Ensembles with ensemble_std: n x K standard deviation over members of each IMF's member
  /// estimates; empty otherwise.
  Eigen::MatrixXd imf_std;
  DecompositionStop stop = DecompositionStop::too_few_samples;
  /// Huang et al. (1998) orthogonality index over IMFs and residue:
  /// sum_{j != k} <c_j, c_k> / sum x^2 (0 for a zero signal).
  double orthogonality_index = 0.0;
  /// emd.m's io(): (1/2) sum_{j != k} |<c_j, c_k>| / sum x^2 over IMFs and residue (absolute
  /// values, so cancelling pairs cannot hide each other; 0 for a zero signal).
  double orthogonality_emdm = 0.0;
  /// Energy leak: sum over IMFs and residue of ||c||^2, over ||x||^2. 1 for orthogonal
  /// components; well above 1 means components that cancel each other (0 for a zero signal).
  double energy_leak = 0.0;
  /// IMFs whose extrema and zero crossings differ by more than one (not IMFs by Huang's count).
  std::size_t non_imfs = 0;
  /// ||x - (sum imfs + residual)||_2 / ||x||_2 (absolute if x == 0).
  double reconstruction_error = 0.0;

  [[nodiscard]] std::span<const double> imf(std::size_t k) const;
  [[nodiscard]] std::size_t size() const noexcept { return static_cast<std::size_t>(imfs.cols()); }
  [[nodiscard]] bool all_converged() const noexcept;
};

}  // namespace sift::hht
