// SPDX-License-Identifier: GPL-2.0-or-later
// sift::sim: the natural frequencies and damping of the paper's powertrain in 3rd gear (Table 2).
//
// The six-DOF model of the paper's Eq. 1 (engine J1 ... vehicle J6, Table 1 parameters) is built
// as a torsional network, its gear meshes are eliminated into M, C, K, and the state-space
// eigenproblem gives one mode per conjugate pair lambda = h + i w_d: frequency w_d / 2 pi and the
// paper's damping ratio -h / w_d. Mode 1 is the free rotation of the whole driveline
// (lambda = 0). With the inertias reflected as the paper prints them (InertiaVariant::paper),
// modes 3-6 come out within 0.01 % of Table 2 and the damping of modes 2-5 within 0.003 points;
// mode 2, the vehicle mode, is 1.575 Hz against the printed 1.60 with either variant, and mode 6's
// damping 0.046 % against 0.00 (docs/reproduction.md). Reflected with the square of the ratio
// (kinematically consistent, the library's default) modes 4 and 5 move down by 6 Hz.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sift/sim/dual_clutch.hpp"
#include "sift/sim/modes.hpp"
#include "sift/sim/network.hpp"

namespace sim = sift::sim;
namespace dc = sift::sim::dual_clutch;

int main() {
  constexpr int gear = 3;
  // Table 2 as printed (3rd gear), Hz and %; the damping column read as modes 2-6.
  const double table2_hz[6] = {0.00, 1.60, 33.21, 84.20, 356.81, 522.57};
  const double table2_damping[6] = {0.0, 12.50, 22.03, 3.12, 0.12, 0.00};

  const dc::Parameters p;  // Table 1-3
  const sim::Network net = dc::gear_network(p, gear);
  const sim::LinearModel model = sim::assemble(net, {.variant = sim::InertiaVariant::paper});
  const auto paper = sim::modes(model);
  const auto consistent =
      sim::modes(sim::assemble(net, {.variant = sim::InertiaVariant::consistent}));

  std::printf("gear %d: %zu nodes, %zu DOFs after the meshes\n", gear, net.nodes.size(),
              model.size());
  std::printf("mode table2_hz paper_hz table2_damping_pct paper_damping_pct consistent_hz\n");
  double worst = 0.0;  // modes 3-6, relative
  for (std::size_t k = 0; k < paper.size() && k < 6; ++k) {
    const auto& m = paper[k];
    if (m.rigid) {
      std::printf("%zu %.2f rigid - - rigid\n", k + 1, table2_hz[k]);
      continue;
    }
    std::printf("%zu %.2f %.4f %.2f %.4f %.4f\n", k + 1, table2_hz[k], m.frequency,
                table2_damping[k], 100.0 * m.damping_paper, consistent[k].frequency);
    if (k >= 2) worst = std::max(worst, std::abs(m.frequency - table2_hz[k]) / table2_hz[k]);
  }
  std::printf("modes 3-6 against Table 2: largest difference %.4f %%\n", 100.0 * worst);
  return paper.size() == 6 && worst < 1e-4 ? 0 : 1;
}
