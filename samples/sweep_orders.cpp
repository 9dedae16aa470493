// SPDX-License-Identifier: GPL-2.0-or-later
// sift::sim -> sift::hht: simulate an engine sweep, then split the response into its engine
// orders with an order-masked EMD and read their instantaneous frequencies.
//
// The paper's powertrain in 2nd gear (no absorber) is driven by the engine torque of Eq. 13,
// T_E0 (1 + 1.8 sin(2 phi) + 0.7 sin(4 phi)) with phi the engine angle, while the engine speed
// ramps 1500 -> 3000 rpm over 4 s (CVODE BDF, output at 5 kHz). The relative angular
// acceleration of J2 against J1 (across the first shaft, K1 + C1) then holds both orders, an
// octave apart: too close for plain EMD to separate. Masking signals that follow orders 4 and 2
// along phi (trapezoid rule over the rpm) take out one IMF per order, so IMF 1's instantaneous
// frequency should follow 4 rpm / 60 and IMF 2's 2 rpm / 60, within a fraction of a per cent.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "sift/hht/emd.hpp"
#include "sift/hht/instantaneous.hpp"
#include "sift/sim/dual_clutch.hpp"
#include "sift/sim/simulate.hpp"

namespace hht = sift::hht;
namespace sim = sift::sim;
namespace dc = sift::sim::dual_clutch;

namespace {

/// Column of a DOF in the result, by name.
Eigen::Index dof(const sim::SimResult& r, const std::string& name) {
  for (std::size_t k = 0; k < r.dofs.size(); ++k) {
    if (r.dofs[k] == name) return static_cast<Eigen::Index>(k);
  }
  return -1;
}

}  // namespace

int main() {
  constexpr double fs = 5000.0, duration = 4.0;
  const dc::Scenario sc = dc::sweep(dc::Parameters{}, 2, 1500.0, 3000.0, duration, fs);
  const sim::SimResult r = sim::simulate(sc.network, sc.drive, sc.options);
  if (!r.ok() || dof(r, "J1") < 0 || dof(r, "J2") < 0) {
    std::printf("simulation failed: %s\n", r.message.c_str());
    return 1;
  }
  const std::size_t n = r.rows();
  const Eigen::VectorXd x = r.accel.col(dof(r, "J2")) - r.accel.col(dof(r, "J1"));

  // Order masks: the engine angle phi (rad) by the trapezoid rule from the engine speed (rpm).
  hht::MaskOptions mask;
  mask.orders = {4.0, 2.0};  // the higher order first: a masked sifting takes what lies above
  mask.max_imfs = 2;
  mask.shaft_angle.assign(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    mask.shaft_angle[i] = mask.shaft_angle[i - 1] +
                          2.0 * std::numbers::pi / 60.0 * 0.5 * (r.rpm[i - 1] + r.rpm[i]) / fs;
  }
  const hht::Decomposition d = hht::mask_emd({x.data(), n}, {}, mask);
  const hht::Instantaneous inst = hht::instantaneous(d, {.sample_rate = fs});

  std::printf("sweep: %zu samples; order-masked EMD: %zu IMFs\n", n, d.size());
  if (d.size() != 2) return 1;
  // Per IMF and per second of the sweep: the mean instantaneous frequency over the reliable
  // samples beside the order line's mean over the same samples.
  std::printf("imf order from_s to_s mean_if_hz order_line_hz deviation_pct\n");
  double worst = 0.0;
  for (std::size_t k = 0; k < 2; ++k) {
    for (int second = 1; second < static_cast<int>(duration); ++second) {
      double f_sum = 0.0, line_sum = 0.0;
      std::size_t count = 0;
      for (auto i = static_cast<std::size_t>(second * fs);
           i < static_cast<std::size_t>((second + 1) * fs) && i < n; ++i) {
        if (!inst.reliable(i, k)) continue;
        f_sum += inst.frequency(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k));
        line_sum += mask.orders[k] * r.rpm[i] / 60.0;
        ++count;
      }
      if (count == 0) return 1;
      const double deviation = 100.0 * (f_sum - line_sum) / line_sum;
      worst = std::max(worst, std::abs(deviation));
      std::printf("%zu %.0f %d %d %.4f %.4f %.4f\n", k + 1, mask.orders[k], second, second + 1,
                  f_sum / static_cast<double>(count), line_sum / static_cast<double>(count),
                  deviation);
    }
  }
  std::printf("largest deviation from the order lines: %.4f %%\n", worst);
  return worst < 1.0 ? 0 : 1;
}
