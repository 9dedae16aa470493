// SPDX-License-Identifier: GPL-2.0-or-later
// Options of the empirical mode decomposition and of its noise-assisted variants. Every choice
// is explicit; docs/conventions-emd.md lists the defaults and where each comes from.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sift::hht {

/// Interpolant through the extrema that makes an envelope.
enum class Spline {
  not_a_knot,  ///< cubic spline, not-a-knot ends (MATLAB `spline`, emd.m, libeemd, PyEMD)
  natural,     ///< cubic spline, zero second derivative at both ends
  pchip,       ///< shape-preserving piecewise cubic Hermite (Fritsch-Carlson, MATLAB `pchip`);
               ///< default (docs/conventions-emd.md, "Choosing the default")
  akima,       ///< Akima (1970) piecewise cubic: reproduces straight lines, little overshoot
};

/// What the envelopes do beyond the first and last extremum.
enum class Boundary {
  mirror,                ///< mirror N extrema about the end extremum or the end point
                         ///< (Rilling & Flandrin's emd.m rule); default, N = mirror_extrema
  linear_extrapolation,  ///< a knot at each end sample, moved out to the line through the two
                         ///< nearest extrema when that is more extreme (Wu & Huang 2009,
                         ///< libeemd 1.4.1; with fewer than two extrema the end sample itself)
  none,                  ///< the end samples themselves are knots of both envelopes
  antisymmetric,         ///< odd reflection about the end sample: x(-t) = 2 x(0) - x(t)
  reflect_extrema,       ///< extremum positions reflected about the outermost extremum, its
                         ///< value repeated, until past the end (the emd package's
                         ///< get_padded_extrema with its defaults)
};

/// Rule that ends the sifting of one IMF (always under SiftingOptions::max_siftings).
enum class StopRule {
  fixed,      ///< exactly `fixed_siftings` siftings (libeemd with S = 0, PyEMD FIXE)
  s_number,   ///< the S-number (Huang et al. 2003, as libeemd 1.4.1 computes it): the counts of
              ///< maxima, minima and zero crossings change by at most one in all for S
              ///< successive siftings, and then extrema and zero crossings differ by at most one
  fix_h,      ///< S successive siftings each leaving |extrema - zero crossings| <= 1, counts
              ///< allowed to change (emd.m's FIX_H, PyEMD's FIXE_H; Sift's "S-number" before 0.2)
  cauchy_sd,  ///< SD = sum (h_{k-1} - h_k)^2 / sum h_{k-1}^2 < sd_threshold (Huang 1998,
              ///< in the ratio-of-sums form MATLAB's SiftRelativeTolerance uses)
  rilling,    ///< |mean| / amplitude < theta1 except on a fraction alpha of the samples, and
              ///< < theta2 everywhere, and |extrema - zero crossings| <= 1 (Rilling, Flandrin &
              ///< Goncalves 2003; emd.m default)
  pyemd,      ///< PyEMD's check_imf and |extrema - zero crossings| < 2: every maximum knot >= 0
              ///< and minimum knot <= 0, and one of scaled variance < svar_threshold,
              ///< sum ((h_k - h_{k-1}) / h_k)^2 < sd_threshold, energy ratio <
              ///< energy_ratio_threshold
};

struct SiftingOptions {
  StopRule rule = StopRule::rilling;
  unsigned fixed_siftings = 10;         ///< [1, inf), for StopRule::fixed
  unsigned s_number = 4;                ///< [1, inf), for StopRule::s_number and fix_h
  double sd_threshold = 0.2;            ///< (0, inf), for StopRule::cauchy_sd and pyemd (std_thr)
  double theta1 = 0.05;                 ///< (0, inf), for StopRule::rilling
  double theta2 = 0.5;                  ///< [theta1, inf), for StopRule::rilling
  double alpha = 0.05;                  ///< [0, 1], for StopRule::rilling
  double svar_threshold = 0.001;        ///< (0, inf), for StopRule::pyemd (svar_thr)
  double energy_ratio_threshold = 0.2;  ///< (0, inf), for StopRule::pyemd (energy_ratio_thr)
  unsigned max_siftings = 100;          ///< [1, inf): cap under every rule
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// Conventions of one published implementation where the definitions of EMD leave room: where
/// a flat extremum lies, what a zero crossing is, what the boundary does when too few extrema
/// are left to mirror, which envelopes a few knots make, how the residue is formed and when the
/// decomposition ends. Presets set it; docs/conventions-emd.md lists every difference.
enum class Convention {
  sift,         ///< Sift's own (documented in docs/conventions-emd.md)
  emdm,         ///< G. Rilling's emd.m (2007)
  pyemd,        ///< PyEMD 1.10.2 EMD()
  libeemd,      ///< libeemd 1.4.1 emd()/eemd()
  emd_package,  ///< A. J. Quinn's emd 0.4 (emd.sift.sift)
};

/// `max_imfs` value meaning "until the residue has fewer than three extrema" (emd.m's
/// MAXMODES = Inf). Ensembles need a finite count and treat it as 0 (automatic).
inline constexpr std::size_t kUnlimitedImfs = std::numeric_limits<std::size_t>::max();

struct EmdOptions {
  /// [0, inf]. 0 = automatic: at most floor(log2 n) - 1 IMFs, so that IMFs + residue make
  /// floor(log2 n) components (libeemd's emd_num_imfs); n <= 3 always gives 0 IMFs.
  /// kUnlimitedImfs: no cap but a safety one, 10 floor(log2 n) IMFs (sifting can go on
  /// without end on residues whose envelope mean is nearly all of them). The decomposition may
  /// stop earlier (see below).
  std::size_t max_imfs = 0;
  SiftingOptions sifting{};
  Spline spline = Spline::pchip;
  Boundary boundary = Boundary::mirror;
  unsigned mirror_extrema = 2;     ///< [1, 64]: N for Boundary::mirror / antisymmetric
  bool parabolic_extrema = false;  ///< refine strict extrema by a parabola through 3 samples
  /// [0, inf) dB. 0 disables. Otherwise the decomposition stops once
  /// 10 log10(sum x^2 / sum r^2) exceeds it (MATLAB's MaxEnergyRatio, default 20 there).
  double max_energy_ratio_db = 0.0;
  /// [0, 1); default 1e-10. 0 disables. The decomposition stops before an IMF whose residue has
  /// max |r| < amplitude_floor * max |x| (emd.m: 1e-10, "too small amplitude").
  double amplitude_floor = 1e-10;
  /// [0, inf), in the units of x. 0 disables. The decomposition stops after an IMF that leaves
  /// max r - min r < range_threshold (PyEMD's range_thr, 0.001 there).
  double range_threshold = 0.0;
  /// [0, inf), in the units of x. 0 disables. The decomposition stops after an IMF that leaves
  /// sum |r| < total_power_threshold (PyEMD's total_power_thr, 0.005 there) or, with
  /// Convention::emd_package, after an IMF with sum |imf| below it (sift_thresh, 1e-8).
  double total_power_threshold = 0.0;
  Convention convention = Convention::sift;
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// Called after each ensemble member has been reduced: `done` of `total` members-stages.
/// Called by whichever ensemble thread reduces the member (members are reduced one at a time, in
/// order): never concurrently, with `done` increasing, each call ordered after the one before.
using ProgressFn = std::function<void(std::size_t done, std::size_t total)>;

/// Options of EEMD, CEEMDAN and ICEEMDAN.
/// Masking signals (Deering & Kaiser 2005), several phases of each (the emd package's
/// mask_sift): IMF k is the mean over the phases p of S(r + m_p) - m_p, with S the sifting of
/// one IMF and m_p = a_k cos(2 pi f_k i + 2 pi p / phases).
struct MaskOptions {
  /// Mask frequencies in cycles per sample, one per IMF, each in (0, 0.5). Empty: automatic,
  /// f_0 = (zero crossings of the unmasked first IMF) / n / 4 and f_k = f_0 / step^k (the emd
  /// package's mask_freqs='zc').
  std::vector<double> frequencies;
  /// Order-tracked masks for rotating machinery: when not empty, mask k follows order
  /// orders[k] of a shaft, m_p(i) = a_k cos(orders[k] phi(i) + 2 pi p / phases), with phi the
  /// shaft angle in radians at each sample (`shaft_angle`, one value per sample of x), and
  /// `frequencies` is ignored. Orders > 0; the IMFs come out in the order listed (list the
  /// highest first: a masked sifting takes out what lies above its mask). A mask whose
  /// frequency reaches Nyquist anywhere (orders[k] |phi(i + 1) - phi(i)| >= pi) is refused; a
  /// shaft at rest gives a constant mask there, and an order that is absent a small IMF.
  std::vector<double> orders;
  std::vector<double> shaft_angle;
  /// Sift's mask rule instead of the emd package's (order masks always use it): each mask's
  /// amplitude follows the signal, a_k(i) = amplitude * sqrt(2) * the RMS of what is sifted
  /// over two periods of the mask around sample i, and the masked extraction is repeated
  /// `refinements` times on its own IMF, each time returning to the residue what the mask
  /// rejects (a strong neighbour leaks into the first extraction; the next sees it much
  /// weaker). Off: emd 0.4's mask_sift exactly.
  bool adaptive = false;
  /// Sift's automatic masks (`frequencies` ignored): start at the strongest peaks of the
  /// signal's Hann periodogram (at least -20 dB of the largest and as prominent, at most
  /// max_imfs, highest first), then move each mask to its IMF's mean frequency (zero crossings
  /// over 2n) and decompose again, until no mask moves by 0.1 % (at most 10 rounds): an
  /// iterated masking EMD after Fosso & Molinas (2018).
  bool automatic = false;
  std::size_t refinements = 2;  ///< [0, 16], with the adaptive rule
  /// (0, inf): a_k = amplitude * std(x) for IMF 1, amplitude * std(IMF k - 1) after it (the
  /// emd package's mask_amp_mode 'ratio_imf'); with `adaptive` (and for order masks), the
  /// factor on the local RMS instead.
  double amplitude = 1.0;
  std::size_t phases = 4;    ///< [1, 64]
  double step = 2.0;         ///< (1, inf): ratio of successive automatic mask frequencies
  std::size_t max_imfs = 9;  ///< [1, inf); at most frequencies.size() (orders.size()) when given
  /// [0, inf): the decomposition also stops after an IMF with sum |imf| below it (emd 0.4's
  /// sift_thresh, 1e-8).
  double sift_threshold = 1e-8;
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

struct EnsembleOptions {
  EmdOptions emd{};
  std::size_t ensemble_size = 100;  ///< [1, inf)
  /// [0, inf): noise standard deviation relative to the population std of x (EEMD's
  /// "noise width", CEEMDAN/ICEEMDAN's epsilon_0). 0 with one member reproduces EMD.
  double noise_strength = 0.2;
  std::uint64_t seed = 0;     ///< member i draws from stream (seed, i), whatever thread runs it
  std::size_t threads = 1;    ///< [0, inf): 0 = all the OpenMP threads available
  bool ensemble_std = false;  ///< also return the per-IMF standard deviation over members
  ProgressFn progress{};      ///< optional; see ProgressFn
  /// Masking signals for every member's sifting (EEMD: each member is a masked EMD; CEEMDAN and
  /// ICEEMDAN: stage k extracts with mask k). Empty: no masks.
  std::optional<MaskOptions> mask{};
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

using EemdOptions = EnsembleOptions;

/// The enumerators' own spellings; parse_<enum>() is the inverse of to_string() and throws
/// std::invalid_argument listing the names.
[[nodiscard]] std::string to_string(Spline v);
[[nodiscard]] Spline parse_spline(std::string_view name);
[[nodiscard]] std::string to_string(Boundary v);
[[nodiscard]] Boundary parse_boundary(std::string_view name);
[[nodiscard]] std::string to_string(StopRule v);
[[nodiscard]] StopRule parse_stop_rule(std::string_view name);
[[nodiscard]] std::string to_string(Convention v);
[[nodiscard]] Convention parse_convention(std::string_view name);

}  // namespace sift::hht
