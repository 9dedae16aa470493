// SPDX-License-Identifier: GPL-2.0-or-later
// One IMF by masked sifting (shared by mask_emd and the ensemble methods' masked forms).
#pragma once

#include <cstddef>
#include <vector>

#include "sift.hpp"
#include "sift/hht/options.hpp"

namespace sift::hht::detail {

/// Buffers for masked sifting of signals of n samples, allocated once.
struct MaskScratch {
  MaskScratch(std::size_t n, std::size_t phases);
  std::vector<double> work, acc, sifted, phase_imfs, amp_track, source, ceiling;
  std::vector<const double*> cols;
};

/// What one masked extraction reports: whether any phase's sifting may go on (it had
/// envelopes left), and the IMF's stats (siftings: all the siftings done, every phase's and
/// every refinement's, so that cost per sifting compares with plain EMD's; extrema counts are
/// the caller's to fill).
struct MaskedImf {
  bool go_on = false;
  ImfStats stats;
  /// The ceiling's part (n values in the scratch, valid until its next use), taken out of the
  /// IMF: the caller keeps it out of what the next IMFs are sifted from (a masked sifting takes
  /// everything above its mask, so the next IMF would take it up) and leaves it in the residue.
  /// Null when there was no ceiling.
  const double* above = nullptr;
};

/// IMF k of `in` (n = ws.n samples) into out: the mean over the mask's phases p of
/// S(in + m_p) - m_p, S one IMF's sifting under opts. Fixed masks: m_p(i) = amp cos(2 pi freq i +
/// 2 pi p / P) (freq in cycles per sample). Order masks (mask.orders): m_p(i) = a(i)
/// cos(orders[k] phi(i) + 2 pi p / P) with a(i) from the local RMS of what is sifted, repeated
/// mask.refinements times on its own result. Under the adaptive rule (and for order masks) a
/// last extraction for the first IMF (k = 0) with a ceiling mask well above (see mask.cpp)
/// takes what lies far above the component out of the IMF into MaskedImf::above (skipped
/// where that mask would reach Nyquist).
[[nodiscard]] MaskedImf masked_imf(const double* in, double* out, Workspace& ws,
                                   const EmdOptions& opts, const MaskOptions& mask, std::size_t k,
                                   double freq, double amp, MaskScratch& s);

/// The fixed masks' frequencies for x: mask.frequencies, or with none given the emd package's
/// zero-crossing rule on the unmasked first IMF of x. Empty for order masks.
[[nodiscard]] std::vector<double> mask_frequencies(const double* x, Workspace& ws,
                                                   const EmdOptions& opts, const MaskOptions& mask);

/// How many masked IMFs the options ask for (given the resolved frequencies).
[[nodiscard]] std::size_t mask_count(const MaskOptions& mask,
                                     const std::vector<double>& freqs) noexcept;

/// Throws std::invalid_argument when order masks' shaft angle does not have n values.
void check_mask_length(const MaskOptions& mask, std::size_t n, const char* fn);

}  // namespace sift::hht::detail
