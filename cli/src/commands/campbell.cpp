// SPDX-License-Identifier: GPL-2.0-or-later
// `sift campbell`: engine-order excitation lines f = order·rpm/60 against the natural
// frequencies of the DCT powertrain over an rpm range, per gear, and the crossings where they
// meet (the resonance points of the paper's Fig. 15). With an rpm-following absorber the
// natural frequencies vary with rpm (Fig. 18/19); the crossings are then found on the grid.
#include <fmt/core.h>
#include <fmt/format.h>

#include <cmath>
#include <memory>

#include "core/command.hpp"
#include "core/errors.hpp"
#include "core/options.hpp"
#include "core/plot_output.hpp"
#include "io/powertrain_config.hpp"
#include "io/writers.hpp"
#include "sift/sim/dct.hpp"
#include "sift/sim/modes.hpp"

namespace {

namespace sim = sift::sim;
namespace dct = sift::sim::dct;
using nlohmann::json;
using sift::cli::InputError;

/// One engine order meeting one natural frequency.
struct Crossing {
  int point = 0;  ///< 1-based, in order of gear then rpm (the paper's "resonance point" labels)
  int gear = 0;
  double order = 0.0;
  int mode = 0;  ///< numbered as `sift modes` does (mode 1 = rigid)
  double rpm = 0.0;
  double frequency = 0.0;  ///< Hz
};

/// Everything a Campbell diagram shows (table, and later a plot).
struct Campbell {
  std::vector<double> rpm;
  std::vector<double> orders;
  std::vector<int> gears;
  /// Per gear: rows = rpm, cols = oscillating modes (ascending; NaN where missing).
  std::vector<Eigen::MatrixXd> natural;
  std::vector<int> first_mode;  ///< per gear: the mode number of column 0
  std::vector<Crossing> crossings;
};

Campbell campbell(const dct::Parameters& p, const std::vector<int>& gears,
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
    const sim::Network net = dct::gear_network(p, gear);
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

struct Args {
  sift::cli::PowertrainArgs powertrain;
  sift::cli::AbsorberArgs absorber;
  std::string gear = "all";
  std::vector<double> orders;
  std::string rpm = "1500:4500";
  std::size_t points = 301;
  bool json = false;
  std::string path;
  sift::cli::PlotArgs plot;
};

/// Fig. 15: the engine-order lines, every gear's natural frequencies over rpm, and the
/// crossings marked and numbered.
sift::cli::plot::Figure campbell_figure(const Campbell& c, const std::string& title) {
  namespace plot = sift::cli::plot;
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

void run(const Args& a, const CLI::App* cmd, const sift::cli::Globals& g) {
  if (!a.path.empty()) sift::cli::check_writable(a.path);
  sift::cli::check_plot_outputs(a.plot);
  const sift::cli::RpmRange range = sift::cli::parse_rpm(a.rpm, "--rpm");
  const double lo = range.from, hi = range.to;
  if (!range.ramp || !(hi > lo)) {
    throw InputError(fmt::format("--rpm '{}': give LO:HI with LO < HI, e.g. 1500:4500", a.rpm));
  }
  if (a.points < 2) throw InputError("--points must be at least 2");
  dct::Parameters p = sift::cli::read_powertrain_config(a.powertrain.config);
  sift::cli::apply_absorber(a.absorber, p, lo, hi);
  std::vector<double> orders = a.orders;
  if (orders.empty()) {
    for (const auto& h : p.engine.harmonics) orders.push_back(h.order);
  }
  if (orders.empty()) throw InputError("--orders: the configuration has no harmonics; give some");
  const auto gears = sift::cli::parse_gears(a.gear, p, "--gear");
  const sim::InertiaVariant variant = sift::cli::variant_of(a.powertrain.variant);
  const Campbell c = campbell(p, gears, orders, lo, hi, a.points, variant);

  sift::cli::Table t;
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
  const sift::cli::Provenance prov = sift::cli::provenance(cmd, g);
  if (!a.path.empty()) sift::cli::write_table(a.path, t, prov);
  if (a.plot.wanted()) {
    sift::cli::write_plot(
        campbell_figure(c, a.plot.title.empty() ? fmt::format("Campbell diagram ({} variant)",
                                                              sift::cli::variant_name(variant))
                                                : a.plot.title),
        a.plot);
  }

  if (a.json) {
    json cross = json::array();
    for (const auto& x : c.crossings) {
      cross.push_back({{"point", x.point},
                       {"gear", x.gear},
                       {"order", x.order},
                       {"mode", x.mode},
                       {"rpm", x.rpm},
                       {"frequency_hz", x.frequency}});
    }
    json gears_j = json::array();
    for (std::size_t gi = 0; gi < c.gears.size(); ++gi) {
      const Eigen::MatrixXd& f = c.natural[gi];
      json modes = json::array();
      for (Eigen::Index j = 0; j < f.cols(); ++j) {
        modes.push_back({{"mode", c.first_mode[gi] + static_cast<int>(j)},
                         {"min_hz", f.col(j).minCoeff()},
                         {"max_hz", f.col(j).maxCoeff()}});
      }
      gears_j.push_back({{"gear", c.gears[gi]}, {"modes", modes}});
    }
    const json out = {{"variant", sift::cli::variant_name(variant)},
                      {"rpm", {lo, hi}},
                      {"orders", c.orders},
                      {"gears", gears_j},
                      {"crossings", cross},
                      {"provenance", sift::cli::to_json(prov)}};
    fmt::print("{}\n", out.dump(2));
    return;
  }
  fmt::print("engine orders {} over {:g}-{:g} rpm ({} variant{}): {} crossings\n",
             fmt::join(c.orders, ", "), lo, hi, sift::cli::variant_name(variant),
             p.absorber.node.empty() ? "" : ", absorber on " + p.absorber.node, c.crossings.size());
  fmt::print("{:>5} {:>4} {:>5} {:>4} {:>9} {:>9}\n", "point", "gear", "order", "mode", "rpm",
             "freq_Hz");
  for (const auto& x : c.crossings) {
    fmt::print("{:>5} {:>4} {:>5g} {:>4} {:>9.1f} {:>9.2f}\n", x.point, x.gear, x.order, x.mode,
               x.rpm, x.frequency);
  }
}

void setup(CLI::App& app, sift::cli::Globals& g) {
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "campbell",
      "Campbell diagram: engine-order lines against the natural frequencies over rpm, per gear, "
      "and their crossings (resonance points, paper Fig. 15)");
  sift::cli::add_powertrain_options(cmd, a->powertrain);
  sift::cli::add_absorber_options(cmd, a->absorber);
  cmd->add_option("--gear", a->gear, "Gear 1..6 or all");
  cmd->add_option("--orders", a->orders, "Engine orders (default: the configuration's harmonics)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  cmd->add_option("--rpm", a->rpm, "Engine speed range LO:HI in rpm");
  cmd->add_option("--points", a->points, "rpm grid points");
  cmd->add_flag("--json", a->json, "Print the crossings and frequency ranges as JSON");
  sift::cli::add_plot_options(cmd, a->plot);
  cmd->add_option("-o,--output", a->path,
                  "Write the lines: .csv/.npy/.json with columns rpm, order_<n>_hz, "
                  "gear<g>_mode<m>_hz");
  cmd->callback([a, cmd, &g] { run(*a, cmd, g); });
}

const sift::cli::Registrar reg{"campbell", 44, &setup};

}  // namespace
