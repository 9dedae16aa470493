// SPDX-License-Identifier: GPL-2.0-or-later
// Uses each installed library once and checks an analytic result, so that a package that
// links but computes nothing useful fails too: the FFT of a bin-centred tone, the EMD of two
// well-separated tones (completeness), and the closed-form frequency of two inertias on a shaft.
// It prints the version from the generated <sift/version.hpp> and, when the build passes
// SIFT_EXPECTED_VERSION (the version CMake found), fails if the two differ.
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <string_view>
#include <vector>

#include "sift/fft/plan.hpp"
#include "sift/hht/emd.hpp"
#include "sift/sim/modes.hpp"
#include "sift/sim/network.hpp"
#include "sift/version.hpp"

int main() {
  const std::size_t n = 1024;
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i)
    x[i] = std::cos(2.0 * std::numbers::pi * 32.0 * static_cast<double>(i) / n) +
           0.5 * std::cos(2.0 * std::numbers::pi * 4.0 * static_cast<double>(i) / n);
  const sift::fft::RealPlan plan(n);
  std::vector<std::complex<double>> spec(plan.spectrum_size());
  plan.forward(x, spec);
  const bool fft_ok = std::abs(std::abs(spec[32]) - n / 2.0) < 1e-9 * n;

  const sift::hht::Decomposition d = sift::hht::emd(x);
  double worst = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double s = d.residual(static_cast<Eigen::Index>(i));
    for (Eigen::Index k = 0; k < d.imfs.cols(); ++k) s += d.imfs(static_cast<Eigen::Index>(i), k);
    worst = std::max(worst, std::abs(s - x[i]));
  }
  const bool emd_ok = d.size() >= 2 && worst < 1e-12;

  sift::sim::Network net;
  net.nodes = {{"A", 0.5}, {"B", 2.0}};
  net.shafts = {{.name = "K", .from = "A", .to = "B", .stiffness = 1.0e4}};
  const auto modes = sift::sim::modes(sift::sim::assemble(net));
  const double f = std::sqrt(1.0e4 * (1.0 / 0.5 + 1.0 / 2.0)) / (2.0 * std::numbers::pi);
  const bool sim_ok = modes.size() == 2 && std::abs(modes[1].frequency - f) < 1e-9 * f;

#ifdef SIFT_EXPECTED_VERSION
  const bool version_ok = sift::version_string == std::string_view{SIFT_EXPECTED_VERSION};
#else
  const bool version_ok = true;
#endif

  std::printf("sift %s%s: fft %s, emd %s (%zu IMFs, completeness %.2e), sim %s (%.6f Hz)\n",
              sift::version_string.data(), version_ok ? "" : " (not the version CMake found)",
              fft_ok ? "ok" : "FAIL", emd_ok ? "ok" : "FAIL", d.size(), worst,
              sim_ok ? "ok" : "FAIL", modes.size() == 2 ? modes[1].frequency : 0.0);
  return fft_ok && emd_ok && sim_ok && version_ok ? 0 : 1;
}
