// SPDX-License-Identifier: GPL-2.0-or-later
// Empirical mode decomposition (Huang et al. 1998) and its noise-assisted variants:
//   EEMD     Wu & Huang (2009), Adv. Adapt. Data Anal. 1(1) 1-41;
//   CEEMDAN  Torres, Colominas, Schlotthauer & Flandrin (2011), ICASSP, 4144-4147;
//   ICEEMDAN Colominas, Schlotthauer & Torres (2014), Biomed. Signal Process. Control 14, 19-29.
// Input must be finite (std::invalid_argument otherwise, naming the first bad index).
// Ensemble results are bitwise identical for any EnsembleOptions::threads.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "sift/hht/decomposition.hpp"
#include "sift/hht/options.hpp"

namespace sift::hht {

/// EMD of x. n <= 3 gives 0 IMFs and residual == x.
[[nodiscard]] Decomposition emd(std::span<const double> x, const EmdOptions& opts = {});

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
  /// Order masks only: the masked extraction is repeated this many times on its own IMF, each
  /// time returning to the residue what the mask rejects (a strong neighbouring order leaks
  /// into the first extraction; the second sees it much weaker). [0, 16].
  std::size_t refinements = 2;
  /// (0, inf): a_k = amplitude * std(x) for IMF 1, amplitude * std(IMF k - 1) after it (the
  /// emd package's mask_amp_mode 'ratio_imf'). Order masks instead follow the signal:
  /// a_k(i) = amplitude * sqrt(2) * the RMS of what is sifted over two periods of the order
  /// around sample i.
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

/// Masked EMD of x: the IMFs as MaskOptions says, each sifted under opts (its stop rule,
/// envelopes and conventions); the residue is x - sum of the IMFs. With preset("emd") and
/// MaskOptions{} this is the emd package 0.4's emd.sift.mask_sift(x) with its defaults.
/// Ends after max_imfs IMFs, an IMF below sift_threshold, or when every phase's sifting ran out
/// of envelopes.
[[nodiscard]] Decomposition mask_emd(std::span<const double> x, const EmdOptions& opts,
                                     const MaskOptions& mask = {});

/// EEMD: the average over members i of EMD(x + beta w_i), beta = noise_strength * std(x).
/// Every member is decomposed into the same K IMFs (K = max_imfs, or floor(log2 n) - 1 when
/// automatic); a member whose residue runs out of extrema contributes zero IMFs from there on,
/// and IMFs that are zero in every member are dropped. residual = x - sum of the IMFs.
[[nodiscard]] Decomposition eemd(std::span<const double> x, const EnsembleOptions& opts = {});

/// CEEMDAN (Torres et al. 2011): IMF_1 = <E_1(x + beta w_i)>, then
/// IMF_k = <E_1(r_{k-1} + beta E_{k-1}(w_i))>, r_k = r_{k-1} - IMF_k, beta = eps std(x).
[[nodiscard]] Decomposition ceemdan(std::span<const double> x, const EnsembleOptions& opts = {});

/// ICEEMDAN (Colominas et al. 2014): r_1 = <M(x + beta_0 E_1(w_i))>, with M(y) = y - E_1(y)
/// the local mean, r_k = <M(r_{k-1} + beta_{k-1} E_k(w_i))>, IMF_k = r_{k-1} - r_k;
/// beta_0 = eps std(x) / std(E_1(w_i)), beta_k = eps std(r_k).
[[nodiscard]] Decomposition iceemdan(std::span<const double> x, const EnsembleOptions& opts = {});

}  // namespace sift::hht
