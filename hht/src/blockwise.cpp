// SPDX-License-Identifier: GPL-2.0-or-later
// Block-wise Hilbert spectrum: decompose each block with its overlaps, keep the interior.
#include "sift/hht/blockwise.hpp"

#include <algorithm>
#include <vector>

#include "check.hpp"
#include "sift/hht/emd.hpp"

namespace sift::hht {
namespace {

constexpr std::size_t kMaxBlockImfs = 64;

// kEnd of the rows [first, last) cleared on the sides that are block seams (not the signal's
// ends): the instantaneous estimate flags one period at each end of what it is given.
void clear_seam_ends(Instantaneous& inst, std::size_t first, std::size_t last, bool seam_before,
                     bool seam_after) {
  const std::size_t rows = inst.samples();
  for (Eigen::Index c = 0; c < inst.flags.cols(); ++c) {
    for (std::size_t i = first; i < last; ++i) {
      const bool seam = i < rows / 2 ? seam_before : seam_after;
      if (seam) {
        auto& f = inst.flags(static_cast<Eigen::Index>(i), c);
        f = static_cast<std::uint8_t>(f & ~kEnd);
      }
    }
  }
}

}  // namespace

void BlockwiseOptions::validate() const {
  constexpr const char* kType = "hht::BlockwiseOptions";
  detail::require(block >= 1, kType, "block", block, "not in [1, inf)");
  detail::require(overlap >= 1, kType, "overlap", overlap, "not in [1, inf)");
  detail::require(imfs <= kMaxBlockImfs, kType, "imfs", imfs, "not in [0, 64]");
}

std::size_t blockwise_imfs(std::size_t overlap) noexcept {
  std::size_t log2 = 0;
  for (std::size_t m = overlap; m > 1; m >>= 1) ++log2;
  return std::max<std::size_t>(log2, 1);
}

HilbertSpectrum blockwise_hilbert_spectrum(std::size_t n, const SampleSource& source,
                                           const BlockDecomposer& decompose,
                                           const InstantaneousOptions& inst,
                                           const HilbertSpectrumOptions& spectrum,
                                           const BlockwiseOptions& opts) {
  opts.validate();
  inst.validate();
  const std::size_t k = opts.imfs > 0 ? opts.imfs : blockwise_imfs(opts.overlap);
  HilbertSpectrumBuilder builder(n, k, inst.sample_rate, spectrum);
  const std::size_t blocks = (n + opts.block - 1) / opts.block;
  std::vector<double> x;
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t start = b * opts.block, end = std::min(n, start + opts.block);
    const std::size_t first = start > opts.overlap ? start - opts.overlap : 0;
    const std::size_t stop = std::min(n, end + opts.overlap);
    x.resize(stop - first);
    source(first, x);
    const Decomposition d = decompose(x, first, k);
    detail::require_size(static_cast<std::size_t>(d.imfs.rows()), x.size(),
                         "hht::blockwise_hilbert_spectrum", "decompose(x).imfs rows, x");
    const auto kept = static_cast<Eigen::Index>(std::min(k, d.size()));
    Instantaneous a = instantaneous(d.imfs.leftCols(kept), inst);
    clear_seam_ends(a, start - first, end - first, first > 0, stop < n);
    builder.add(a, start - first, end - first);
    if (opts.progress) opts.progress(b + 1, blocks);
  }
  return builder.finish();
}

HilbertSpectrum blockwise_hilbert_spectrum(std::size_t n, const SampleSource& source,
                                           const EmdOptions& emd_opts,
                                           const InstantaneousOptions& inst,
                                           const HilbertSpectrumOptions& spectrum,
                                           const BlockwiseOptions& opts) {
  emd_opts.validate();
  return blockwise_hilbert_spectrum(
      n, source,
      [&emd_opts](std::span<const double> x, std::size_t, std::size_t imfs) {
        EmdOptions o = emd_opts;
        o.max_imfs = imfs;
        return emd(x, o);
      },
      inst, spectrum, opts);
}

}  // namespace sift::hht
