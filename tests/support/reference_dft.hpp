// SPDX-License-Identifier: GPL-2.0-or-later
// A naive DFT in long double, the accuracy reference for the FFT tests (KFR's reference_dft
// idea). Twiddles come from one table of n long-double roots indexed by (j k) mod n, so each
// term costs a multiply-add and the reference error stays ~1e-19 relative.
#pragma once

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <numbers>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

namespace sift::test {

using lcomplex = std::complex<long double>;

/// e^{sign 2 pi i m / n} for m in [0, n), each part held as an unevaluated sum hi + lo of two
/// doubles (computed in long double, so hi + lo carries the long-double value). x87 loads of
/// 80-bit values are slow on some CPUs (4 cycles each on AMD Zen); two 64-bit loads and an
/// add are not.
struct Twiddle {
  double re_hi, re_lo, im_hi, im_lo;
};
inline std::vector<Twiddle> twiddles(std::size_t n, int sign) {
  std::vector<Twiddle> w(n);
  const long double step = 2.0L * std::numbers::pi_v<long double> / static_cast<long double>(n);
  for (std::size_t m = 0; m < n; ++m) {
    const long double a = step * static_cast<long double>(m);
    const long double c = std::cos(a), s = static_cast<long double>(sign) * std::sin(a);
    const auto c_hi = static_cast<double>(c), s_hi = static_cast<double>(s);
    w[m] = {c_hi, static_cast<double>(c - c_hi), s_hi, static_cast<double>(s - s_hi)};
  }
  return w;
}

/// (sum_j v_j cos_jk, sum_j v_j sin_jk) in long double. Only two accumulators are live, so
/// they stay in x87 registers (a spilled 80-bit accumulator costs a store-forwarding stall
/// per term).
[[gnu::noinline]] inline std::pair<long double, long double> twiddle_sums(
    const std::vector<double>& v, const std::vector<Twiddle>& w, std::size_t k) {
  const std::size_t n = v.size();
  const std::size_t step = k % n;
  long double sc = 0, ss = 0;
  std::size_t m = 0;  // (j k) mod n, updated incrementally
  for (std::size_t j = 0; j < n; ++j) {
    const Twiddle& t = w[m];
    const long double x = v[j];
    sc += x * (static_cast<long double>(t.re_hi) + t.re_lo);
    ss += x * (static_cast<long double>(t.im_hi) + t.im_lo);
    m += step;
    m = m >= n ? m - n : m;
  }
  return {sc, ss};
}

/// Bins `which` of X_k = sum_j x_j e^{sign 2 pi i jk/n} (sign -1: forward), unscaled, summed
/// in long double (64-bit mantissa: the reference error, ~n 5e-20, is far below the FFT's).
template <typename T>
std::vector<lcomplex> reference_dft_bins(std::span<const T> x, std::span<const std::size_t> which,
                                         int sign = -1) {
  const std::size_t n = x.size();
  const std::vector<Twiddle> w = twiddles(n, sign);
  std::vector<double> xr(n), xi(n);
  for (std::size_t j = 0; j < n; ++j) {
    xr[j] = std::real(x[j]);
    xi[j] = std::imag(x[j]);
  }
  std::vector<lcomplex> out;
  out.reserve(which.size());
  for (std::size_t k : which) {
    const auto [rc, rs] = twiddle_sums(xr, w, k);
    if constexpr (std::is_same_v<T, double>) {
      out.emplace_back(rc, rs);
    } else {
      const auto [ic, is] = twiddle_sums(xi, w, k);
      out.emplace_back(rc - is, rs + ic);
    }
  }
  return out;
}

/// All n bins (or the first `count` when count < n) of the DFT of x. For complex x the
/// spectra R, I of the real and imaginary parts are summed for k <= n/2 only and the upper
/// half comes from their Hermitian symmetry, R[n-k] = conj(R[k]) (exact): half the work.
template <typename T>
std::vector<lcomplex> reference_dft(std::span<const T> x, int sign = -1,
                                    std::size_t count = static_cast<std::size_t>(-1)) {
  const std::size_t n = x.size();
  const std::size_t want = std::min(count, n);
  if constexpr (std::is_same_v<T, double>) {
    std::vector<std::size_t> which(want);
    for (std::size_t k = 0; k < want; ++k) which[k] = k;
    return reference_dft_bins<T>(x, which, sign);
  } else {
    const std::vector<Twiddle> w = twiddles(n, sign);
    std::vector<double> xr(n), xi(n);
    for (std::size_t j = 0; j < n; ++j) {
      xr[j] = x[j].real();
      xi[j] = x[j].imag();
    }
    std::vector<lcomplex> out(n);
    for (std::size_t k = 0; k <= n / 2; ++k) {
      const auto [rc, rs] = twiddle_sums(xr, w, k);
      const auto [ic, is] = twiddle_sums(xi, w, k);
      out[k] = {rc - is, rs + ic};
      if (k != 0 && k != n - k) out[n - k] = {rc + is, ic - rs};
    }
    out.resize(want);
    return out;
  }
}

/// ||a - b||_2 / ||b||_2 over the common entries (b is the reference); 0 when both are 0.
template <typename A>
long double relative_l2(std::span<const A> a, std::span<const lcomplex> b) {
  long double num = 0, den = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const lcomplex ai(static_cast<long double>(std::real(a[i])),
                      static_cast<long double>(std::imag(a[i])));
    num += std::norm(ai - b[i]);
    den += std::norm(b[i]);
  }
  if (den == 0) return std::sqrt(num);
  return std::sqrt(num / den);
}

}  // namespace sift::test
