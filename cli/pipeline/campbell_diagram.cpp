// SPDX-License-Identifier: GPL-2.0-or-later
#include "pipeline/campbell_diagram.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "sift/sim/modes.hpp"

namespace sift::cli {

namespace dual_clutch = sim::dual_clutch;

Campbell campbell(const dual_clutch::Parameters& p, const std::vector<int>& gears,
                  const std::vector<double>& orders, double rpm_lo, double rpm_hi,
                  std::size_t points, sim::InertiaVariant variant) {
  Campbell c;
  c.orders = orders;
  c.gears = gears;
  for (std::size_t k = 0; k < points; ++k) {
    c.rpm.push_back(rpm_lo +
                    (rpm_hi - rpm_lo) * static_cast<double>(k) / static_cast<double>(points - 1));
  }
  c.rpm.back() = rpm_hi;
  for (const int gear : gears) {
    const sim::Network net = dual_clutch::gear_network(p, gear);
    const auto tf = sim::transient_frequencies(net, c.rpm, c.rpm, variant);
    int rigid = 0;
    for (const auto& m : sim::modes(sim::assemble(net, {.variant = variant, .rpm = rpm_lo}))) {
      if (!(m.frequency > 0.0)) ++rigid;
    }
    c.natural.push_back(tf.frequency);
    c.first_mode.push_back(rigid + 1);
    for (Eigen::Index j = 0; j < tf.frequency.cols(); ++j) {
      for (const double order : orders) {
        const auto gap = [&](std::size_t k) {
          return order * c.rpm[k] / 60.0 - tf.frequency(static_cast<Eigen::Index>(k), j);
        };
        for (std::size_t k = 0; k < points; ++k) {
          const double d0 = gap(k);
          double rpm = std::nan("");
          if (d0 == 0.0) {
            rpm = c.rpm[k];
          } else if (k + 1 < points && d0 * gap(k + 1) < 0.0) {
            const double d1 = gap(k + 1);
            rpm = c.rpm[k] + (c.rpm[k + 1] - c.rpm[k]) * d0 / (d0 - d1);
          }
          if (std::isnan(rpm)) continue;
          c.crossings.push_back(
              {0, gear, order, rigid + 1 + static_cast<int>(j), rpm, order * rpm / 60.0});
        }
      }
    }
  }
  std::stable_sort(c.crossings.begin(), c.crossings.end(),
                   [](const Crossing& a, const Crossing& b) {
                     return a.gear != b.gear ? a.gear < b.gear : a.rpm < b.rpm;
                   });
  for (std::size_t i = 0; i < c.crossings.size(); ++i)
    c.crossings[i].point = static_cast<int>(i + 1);
  return c;
}

io::Table campbell_table(const Campbell& c) {
  io::Table t;
  t.names.push_back("rpm");
  t.columns.push_back(c.rpm);
  for (const double o : c.orders) {
    t.names.push_back(fmt::format("order_{:g}_hz", o));
    std::vector<double> line;
    for (const double r : c.rpm) line.push_back(o * r / 60.0);
    t.columns.push_back(std::move(line));
  }
  for (std::size_t gi = 0; gi < c.gears.size(); ++gi) {
    const Eigen::MatrixXd& f = c.natural[gi];
    for (Eigen::Index j = 0; j < f.cols(); ++j) {
      t.names.push_back(
          fmt::format("gear{}_mode{}_hz", c.gears[gi], c.first_mode[gi] + static_cast<int>(j)));
      t.columns.emplace_back(f.col(j).data(), f.col(j).data() + f.rows());
    }
  }
  return t;
}

plot::Figure campbell_figure(const Campbell& c, const std::string& title) {
  plot::Panel p;
  p.x.label = "engine speed (rpm)";
  p.y.label = "frequency (Hz)";
  for (const double o : c.orders) {
    std::vector<double> f;
    for (const double r : c.rpm) f.push_back(o * r / 60.0);
    p.lines.push_back({.x = c.rpm, .y = f, .width = 2.0, .label = fmt::format("order {:g}", o)});
  }
  for (std::size_t gi = 0; gi < c.gears.size(); ++gi) {
    const Eigen::MatrixXd& f = c.natural[gi];
    for (Eigen::Index j = 0; j < f.cols(); ++j) {
      p.lines.push_back(
          {.x = c.rpm,
           .y = std::vector<double>(f.col(j).data(), f.col(j).data() + f.rows()),
           .width = 1.0,
           .dashed = true,
           .label = j == 0 && c.gears.size() > 1
                        ? fmt::format("gear {} modes", c.gears[gi])
                        : (c.gears.size() == 1 && j == 0 ? "natural frequencies" : "")});
    }
  }
  plot::Markers m;
  m.label = "resonance points";
  for (const auto& x : c.crossings) {
    m.x.push_back(x.rpm);
    m.y.push_back(x.frequency);
    m.texts.push_back(fmt::format("{}", x.point));
  }
  if (!m.x.empty()) p.markers.push_back(std::move(m));
  return {.title = title, .panels = {std::move(p)}};
}

}  // namespace sift::cli
