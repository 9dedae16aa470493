// SPDX-License-Identifier: GPL-2.0-or-later
// `sift frf`: the frequency response between a harmonic torque at one node and a coordinate
// (an angle, or the relative angle of two nodes) of the DCT powertrain in one gear.
// The response itself is pipeline/simulation.cpp (shared with the Python package).
#include <memory>

#include "app/command.hpp"
#include "app/option_groups.hpp"
#include "pipeline/inputs.hpp"
#include "pipeline/simulation.hpp"
#include "sift/io/writers.hpp"

namespace {

struct Args {
  sift::cli::FrfArgs frf;
  std::string path;
};

void run(const Args& a, const sift::cli::Command* cmd, const sift::cli::Globals& g) {
  sift::io::check_writable(a.path);
  const sift::cli::FrfTable t = sift::cli::frf_table(a.frf);
  sift::io::write_table(a.path, t.table, sift::cli::provenance(cmd, g));
}

void setup(sift::cli::Command& app, sift::cli::Globals& g) {
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "frf",
      "Frequency response H(f) = output / input torque of the DCT powertrain in one gear: "
      "columns freq_hz, magnitude, phase_deg, real, imag (units rad/(N m), or per s, s^2)");
  sift::cli::add_powertrain_options(cmd, a->frf.powertrain);
  sift::cli::add_absorber_options(cmd, a->frf.absorber);
  cmd->add_option("--gear", a->frf.gear, "Gear 1..6");
  cmd->add_option("--input", a->frf.input, "Node where the harmonic torque acts");
  cmd->add_option("--output", a->frf.output_coordinate,
                  "Output coordinate: NODE (its angle) or NODE-NODE (relative angle, e.g. J2-J1)");
  cmd->add_option("--quantity", a->frf.quantity, "angle, velocity or acceleration of the output")
      ->check(sift::cli::IsMember({"angle", "velocity", "acceleration"}));
  cmd->add_option("--fmin", a->frf.fmin, "Lowest frequency in Hz")
      ->check(sift::cli::PositiveUpTo(1e6));
  cmd->add_option("--fmax", a->frf.fmax, "Highest frequency in Hz")
      ->check(sift::cli::PositiveUpTo(1e6));
  cmd->add_option("--points", a->frf.points, "Number of frequencies")
      ->check(sift::cli::Range(std::size_t{2}, std::size_t{10000000}));
  cmd->add_flag("--log", a->frf.log, "Logarithmic frequency spacing (default linear)");
  cmd->add_option("--rpm", a->frf.rpm, "Engine speed at which an rpm-following absorber is tuned")
      ->check(sift::cli::PositiveUpTo(1e5));
  cmd->add_option("-o,--out", a->path, "Output file: .csv, .npy or .json")->required();
  cmd->callback([a, cmd, &g] { run(*a, cmd, g); });
}

const sift::cli::Registrar reg{"frf", 42, &setup};

}  // namespace
