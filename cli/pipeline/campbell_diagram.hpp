// SPDX-License-Identifier: GPL-2.0-or-later
// The Campbell diagram of the DCT powertrain (paper Fig. 15): engine-order excitation lines
// f = order·rpm/60 against the natural frequencies per gear over an rpm range, and the
// crossings where they meet (the paper's resonance points). Shared by `sift campbell` and the
// study. With an rpm-following absorber the natural frequencies vary with rpm (Fig. 18/19).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "sift/io/table.hpp"
#include "sift/plot/figure.hpp"
#include "sift/sim/dual_clutch.hpp"
#include "sift/sim/network.hpp"

namespace sift::cli {

/// One engine order meeting one natural frequency.
struct Crossing {
  int point = 0;  ///< 1-based, in order of gear then rpm (the paper's "resonance point" labels)
  int gear = 0;
  double order = 0.0;
  int mode = 0;  ///< numbered as `sift modes` does (mode 1 = rigid)
  double rpm = 0.0;
  double frequency = 0.0;  ///< Hz
};

/// Everything a Campbell diagram shows.
struct Campbell {
  std::vector<double> rpm;
  std::vector<double> orders;
  std::vector<int> gears;
  /// Per gear: rows = rpm, cols = oscillating modes (ascending; NaN where missing).
  std::vector<Eigen::MatrixXd> natural;
  std::vector<int> first_mode;  ///< per gear: the mode number of column 0
  std::vector<Crossing> crossings;
};

/// `points` rpm values from rpm_lo to rpm_hi (>= 2), every gear in `gears`.
[[nodiscard]] Campbell campbell(const sim::dual_clutch::Parameters& p,
                                const std::vector<int>& gears, const std::vector<double>& orders,
                                double rpm_lo, double rpm_hi, std::size_t points,
                                sim::InertiaVariant variant);
/// Columns rpm, order_<o>_hz..., gear<g>_mode<m>_hz...
[[nodiscard]] io::Table campbell_table(const Campbell& c);
/// Fig. 15: the engine-order lines, every gear's natural frequencies over rpm, and the
/// crossings marked and numbered.
[[nodiscard]] plot::Figure campbell_figure(const Campbell& c, const std::string& title);

}  // namespace sift::cli
