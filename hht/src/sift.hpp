// SPDX-License-Identifier: GPL-2.0-or-later
// Sifting: one IMF out of a residue, and the plain EMD loop over IMFs, on a preallocated
// workspace (nothing is allocated once the workspace exists).
#pragma once

#include <cstddef>
#include <vector>

#include "big_buffer.hpp"
#include "boundary.hpp"
#include "extrema.hpp"
#include "numpy_sum.hpp"
#include "sift/hht/decomposition.hpp"
#include "sift/hht/options.hpp"
#include "spline.hpp"

namespace sift::hht::detail {

/// Everything one sifting thread needs for signals of length n, allocated once: nothing in the
/// sifting loop allocates.
struct Workspace {
  /// Samples per block of the fused pass: both envelopes of a block stay in L1.
  static constexpr std::size_t kBlock = 512;
  Workspace(std::size_t n, const EmdOptions& opts);
  std::size_t n;
  ExtremaRule rule = ExtremaRule::sift;  ///< the convention's extrema and zero crossings
  BigVector<double> h0;  ///< ping-pong buffer of the candidate IMF (the other is the output)
  /// Knots of the current candidate (pair `cur`) and of the next one (pair 1 - cur), which the
  /// fused pass writes while the current envelopes still read their knots.
  KnotBuffer upper[2], lower[2];
  unsigned cur = 0;
  PiecewiseCubic upper_env, lower_env;
  std::vector<double> upper_block, lower_block;  ///< one block of each envelope
  /// The terms of one block's sums (four rows of kBlock) and the sums in numpy's order, for
  /// the rules that accumulate (Cauchy SD, PyEMD's check_imf).
  std::vector<double> terms;
  std::vector<NumpySumStream> sums;
  /// The sum of the IMFs so far, for conventions whose residue is x - sum (PyEMD, emd 0.4);
  /// allocated on first use.
  std::vector<double> imf_sum;
};

/// The extrema rule of a convention.
[[nodiscard]] ExtremaRule extrema_rule(Convention c) noexcept;

/// Outcome of sifting one IMF.
struct SiftResult {
  bool extracted = false;  ///< false: the input had too few extrema; `imf` is untouched
  ImfStats stats;
};

/// Sifts r[0..n) into an IMF written to imf[0..n) (imf may not alias r). With `known`, the
/// extrema of r are already in ws's knot pair `ws.cur` and `*known` holds their counts (as
/// find_extrema would give them), which saves a pass.
SiftResult sift_imf(const double* r, double* imf, Workspace& ws, const EmdOptions& opts,
                    const ExtremaCounts* known = nullptr);

/// One sifting without a stopping rule, for tests: builds the envelopes of h from the extrema
/// already in ws's pair `ws.cur` (counts `c`), writes h - (upper + lower) / 2 to out and the
/// extrema of out to pair 1 - ws.cur (pairs are not swapped). Returns the counts of out.
ExtremaCounts sift_once(const double* h, double* out, Workspace& ws, const ExtremaCounts& c,
                        const EmdOptions& opts);

/// Whether counts `c` leave envelopes to take under `opts` (its convention and boundary).
[[nodiscard]] bool siftable(const ExtremaCounts& c, const EmdOptions& opts) noexcept;

/// Finds the extrema of x[0..n) into ws's knot pair `ws.cur`.
ExtremaCounts scan_into(const double* x, Workspace& ws) noexcept;

/// The automatic IMF count for n samples: floor(log2 n) - 1, 0 for n <= 3.
[[nodiscard]] std::size_t auto_imf_count(std::size_t n) noexcept;
/// max_imfs resolved for n samples (0 -> automatic), never above 10 (floor(log2 n)): even
/// "unlimited" ends.
[[nodiscard]] std::size_t imf_cap(std::size_t n, std::size_t max_imfs) noexcept;

/// Where decompose() writes the IMFs, one column of n samples at a time.
class ImfSink {
 public:
  virtual ~ImfSink() = default;
  /// Room for IMF k (asked for k = 0, 1, ... in order); earlier columns must stay in place
  /// or be moved with their contents.
  virtual double* column(std::size_t k) = 0;
};

/// IMFs in a std::vector, column-major; the vector only grows (reused across ensemble members
/// without clearing: the IMF count is stats.size()).
class VectorSink final : public ImfSink {
 public:
  VectorSink(std::vector<double>& v, std::size_t n) noexcept : v_(v), n_(n) {}
  double* column(std::size_t k) override {
    if (v_.size() < (k + 1) * n_) v_.resize((k + 1) * n_);
    return v_.data() + k * n_;
  }

 private:
  std::vector<double>& v_;
  std::size_t n_;
};

/// Plain EMD of x[0..n) into at most `cap` IMFs, written to `imfs`, with their stats in
/// `stats` (one per IMF); `residual` (n) receives the residue. Returns why it stopped.
DecompositionStop decompose(const double* x, std::size_t n, std::size_t cap, const EmdOptions& opts,
                            Workspace& ws, ImfSink& imfs, double* residual,
                            std::vector<ImfStats>& stats);

/// Whether the residue r[0..n) ends the decomposition before another IMF; `energy_x` is
/// sum x^2 of the input. Returns true and sets `why` when it does.
bool residue_ends(const double* r, std::size_t n, const EmdOptions& opts, double energy_x,
                  DecompositionStop& why) noexcept;

[[nodiscard]] double sum_squares(const double* x, std::size_t n) noexcept;

}  // namespace sift::hht::detail
