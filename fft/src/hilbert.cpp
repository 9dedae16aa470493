// SPDX-License-Identifier: GPL-2.0-or-later
// Analytic signal by one-sided spectrum doubling (Marple, "Computing the discrete-time analytic
// signal via FFT", IEEE Trans. Signal Processing 47(9), 1999), scipy.signal.hilbert's variant.
#include "sift/fft/hilbert.hpp"

#include <algorithm>

#include "check.hpp"
#include "sift/fft/plan.hpp"

namespace sift::fft {

void analytic_signal(std::span<const double> x, std::span<std::complex<double>> out) {
  const std::size_t n = x.size();
  detail::require(n >= 1, "fft::analytic_signal", "x.size()", n, "not in [1, inf)");
  detail::require_size(out.size(), n, "fft::analytic_signal", "out");
  const auto real_plan = cached_real_plan(n);
  const auto complex_plan = cached_complex_plan(n);
  // The half spectrum goes into the first n/2+1 slots of `out`, then is weighted in place.
  const std::size_t half = n / 2 + 1;
  real_plan->forward(x, out.first(half), Scaling::none);
  const std::size_t positive_end = (n % 2 == 0) ? n / 2 : (n + 1) / 2;  // bins with weight 2
  for (std::size_t k = 1; k < positive_end; ++k) out[k] *= 2.0;
  std::fill(out.begin() + static_cast<std::ptrdiff_t>(half), out.end(), 0.0);
  complex_plan->inverse(out, out, Scaling::backward);
}

std::vector<std::complex<double>> analytic_signal(std::span<const double> x) {
  std::vector<std::complex<double>> z(x.size());
  analytic_signal(x, z);
  return z;
}

std::vector<double> hilbert_transform(std::span<const double> x) {
  const auto z = analytic_signal(x);
  std::vector<double> h(z.size());
  std::transform(z.begin(), z.end(), h.begin(), [](const auto& c) { return c.imag(); });
  return h;
}

}  // namespace sift::fft
