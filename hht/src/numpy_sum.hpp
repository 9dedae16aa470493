// SPDX-License-Identifier: GPL-2.0-or-later
// numpy's float64 summation, for the conventions that reproduce Python tools bit for bit.
//
// np.add.reduce over a contiguous array sums it in buffers of 8192 elements (numpy's default
// buffer size), one after the other from 0; within a buffer it uses DOUBLE_pairwise_sum:
//   m < 8:         a plain loop from 0;
//   8 <= m <= 128: eight running sums r[q] of a[q], a[q + 8], ... over the first m - m % 8
//                  terms, then ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7)), then the
//                  last m % 8 terms one by one;
//   m > 128:       the sum of the first m2 = floor(m / 2) - floor(m / 2) % 8 terms plus that of
//                  the rest, each pairwise.
// (Measured against numpy 1.24 on lengths 100 .. 100003: equal to the last bit.)
#pragma once

#include <cstddef>
#include <vector>

namespace sift::hht::detail {

/// numpy's pairwise summation of the m terms at(start) .. at(start + m - 1).
template <class At>
[[nodiscard]] double numpy_pairwise(const At& at, std::size_t m, std::size_t start = 0) noexcept {
  if (m < 8) {
    double res = 0.0;
    for (std::size_t j = 0; j < m; ++j) res += at(start + j);
    return res;
  }
  if (m <= 128) {
    double r[8];
    for (std::size_t q = 0; q < 8; ++q) r[q] = at(start + q);
    std::size_t j = 8;
    for (; j < m - m % 8; j += 8) {
      for (std::size_t q = 0; q < 8; ++q) r[q] += at(start + j + q);
    }
    double res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for (; j < m; ++j) res += at(start + j);
    return res;
  }
  std::size_t m2 = m / 2;
  m2 -= m2 % 8;
  return numpy_pairwise(at, m2, start) + numpy_pairwise(at, m - m2, start + m2);
}

/// np.sum of x[0..n).
[[nodiscard]] double numpy_sum(const double* x, std::size_t n) noexcept;
/// np.std (population) of x[0..n), as numpy computes it.
[[nodiscard]] double numpy_std(const double* x, std::size_t n);
/// Row i of np.sum(c, axis=1) for columns cols[0..k): c0 + pairwise(c1, ..., c_{k-1}).
[[nodiscard]] double numpy_row_sum(const double* const* cols, std::size_t k,
                                   std::size_t i) noexcept;

/// np.sum of a stream of n non-negative terms (squares) fed in order, a block at a time: the
/// same bits as numpy_sum of the whole array, without the array. The running sums start from
/// +0 rather than from the first terms (the same values for terms that are not -0).
class NumpySumStream {
 public:
  static constexpr std::size_t kBuffer = 8192;  ///< numpy's buffer size

  explicit NumpySumStream(std::size_t n);
  /// Starts a new sum over the same length.
  void reset() noexcept;
  /// The next len terms; len a multiple of 8 except in the call that reaches the end.
  void feed(const double* a, std::size_t len) noexcept;
  /// The sum, once all n terms are fed.
  [[nodiscard]] double result() const noexcept { return total_; }

 private:
  void next_leaf() noexcept;

  std::size_t n_;
  std::vector<std::size_t> full_leaves_, last_leaves_;  // leaf ends within a buffer
  const std::vector<std::size_t>* leaves_ = nullptr;    // those of the current buffer
  std::size_t pos_ = 0;                                 // terms fed so far
  std::size_t buffer_start_ = 0;
  std::size_t leaf_ = 0;  // the current leaf of the buffer
  bool tail_ = false;     // in the terms of the last leaf past its multiple of 8
  double lanes_[8] = {};
  std::vector<double> leaf_sums_;
  double total_ = 0.0;
};

}  // namespace sift::hht::detail
