// SPDX-License-Identifier: GPL-2.0-or-later
// The Hilbert spectrum of a long signal in bounded memory: the signal is decomposed block by
// block, each block's interior [start, start + block) extended by `overlap` samples on each side
// (as far as the signal goes), and only the interior of each extended block is kept: its
// instantaneous attributes go into one HilbertSpectrum with the steps of the whole signal
// (HilbertSpectrumBuilder). Every block is decomposed into the same K IMFs, so that IMF k is the
// same band in every block; K is bounded by the overlap (the slowest IMF kept must have its end
// effects die out inside the overlap). What this changes against the whole-signal spectrum is in
// docs/conventions-hht.md ("Block-wise spectrum").
#pragma once

#include <cstddef>
#include <functional>
#include <span>

#include "sift/hht/decomposition.hpp"
#include "sift/hht/instantaneous.hpp"
#include "sift/hht/options.hpp"
#include "sift/hht/spectrum.hpp"

namespace sift::hht {

struct BlockwiseOptions {
  std::size_t block = std::size_t{1} << 17;    ///< interior samples per block, [1, inf)
  std::size_t overlap = std::size_t{1} << 14;  ///< samples decomposed beyond each side, [1, inf)
  /// IMFs per block, [0, 64]; 0 = blockwise_imfs(overlap).
  std::size_t imfs = 0;
  /// Called after each block with (blocks done, blocks in all); may be empty.
  std::function<void(std::size_t, std::size_t)> progress;
  /// Throws std::invalid_argument("hht::BlockwiseOptions: <field> = <value> not in ...").
  void validate() const;
};

/// The automatic IMF count for an overlap of v samples: floor(log2 v), at least 1. On broadband
/// signals IMF k (1-based) has a mean period of about 2^k samples (the EMD's dyadic filter bank,
/// Flandrin, Rilling & Goncalves 2004), so the slowest IMF kept has about one period in the
/// overlap; narrow-band signals spread over more IMFs (a tone's IMF index grows with the
/// sifting's mode splitting), which this count leaves room for.
[[nodiscard]] std::size_t blockwise_imfs(std::size_t overlap) noexcept;

/// Fills `out` with samples [first, first + out.size()) of the signal.
using SampleSource = std::function<void(std::size_t first, std::span<double> out)>;
/// Decomposes one extended block: `x` is samples [first, first + x.size()) of the signal; the
/// result should hold at most `imfs` IMFs (more are folded into the residue, fewer leave the
/// others empty in the block).
using BlockDecomposer =
    std::function<Decomposition(std::span<const double> x, std::size_t first, std::size_t imfs)>;

/// The block-wise Hilbert spectrum of a signal of n samples read through `source`; K =
/// BlockwiseOptions::imfs (or the automatic count). The instantaneous attributes of each block
/// are taken from its extended IMFs; kEnd flags are set only near the signal's own ends, not at
/// the block seams. Memory: O((block + 2 overlap) K) for the block, plus the spectrum.
[[nodiscard]] HilbertSpectrum blockwise_hilbert_spectrum(std::size_t n, const SampleSource& source,
                                                         const BlockDecomposer& decompose,
                                                         const InstantaneousOptions& inst,
                                                         const HilbertSpectrumOptions& spectrum,
                                                         const BlockwiseOptions& opts = {});

/// The same with plain EMD (hht::emd with max_imfs = K) as the decomposer.
[[nodiscard]] HilbertSpectrum blockwise_hilbert_spectrum(std::size_t n, const SampleSource& source,
                                                         const EmdOptions& emd,
                                                         const InstantaneousOptions& inst,
                                                         const HilbertSpectrumOptions& spectrum,
                                                         const BlockwiseOptions& opts = {});

}  // namespace sift::hht
