// SPDX-License-Identifier: GPL-2.0-or-later
// Plain EMD (Huang et al. 1998, Proc. R. Soc. Lond. A 454, 903-995): IMFs are sifted out of
// the residue one after the other until max_imfs, a residue with fewer than three extrema (a
// monotone one has none) or the energy ratio ends it.
#include "sift/hht/emd.hpp"

#include <algorithm>

#include "big_buffer.hpp"
#include "common.hpp"
#include "sift.hpp"

namespace sift::hht {
namespace {

// IMFs straight into the result's matrix: no copy at the end. It starts with room for the
// automatic count plus two and grows (by doubling, a copy) only beyond that.
class MatrixSink final : public detail::ImfSink {
 public:
  MatrixSink(Eigen::MatrixXd& m, std::size_t n) noexcept : m_(m), n_(n) {}
  double* column(std::size_t k) override {
    const auto cols = static_cast<std::size_t>(m_.cols());
    if (k >= cols) {
      m_.conservativeResize(static_cast<Eigen::Index>(n_),
                            static_cast<Eigen::Index>(std::max(k + 1, 2 * cols)));
    }
    return m_.col(static_cast<Eigen::Index>(k)).data();
  }

 private:
  Eigen::MatrixXd& m_;
  std::size_t n_;
};

}  // namespace

Decomposition emd(std::span<const double> x, const EmdOptions& opts) {
  opts.validate();
  detail::check_finite(x, "hht::emd");
  const std::size_t n = x.size();
  const auto rows = static_cast<Eigen::Index>(n);
  Eigen::MatrixXd imfs(rows, 0);
  Eigen::VectorXd residual(rows);
  std::vector<ImfStats> stats;
  DecompositionStop stop = DecompositionStop::too_few_samples;
  if (n > 3) {
    detail::Workspace ws(n, opts);
    const std::size_t cap = detail::imf_cap(n, opts.max_imfs);
    imfs.resize(rows, static_cast<Eigen::Index>(std::min(cap, detail::auto_imf_count(n) + 2)));
    // Untouched yet (Eigen does not initialise): its first-touch faults and the sifting's TLB
    // misses on the IMF being sifted then come in 2 MiB pages (see big_buffer.hpp).
    detail::advise_huge_pages(imfs.data(), static_cast<std::size_t>(imfs.size()) * sizeof(double));
    MatrixSink sink(imfs, n);
    stop = detail::decompose(x.data(), n, cap, opts, ws, sink, residual.data(), stats);
    // Dropping trailing columns of a column-major matrix is a realloc that shrinks in place.
    imfs.conservativeResize(rows, static_cast<Eigen::Index>(stats.size()));
  } else {
    std::copy(x.begin(), x.end(), residual.data());
  }
  return detail::assemble(x, std::move(imfs), std::move(residual), std::move(stats), stop);
}

}  // namespace sift::hht
