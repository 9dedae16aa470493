// SPDX-License-Identifier: GPL-2.0-or-later
#include "numpy_sum.hpp"

#include <algorithm>
#include <cmath>

namespace sift::hht::detail {

namespace {

// The leaves (blocks of at most 128 terms) of numpy's pairwise recursion over m terms from
// `start`, as their ends.
void pairwise_leaves(std::size_t start, std::size_t m, std::vector<std::size_t>& ends) {
  if (m <= 128) {
    ends.push_back(start + m);
    return;
  }
  std::size_t m2 = m / 2;
  m2 -= m2 % 8;
  pairwise_leaves(start, m2, ends);
  pairwise_leaves(start + m2, m - m2, ends);
}

// The recursion's sum of m terms whose leaves have the sums leaf[next], leaf[next + 1], ...
double combine_leaves(const double* leaf, std::size_t& next, std::size_t m) noexcept {
  if (m <= 128) return leaf[next++];
  std::size_t m2 = m / 2;
  m2 -= m2 % 8;
  const double a = combine_leaves(leaf, next, m2);
  return a + combine_leaves(leaf, next, m - m2);
}

}  // namespace

double numpy_sum(const double* x, std::size_t n) noexcept {
  double total = 0.0;
  for (std::size_t b = 0; b < n; b += NumpySumStream::kBuffer) {
    const double* p = x + b;
    const auto at = [p](std::size_t j) { return p[j]; };
    total += numpy_pairwise(at, std::min(NumpySumStream::kBuffer, n - b));
  }
  return total;
}

double numpy_std(const double* x, std::size_t n) {
  if (n == 0) return 0.0;
  const double mean = numpy_sum(x, n) / static_cast<double>(n);
  std::vector<double> d(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double v = x[i] - mean;
    d[i] = v * v;
  }
  return std::sqrt(numpy_sum(d.data(), n) / static_cast<double>(n));
}

double numpy_row_sum(const double* const* cols, std::size_t k, std::size_t i) noexcept {
  if (k == 1) return cols[0][i];
  const auto at = [cols, i](std::size_t j) { return cols[1 + j][i]; };
  return cols[0][i] + numpy_pairwise(at, k - 1);
}

NumpySumStream::NumpySumStream(std::size_t n) : n_(n) {
  pairwise_leaves(0, std::min(n, kBuffer), full_leaves_);
  if (n > kBuffer && n % kBuffer != 0) pairwise_leaves(0, n % kBuffer, last_leaves_);
  leaf_sums_.reserve(full_leaves_.size());
  reset();
}

void NumpySumStream::reset() noexcept {
  pos_ = 0;
  buffer_start_ = 0;
  total_ = 0.0;
  leaf_ = 0;
  tail_ = false;
  leaf_sums_.clear();
  std::fill(lanes_, lanes_ + 8, 0.0);
  leaves_ = n_ >= kBuffer || last_leaves_.empty() ? &full_leaves_ : &last_leaves_;
}

void NumpySumStream::next_leaf() noexcept {
  tail_ = false;
  if (++leaf_ < leaves_->size()) return;
  // The buffer is complete: its pairwise sum joins the running total.
  std::size_t next = 0;
  total_ += combine_leaves(leaf_sums_.data(), next, leaves_->back());
  leaf_sums_.clear();
  leaf_ = 0;
  buffer_start_ += leaves_->back();
  leaves_ = n_ - buffer_start_ >= kBuffer || last_leaves_.empty() ? &full_leaves_ : &last_leaves_;
}

void NumpySumStream::feed(const double* a, std::size_t len) noexcept {
  while (len > 0) {
    const std::vector<std::size_t>& ends = *leaves_;
    const std::size_t leaf_start = buffer_start_ + (leaf_ == 0 ? 0 : ends[leaf_ - 1]);
    const std::size_t leaf_end = buffer_start_ + ends[leaf_];
    // Leaves start at multiples of 8; the eight running sums take the terms up to a multiple
    // of 8 from the start, and the rest (in the very last leaf only) are added one by one.
    const std::size_t lanes_end = leaf_end - (leaf_end - leaf_start) % 8;
    if (!tail_) {
      const std::size_t take = std::min(len, lanes_end - pos_);
      double r[8];  // in registers: a could alias the member
      for (std::size_t q = 0; q < 8; ++q) r[q] = lanes_[q];
      for (std::size_t j = 0; j + 8 <= take; j += 8) {
        for (std::size_t q = 0; q < 8; ++q) r[q] += a[j + q];
      }
      for (std::size_t q = 0; q < 8; ++q) lanes_[q] = r[q];
      a += take;
      pos_ += take;
      len -= take;
      if (pos_ < lanes_end) continue;  // len ran out
      leaf_sums_.push_back(((lanes_[0] + lanes_[1]) + (lanes_[2] + lanes_[3])) +
                           ((lanes_[4] + lanes_[5]) + (lanes_[6] + lanes_[7])));
      std::fill(lanes_, lanes_ + 8, 0.0);
      if (lanes_end < leaf_end) {
        tail_ = true;
      } else {
        next_leaf();
      }
      continue;
    }
    const std::size_t take = std::min(len, leaf_end - pos_);
    double& s = leaf_sums_.back();
    for (std::size_t j = 0; j < take; ++j) s += a[j];
    a += take;
    pos_ += take;
    len -= take;
    if (pos_ == leaf_end) next_leaf();
  }
}

}  // namespace sift::hht::detail
