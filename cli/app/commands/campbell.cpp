// SPDX-License-Identifier: GPL-2.0-or-later
// `sift campbell`: engine-order excitation lines f = order·rpm/60 against the natural
// frequencies of the DCT powertrain over an rpm range, per gear, and the crossings where they
// meet (the resonance points of the paper's Fig. 15). With an rpm-following absorber the
// natural frequencies vary with rpm (Fig. 18/19); the crossings are then found on the grid.
#include <fmt/core.h>
#include <fmt/format.h>

#include <cmath>
#include <memory>

#include "app/command.hpp"
#include "app/option_groups.hpp"
#include "pipeline/campbell_diagram.hpp"
#include "pipeline/errors.hpp"
#include "pipeline/figures.hpp"
#include "pipeline/inputs.hpp"
#include "pipeline/powertrain_config.hpp"
#include "sift/io/writers.hpp"
#include "sift/sim/dual_clutch.hpp"
#include "sift/sim/modes.hpp"

namespace {

namespace sim = sift::sim;
namespace dual_clutch = sift::sim::dual_clutch;
using nlohmann::json;
using sift::cli::InputError;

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

void run(const Args& a, const sift::cli::Command* cmd, const sift::cli::Globals& g) {
  if (!a.path.empty()) sift::io::check_writable(a.path);
  sift::cli::check_plot_outputs(a.plot);
  const sift::cli::RpmRange range = sift::cli::parse_rpm(a.rpm, "--rpm");
  const double lo = range.from, hi = range.to;
  if (!range.ramp || !(hi > lo)) {
    throw InputError(fmt::format("--rpm '{}': give LO:HI with LO < HI, e.g. 1500:4500", a.rpm));
  }
  dual_clutch::Parameters p = sift::cli::load_powertrain(a.powertrain.config);
  sift::cli::apply_absorber(a.absorber, p, lo, hi);
  std::vector<double> orders = a.orders;
  if (orders.empty()) {
    for (const auto& h : p.engine.harmonics) orders.push_back(h.order);
  }
  if (orders.empty()) throw InputError("--orders: the configuration has no harmonics; give some");
  const auto gears = sift::cli::parse_gears(a.gear, p, "--gear");
  const sim::InertiaVariant variant = sift::cli::variant_of(a.powertrain.variant);
  const sift::cli::Campbell c = sift::cli::campbell(p, gears, orders, lo, hi, a.points, variant);

  const sift::io::Table t = sift::cli::campbell_table(c);
  const sift::io::Provenance prov = sift::cli::provenance(cmd, g);
  if (!a.path.empty()) sift::io::write_table(a.path, t, prov);
  if (a.plot.wanted()) {
    sift::cli::write_plot(sift::cli::campbell_figure(
                              c, a.plot.title.empty() ? fmt::format("Campbell diagram ({} variant)",
                                                                    sim::to_string(variant))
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
    const json out = {{"variant", sim::to_string(variant)},
                      {"rpm", {lo, hi}},
                      {"orders", c.orders},
                      {"gears", gears_j},
                      {"crossings", cross},
                      {"provenance", sift::io::to_json(prov)}};
    fmt::print("{}\n", out.dump(2));
    return;
  }
  fmt::print("engine orders {} over {:g}-{:g} rpm ({} variant{}): {} crossings\n",
             fmt::join(c.orders, ", "), lo, hi, sim::to_string(variant),
             p.absorber.node.empty() ? "" : ", absorber on " + p.absorber.node, c.crossings.size());
  fmt::print("{:>5} {:>4} {:>5} {:>4} {:>9} {:>9}\n", "point", "gear", "order", "mode", "rpm",
             "freq_Hz");
  for (const auto& x : c.crossings) {
    fmt::print("{:>5} {:>4} {:>5g} {:>4} {:>9.1f} {:>9.2f}\n", x.point, x.gear, x.order, x.mode,
               x.rpm, x.frequency);
  }
}

void setup(sift::cli::Command& app, sift::cli::Globals& g) {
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
      ->check(sift::cli::PositiveUpTo(1000.0));
  cmd->add_option("--rpm", a->rpm, "Engine speed range LO:HI in rpm");
  cmd->add_option("--points", a->points,
                  "rpm grid points (an eigenproblem per gear each: 10^5 take about 30 s)")
      ->check(sift::cli::Range(std::size_t{2}, std::size_t{100000}));
  cmd->add_flag("--json", a->json, "Print the crossings and frequency ranges as JSON");
  sift::cli::add_plot_options(cmd, a->plot);
  cmd->add_option("-o,--output", a->path,
                  "Write the lines: .csv/.npy/.json with columns rpm, order_<n>_hz, "
                  "gear<g>_mode<m>_hz");
  cmd->callback([a, cmd, &g] { run(*a, cmd, g); });
}

const sift::cli::Registrar reg{"campbell", 44, &setup};

}  // namespace
