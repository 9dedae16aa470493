// SPDX-License-Identifier: GPL-2.0-or-later
// numpy's float64 summation (the order the pyemd and emd conventions reproduce) against the
// sums numpy 1.24 itself printed for the same terms, and the streaming form against the array
// form bit for bit. The terms x_i = v_i^2, v_i = ((7919 i) mod 10007) / 997, are exact in both
// languages (one correctly rounded division and one product), so equality is the test: the
// lengths cross every case of the order (under 8 terms, one pairwise leaf, the recursion,
// numpy's 8192-term buffers with and without a short last buffer and a short last leaf).
#include <gtest/gtest.h>

#include <cstddef>
#include <random>
#include <vector>

// Private header of sift::hht: the summation under test is internal.
#include "../../hht/src/numpy_sum.hpp"

namespace {

namespace d = sift::hht::detail;

struct NumpyTruth {
  std::size_t n;
  double sum_squares;  // float(np.sum(v * v))
  double std;          // float(np.std(v))
};

// Printed by: i = np.arange(n); v = ((i * 7919) % 10007) / 997.0; np.sum(v * v), np.std(v).
constexpr NumpyTruth kTruth[] = {
    {1, 0.0, 0.0},
    {5, 114.14403290111055, 2.8415801652978865},
    {8, 292.0499432097697, 3.048839502593509},
    {100, 3376.162094105788, 2.9002162780327367},
    {129, 4317.344427464943, 2.8976739151137036},
    {1000, 33624.64727079935, 2.898772814191259},
    {8191, 275042.5402908827, 2.8976261890248542},
    {8192, 275126.98846388713, 2.89781579760157},
    {8193, 275177.3315452878, 2.8977297515487055},
    {8199, 275353.3287756952, 2.897490589809625},
    {20000, 671539.3922560058, 2.897524033729467},
    {100003, 3357738.337451673, 2.8974685842443226},
};

std::vector<double> values(std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<double>((i * 7919) % 10007) / 997.0;
  return v;
}

std::vector<double> squares(const std::vector<double>& v) {
  std::vector<double> x(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) x[i] = v[i] * v[i];
  return x;
}

TEST(NumpySum, EqualsNumpyToTheLastBit) {
  for (const NumpyTruth& t : kTruth) {
    const std::vector<double> v = values(t.n);
    const std::vector<double> x = squares(v);
    EXPECT_EQ(d::numpy_sum(x.data(), t.n), t.sum_squares) << "n = " << t.n;
    EXPECT_EQ(d::numpy_std(v.data(), t.n), t.std) << "n = " << t.n;
  }
}

TEST(NumpySum, OneBufferOfPlainSumsWouldDiffer) {
  // The test above can fail: the sequential sum of the same terms differs from numpy's.
  const std::vector<double> x = squares(values(100003));
  double plain = 0.0;
  for (double e : x) plain += e;
  EXPECT_NE(plain, d::numpy_sum(x.data(), x.size()));
}

TEST(NumpySumStream, EqualsTheArraySumInAnyBlocking) {
  std::mt19937_64 rng(7);
  for (const NumpyTruth& t : kTruth) {
    const std::vector<double> x = squares(values(t.n));
    d::NumpySumStream s(t.n);
    for (int trial = 0; trial < 4; ++trial) {
      s.reset();
      std::size_t pos = 0;
      while (pos < t.n) {
        // Blocks of 8 .. 1024 terms (multiples of 8), the last one whatever is left.
        std::size_t len = 8 * (1 + rng() % 128);
        if (trial == 0) len = 512;
        if (pos + len > t.n) len = t.n - pos;
        s.feed(x.data() + pos, len);
        pos += len;
      }
      EXPECT_EQ(s.result(), t.sum_squares) << "n = " << t.n << ", trial " << trial;
    }
  }
}

TEST(NumpyRowSum, IsTheFirstColumnPlusThePairwiseRest) {
  // np.sum(c, axis=1) of a k-column row: c0 + pairwise(c1..); with k - 1 < 8 a plain loop.
  std::vector<std::vector<double>> cols(12, std::vector<double>(1));
  std::vector<const double*> ptr;
  for (std::size_t j = 0; j < cols.size(); ++j) {
    cols[j][0] = 1.0 / static_cast<double>(j + 3);
    ptr.push_back(cols[j].data());
  }
  double r[8];
  for (std::size_t q = 0; q < 8; ++q) r[q] = cols[1 + q][0];
  double rest = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
  rest += cols[9][0];
  rest += cols[10][0];
  rest += cols[11][0];
  EXPECT_EQ(d::numpy_row_sum(ptr.data(), 12, 0), cols[0][0] + rest);
}

}  // namespace
