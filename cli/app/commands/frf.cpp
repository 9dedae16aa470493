// SPDX-License-Identifier: GPL-2.0-or-later
// `sift frf`: the frequency response between a harmonic torque at one node and a coordinate
// (an angle, or the relative angle of two nodes) of the DCT powertrain in one gear.
#include <fmt/core.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <memory>
#include <numbers>

#include "app/command.hpp"
#include "app/option_groups.hpp"
#include "pipeline/errors.hpp"
#include "pipeline/inputs.hpp"
#include "pipeline/powertrain_config.hpp"
#include "sift/io/limits.hpp"
#include "sift/io/writers.hpp"
#include "sift/sim/dual_clutch.hpp"
#include "sift/sim/modes.hpp"

namespace {

namespace sim = sift::sim;

struct Args {
  sift::cli::PowertrainArgs powertrain;
  sift::cli::AbsorberArgs absorber;
  std::string gear = "3";
  std::string input = "J1";
  std::string output_coordinate = "J2-J1";
  std::string quantity = "angle";
  double fmin = 1.0;
  double fmax = 1000.0;
  std::size_t points = 1000;
  bool log = false;
  double rpm = 1500.0;
  std::string path;
};

void run(const Args& a, const sift::cli::Command* cmd, const sift::cli::Globals& g) {
  sift::io::check_writable(a.path);
  if (!(a.fmax > a.fmin)) {
    throw sift::cli::InputError(fmt::format("--fmin {} must be below --fmax {}", a.fmin, a.fmax));
  }
  // The frequencies, the response and the five columns written (--points is range-checked).
  sift::io::check_memory(static_cast<double>(a.points) * 8.0 * 8.0,
                         fmt::format("--points {}", a.points), "give fewer --points");
  sim::dual_clutch::Parameters p = sift::cli::load_powertrain(a.powertrain.config);
  sift::cli::apply_absorber(a.absorber, p);
  const auto gears = sift::cli::parse_gears(a.gear, p, "--gear");
  if (gears.size() != 1) throw sift::cli::InputError("--gear: give one gear for frf");
  const sim::InertiaVariant variant = sift::cli::variant_of(a.powertrain.variant);
  const sim::LinearModel lin = sim::assemble(sim::dual_clutch::gear_network(p, gears.front()),
                                             {.variant = variant, .rpm = a.rpm});
  const sim::Coordinate out = sift::cli::parse_coordinate(a.output_coordinate);
  for (const std::string* name : {&a.input, &out.a, &out.b}) {
    if (name->empty()) continue;
    const auto& known = lin.node_names;
    if (std::find(known.begin(), known.end(), *name) == known.end()) {
      throw sift::cli::InputError(fmt::format("node '{}' is not in the gear {} model (nodes: {})",
                                              *name, gears.front(), fmt::join(known, ", ")));
    }
  }
  std::vector<double> f(a.points);
  for (std::size_t k = 0; k < a.points; ++k) {
    const double u = static_cast<double>(k) / static_cast<double>(a.points - 1);
    f[k] = a.log ? a.fmin * std::pow(a.fmax / a.fmin, u) : a.fmin + (a.fmax - a.fmin) * u;
  }
  f.back() = a.fmax;
  const sim::Response q = sim::parse_response(a.quantity);  // checked as parsed
  const auto h = sim::frf(lin, a.input, out, f, q);
  sift::io::Table t;
  t.names = {"freq_hz", "magnitude", "phase_deg", "real", "imag"};
  t.columns.assign(5, {});
  for (std::size_t k = 0; k < f.size(); ++k) {
    t.columns[0].push_back(f[k]);
    t.columns[1].push_back(std::abs(h[k]));
    t.columns[2].push_back(std::arg(h[k]) * 180.0 / std::numbers::pi);
    t.columns[3].push_back(h[k].real());
    t.columns[4].push_back(h[k].imag());
  }
  sift::io::write_table(a.path, t, sift::cli::provenance(cmd, g));
}

void setup(sift::cli::Command& app, sift::cli::Globals& g) {
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "frf",
      "Frequency response H(f) = output / input torque of the DCT powertrain in one gear: "
      "columns freq_hz, magnitude, phase_deg, real, imag (units rad/(N m), or per s, s^2)");
  sift::cli::add_powertrain_options(cmd, a->powertrain);
  sift::cli::add_absorber_options(cmd, a->absorber);
  cmd->add_option("--gear", a->gear, "Gear 1..6");
  cmd->add_option("--input", a->input, "Node where the harmonic torque acts");
  cmd->add_option("--output", a->output_coordinate,
                  "Output coordinate: NODE (its angle) or NODE-NODE (relative angle, e.g. J2-J1)");
  cmd->add_option("--quantity", a->quantity, "angle, velocity or acceleration of the output")
      ->check(sift::cli::IsMember({"angle", "velocity", "acceleration"}));
  cmd->add_option("--fmin", a->fmin, "Lowest frequency in Hz")->check(sift::cli::PositiveUpTo(1e6));
  cmd->add_option("--fmax", a->fmax, "Highest frequency in Hz")
      ->check(sift::cli::PositiveUpTo(1e6));
  cmd->add_option("--points", a->points, "Number of frequencies")
      ->check(sift::cli::Range(std::size_t{2}, std::size_t{10000000}));
  cmd->add_flag("--log", a->log, "Logarithmic frequency spacing (default linear)");
  cmd->add_option("--rpm", a->rpm, "Engine speed at which an rpm-following absorber is tuned")
      ->check(sift::cli::PositiveUpTo(1e5));
  cmd->add_option("-o,--out", a->path, "Output file: .csv, .npy or .json")->required();
  cmd->callback([a, cmd, &g] { run(*a, cmd, g); });
}

const sift::cli::Registrar reg{"frf", 42, &setup};

}  // namespace
