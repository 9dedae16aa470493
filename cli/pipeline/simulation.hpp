// SPDX-License-Identifier: GPL-2.0-or-later
// The powertrain runs of `sift simulate sweep|shift|sequence|steady`, `sift modes` and `sift frf`,
// shared with sift.sim in Python: the scenario's options, the trace as a table of named channels
// and the manifest that describes it; the modes per gear. The commands print or write them; the
// Python package returns them.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/globals.hpp"
#include "pipeline/powertrain_config.hpp"
#include "sift/io/table.hpp"
#include "sift/io/writers.hpp"
#include "sift/sim/modes.hpp"
#include "sift/sim/network.hpp"

namespace sift::cli {

/// The options of `sift simulate SCENARIO` (see its --help), with the program's defaults.
struct SimulationArgs {
  std::string scenario;  ///< sweep | shift | sequence | steady
  PowertrainArgs powertrain;
  AbsorberArgs absorber;
  int gear = 2;                       ///< steady, sweep
  int from = 2;                       ///< shift
  int to = 3;                         ///< shift
  std::string gears = "1,2,3,4,5,6";  ///< sequence
  std::string rpm;                    ///< "RPM" or "FROM:TO"; empty: 1500 (sweep 1500:4500)
  std::optional<double> duration;     ///< s; empty: the scenario's
  double shift_at = 0.5;              ///< s
  std::optional<double> interval;     ///< s between shifts of a sequence
  double fs = 10000.0;                ///< Hz
  std::string excitation;             ///< physical | paper-literal; empty: the configuration's
  std::string road = "balance";       ///< balance | eq14 | none
  std::optional<double> rtol, atol;
  std::string integrator;  ///< auto | bdf | erk; empty: auto (sim::Integrator)
  std::string channels;    ///< comma-separated channels to keep; empty: all
};

/// A simulated trace: the table (time_s first) and the manifest written beside it.
struct Simulation {
  io::Table table;
  nlohmann::json manifest;
  std::size_t rows = 0;
  std::size_t channels = 0;  ///< in the file (a WAV drops time_s)
  std::size_t events = 0;    ///< clutch events
};

/// Runs the scenario. `path` and `ext` (.csv, .npy or .wav) are those of the trace the manifest
/// describes. InputError on a bad option, ComputeError when the solver fails.
[[nodiscard]] Simulation simulate_trace(const SimulationArgs& a, const std::string& path,
                                        const std::string& ext, const io::Provenance& prov,
                                        const Globals& g);

/// One gear of `sift modes`: the linearised network and its modes.
struct GearModes {
  int gear = 0;
  sim::LinearModel model;
  std::vector<sim::Mode> modes;
};
/// What `sift modes` reports: per gear, and as the JSON of --json (without provenance):
/// {variant, config, gears: [{gear, dofs, modes: [{mode, frequency_hz, damping_paper (null when
/// not finite), damping, eigenvalue [re, im], rigid, shape {dof: [re, im]}}]}]}.
struct ModesReport {
  std::string variant;
  std::vector<GearModes> gears;
  nlohmann::json json;
};
/// The modes of `gear` ("1".."6" or "all") at `rpm` (where an rpm-following absorber is tuned).
[[nodiscard]] ModesReport modes_report(const PowertrainArgs& powertrain,
                                       const AbsorberArgs& absorber, const std::string& gear,
                                       double rpm);

/// The options of `sift frf`, with the program's defaults.
struct FrfArgs {
  PowertrainArgs powertrain;
  AbsorberArgs absorber;
  std::string gear = "3";
  std::string input = "J1";                 ///< node where the harmonic torque acts
  std::string output_coordinate = "J2-J1";  ///< NODE or NODE-NODE
  std::string quantity = "angle";           ///< angle | velocity | acceleration
  double fmin = 1.0;                        ///< Hz
  double fmax = 1000.0;                     ///< Hz
  std::size_t points = 1000;
  bool log = false;
  double rpm = 1500.0;  ///< where an rpm-following absorber is tuned
};
/// The response H(f) as `sift frf` writes it: freq_hz, magnitude, phase_deg, real, imag (units
/// rad/(N m), or per s, s^2), for the gear chosen.
struct FrfTable {
  io::Table table;
  int gear = 0;
};
[[nodiscard]] FrfTable frf_table(const FrfArgs& a);

}  // namespace sift::cli
