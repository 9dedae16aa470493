// SPDX-License-Identifier: GPL-2.0-or-later
// `sift sensitivity`: eigenvalue sensitivities dλ_r/dJ_n of the DCT powertrain to every
// physical inertia (paper section 2.2, Fig. 3-8), from the eigenvectors (first-order
// perturbation of the quadratic eigenproblem; docs/model.md row 8).
#include <fmt/core.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "app/command.hpp"
#include "app/option_groups.hpp"
#include "pipeline/errors.hpp"
#include "pipeline/inputs.hpp"
#include "pipeline/powertrain_config.hpp"
#include "sift/io/paths.hpp"
#include "sift/io/writers.hpp"
#include "sift/sim/dual_clutch.hpp"
#include "sift/sim/modes.hpp"

namespace {

namespace sim = sift::sim;
using nlohmann::json;

struct Args {
  sift::cli::PowertrainArgs powertrain;
  std::string gear = "3";
  std::string output;
  bool json = false;
  bool relative = false;
};

void run(const Args& a, const sift::cli::Command* cmd, const sift::cli::Globals& g) {
  if (!a.output.empty()) sift::io::check_writable(a.output);
  const sim::dual_clutch::Parameters p = sift::cli::load_powertrain(a.powertrain.config);
  const sim::InertiaVariant variant = sift::cli::variant_of(a.powertrain.variant);
  const auto gears = sift::cli::parse_gears(a.gear, p, "--gear");
  const sift::io::Provenance prov = sift::cli::provenance(cmd, g);

  sift::io::Table table;
  json out = {{"variant", sim::to_string(variant)}, {"gears", json::array()}};
  bool first_gear = true;
  for (const int gear : gears) {
    const sim::Network net = sim::dual_clutch::gear_network(p, gear);
    const sim::LinearModel lin = sim::assemble(net, {.variant = variant});
    const auto modes = sim::modes(lin);
    const Eigen::MatrixXcd d = sim::inertia_sensitivities(net, lin, modes, variant);
    if (first_gear) {
      table.names = {"gear", "mode", "frequency_hz"};
      for (const auto& node : net.nodes) {
        table.names.push_back("re_dlambda_d" + node.name);
        table.names.push_back("im_dlambda_d" + node.name);
      }
      table.columns.resize(table.names.size());
      first_gear = false;
    }
    json jg = {{"gear", gear}, {"nodes", json::array()}, {"modes", json::array()}};
    for (const auto& node : net.nodes) jg["nodes"].push_back(node.name);
    if (!a.json && a.output.empty()) {
      fmt::print(
          "gear {} ({} variant): {} per mode and inertia\n", gear, sim::to_string(variant),
          a.relative ? "(J/f) df/dJ (dimensionless)" : "df/dJ = Im(dl/dJ)/2pi in Hz/(kg m^2)");
      fmt::print("{:>4} {:>10}", "mode", "freq_Hz");
      for (const auto& node : net.nodes) fmt::print(" {:>11}", node.name);
      fmt::print("\n");
    }
    for (std::size_t r = 0; r < modes.size(); ++r) {
      const sim::Mode& m = modes[r];
      const auto ri = static_cast<Eigen::Index>(r);
      table.columns[0].push_back(gear);
      table.columns[1].push_back(static_cast<double>(r + 1));
      table.columns[2].push_back(m.frequency);
      json per_node = json::object();
      for (std::size_t j = 0; j < net.nodes.size(); ++j) {
        const auto v = d(ri, static_cast<Eigen::Index>(j));
        table.columns[3 + 2 * j].push_back(v.real());
        table.columns[4 + 2 * j].push_back(v.imag());
        per_node[net.nodes[j].name] = {v.real(), v.imag()};
      }
      jg["modes"].push_back({{"mode", r + 1},
                             {"frequency_hz", m.frequency},
                             {"rigid", m.rigid},
                             {"dlambda_dJ", per_node}});
      if (!a.json && a.output.empty()) {
        fmt::print("{:>4} {:>10.3f}", r + 1, m.frequency);
        for (std::size_t j = 0; j < net.nodes.size(); ++j) {
          const double df = d(ri, static_cast<Eigen::Index>(j)).imag() / (2.0 * std::numbers::pi);
          const double shown =
              a.relative ? (m.frequency > 0.0 ? df * net.nodes[j].inertia / m.frequency : 0.0) : df;
          fmt::print(" {:>11.4g}", shown);
        }
        fmt::print("\n");
      }
    }
    if (!a.json && a.output.empty()) fmt::print("\n");
    out["gears"].push_back(std::move(jg));
  }
  out["provenance"] = sift::io::to_json(prov);
  if (a.json) fmt::print("{}\n", out.dump(2));
  if (!a.output.empty()) {
    if (sift::io::extension_of(a.output) == ".json") {
      sift::io::write_json(a.output, out);
    } else {
      sift::io::write_table(a.output, table, prov);
    }
  }
}

void setup(sift::cli::Command& app, sift::cli::Globals& g) {
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "sensitivity",
      "Eigenvalue sensitivities dl_r/dJ_n to every inertia (paper Fig. 3-8): a table of "
      "df/dJ = Im(dl/dJ)/2pi per mode and inertia, or CSV/NPY/JSON with -o");
  sift::cli::add_powertrain_options(cmd, a->powertrain);
  cmd->add_option("--gear", a->gear, "Gear 1..6 or all");
  cmd->add_flag("--relative", a->relative,
                "Table shows (J_n/f_r) df_r/dJ_n: the relative change of f per relative change "
                "of J");
  cmd->add_flag("--json", a->json,
                "Print JSON: per mode {node: [Re, Im] of dl/dJ in 1/(s kg m^2)}");
  cmd->add_option("-o,--output", a->output,
                  "Write FILE: .csv/.npy (one row per gear and mode: gear, mode, frequency_hz, "
                  "re_dlambda_dJ<node>, im_dlambda_dJ<node>, ...) or .json");
  cmd->callback([a, cmd, &g] { run(*a, cmd, g); });
}

const sift::cli::Registrar reg{"sensitivity", 41, &setup};

}  // namespace
