// SPDX-License-Identifier: GPL-2.0-or-later
// Plain EMD (Huang et al. 1998, Proc. R. Soc. Lond. A 454, 903-995): IMFs are sifted out of
// the residue one after the other until max_imfs, a residue with fewer than three extrema (a
// monotone one has none) or the energy ratio ends it.
#include "sift/hht/emd.hpp"

#include "common.hpp"
#include "sift.hpp"

namespace sift::hht {

Decomposition emd(std::span<const double> x, const EmdOptions& opts) {
  opts.validate();
  detail::check_finite(x, "hht::emd");
  const std::size_t n = x.size();
  std::vector<double> imfs;
  std::vector<double> residual(n);
  std::vector<ImfStats> stats;
  DecompositionStop stop = DecompositionStop::too_few_samples;
  if (n > 3) {
    detail::Workspace ws(n, opts);
    const std::size_t cap = detail::imf_cap(n, opts.max_imfs);
    imfs.reserve(std::min<std::size_t>(cap, detail::auto_imf_count(n) + 2) * n);
    stop = detail::decompose(x.data(), n, cap, opts, ws, imfs, residual.data(), stats);
  } else {
    std::copy(x.begin(), x.end(), residual.begin());
  }
  const std::size_t k = stats.size();
  return detail::assemble(x, imfs, k, residual, std::move(stats), stop);
}

}  // namespace sift::hht
