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

/// Masked EMD of x: the IMFs as MaskOptions says, each sifted under opts (its stop rule,
/// envelopes and conventions); the residue is x - sum of the IMFs. With preset("emd") and
/// MaskOptions{} this is the emd package 0.4's emd.sift.mask_sift(x) with its defaults.
/// Ends after max_imfs IMFs, an IMF below sift_threshold, or when every phase's sifting ran out
/// of envelopes. A masked IMF's stats.siftings counts every sifting done for it (all phases,
/// all refinements).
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
