// SPDX-License-Identifier: GPL-2.0-or-later
// `sift simulate sweep|shift|sequence|steady`: a time simulation of the DCT powertrain (CVODE
// BDF or ARKODE's explicit Runge-Kutta, --integrator), written as a trace (CSV, NPY or float32
// WAV in physical units) plus a JSON manifest beside it (`<trace>.manifest.json`): the
// parameters, the channel names and units, the sample rate, the rpm track and the clutch events.
// The scenario itself is pipeline/simulation.cpp (shared with the Python package).
#include <fmt/core.h>

#include <memory>

#include "app/command.hpp"
#include "app/option_groups.hpp"
#include "pipeline/errors.hpp"
#include "pipeline/figures.hpp"
#include "pipeline/inputs.hpp"
#include "pipeline/simulation.hpp"
#include "sift/io/paths.hpp"
#include "sift/io/writers.hpp"

namespace {

using sift::cli::InputError;

struct Args {
  sift::cli::SimulationArgs sim;
  std::string path;
  sift::cli::PlotArgs plot;
};

void run(const Args& args, const sift::cli::Command* cmd, const sift::cli::Globals& g) {
  const sift::cli::SimulationArgs& a = args.sim;
  sift::io::check_writable(args.path);
  const std::string ext = sift::io::extension_of(args.path);
  if (ext != ".csv" && ext != ".npy" && ext != ".wav") {
    throw InputError(fmt::format("{}: write the trace as .csv, .npy or .wav", args.path));
  }
  const std::string manifest_path = args.path + ".manifest.json";
  sift::io::check_writable(manifest_path);
  sift::cli::check_plot_outputs(args.plot);
  const sift::io::Provenance prov = sift::cli::provenance(cmd, g);
  const sift::cli::Simulation s = sift::cli::simulate_trace(a, args.path, ext, prov, g);
  sift::io::write_table(args.path, s.table, prov, a.fs);
  sift::io::write_json(manifest_path, s.manifest);
  if (args.plot.wanted()) {
    sift::cli::write_plot(
        sift::cli::trace_stack(
            s.table, args.plot.title.empty() ? "sift simulate " + a.scenario : args.plot.title, 8),
        args.plot);
  }
  if (!g.quiet) {
    fmt::print(stderr, "sift: {} rows x {} channels -> {} (+ {}); {} clutch events\n", s.rows,
               s.channels, args.path, manifest_path, s.events);
  }
}

void add_scenario(sift::cli::Command* parent, const char* name, const char* help,
                  const std::shared_ptr<Args>& a, sift::cli::Globals& g) {
  auto* cmd = parent->add_subcommand(name, help);
  sift::cli::add_powertrain_options(cmd, a->sim.powertrain);
  a->plot.height = 800;
  sift::cli::add_plot_options(cmd, a->plot);
  const std::string scenario = name;
  if (scenario == "steady" || scenario == "sweep") {
    cmd->add_option("--gear", a->sim.gear, "Gear 1..6")->check(sift::cli::Range(1, 99));
  }
  if (scenario == "shift") {
    cmd->add_option("--from", a->sim.from, "Off-going gear")->check(sift::cli::Range(1, 99));
    cmd->add_option("--to", a->sim.to, "On-coming gear (the other clutch: odd <-> even)")
        ->check(sift::cli::Range(1, 99));
  }
  if (scenario == "sequence") {
    cmd->add_option("--gears", a->sim.gears, "Gears in order, alternating odd and even");
    cmd->add_option("--interval", a->sim.interval,
                    "Seconds from one shift's start to the next (default: shift length + 1 s)")
        ->check(sift::cli::PositiveUpTo(1e6));
  }
  if (scenario == "shift" || scenario == "sequence") {
    cmd->add_option("--shift-at", a->sim.shift_at, "Start of the (first) shift's torque phase, s")
        ->check(sift::cli::PositiveUpTo(1e6));
  }
  cmd->add_option("--rpm", a->sim.rpm,
                  scenario == "sweep"
                      ? "Engine speed ramp FROM:TO in rpm over the run (default 1500:4500)"
                      : "Engine speed in rpm (default 1500), or FROM:TO for a ramp over the run");
  cmd->add_option("--duration", a->sim.duration,
                  scenario == "sweep"    ? "Simulated seconds (default 30)"
                  : scenario == "steady" ? "Simulated seconds (default 2)"
                                         : "Simulated seconds (default: last shift end + 1 s)")
      ->check(sift::cli::PositiveUpTo(1e6));
  cmd->add_option("--fs", a->sim.fs, "Output sample rate in Hz (dense output, exact grid)")
      ->check(sift::cli::PositiveUpTo(1e7));
  sift::cli::add_absorber_options(cmd, a->sim.absorber);
  cmd->add_option("--excitation", a->sim.excitation,
                  "Harmonic phase: physical (order x integrated engine angle) or paper-literal "
                  "(sin(n w(t) t) as Eq. 13 is printed); default: the configuration's")
      ->check(sift::cli::IsMember({"physical", "paper-literal"}));
  cmd->add_option("--road", a->sim.road,
                  "Road load: balance (holds the mean engine torque, as the paper), eq14 "
                  "(Eq. 14 with the wheel speed) or none")
      ->check(sift::cli::IsMember({"balance", "eq14", "none"}));
  cmd->add_option("--rtol", a->sim.rtol, "Relative tolerance (default: the library's)")
      ->check(sift::cli::PositiveUpTo(0.5));
  cmd->add_option("--atol", a->sim.atol, "Absolute tolerance (default: the library's)")
      ->check(sift::cli::PositiveUpTo(1e3));
  cmd->add_option("--integrator", a->sim.integrator,
                  "auto (erk without clutch events, bdf with them), bdf (CVODE) or erk (ARKODE "
                  "explicit Runge-Kutta); default auto")
      ->check(sift::cli::IsMember({"auto", "bdf", "erk"}));
  cmd->add_option("--channels", a->sim.channels,
                  "Comma-separated channels to write (default all: time_s, theta_/omega_/accel_ "
                  "per DOF, relative ones like theta_J2-theta_J1, twist_, torque_, slip_, rpm)");
  cmd->add_option("-o,--output", a->path,
                  "Trace: .csv, .npy or .wav (float32, physical units); the manifest goes to "
                  "<trace>.manifest.json")
      ->required();
  cmd->callback([a, cmd, &g, scenario] {
    a->sim.scenario = scenario;
    run(*a, cmd, g);
  });
}

void setup(sift::cli::Command& app, sift::cli::Globals& g) {
  auto* cmd = app.add_subcommand(
      "simulate",
      "Time simulation of the DCT powertrain (CVODE BDF or explicit RK): engine sweep, shift, "
      "shift sequence or steady speed; writes a trace and <trace>.manifest.json");
  cmd->require_subcommand(1);
  add_scenario(cmd, "sweep", "Engine speed ramp in one gear (default 1500 -> 4500 rpm in 30 s)",
               std::make_shared<Args>(), g);
  add_scenario(cmd, "shift", "One dual-clutch shift (default 2 -> 3 at 0.5 s)",
               std::make_shared<Args>(), g);
  add_scenario(cmd, "sequence", "A shift sequence (default 1 -> 6), one shift every interval",
               std::make_shared<Args>(), g);
  add_scenario(cmd, "steady", "Constant engine speed in one gear", std::make_shared<Args>(), g);
}

const sift::cli::Registrar reg{"simulate", 43, &setup};

}  // namespace
