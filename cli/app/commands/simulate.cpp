// SPDX-License-Identifier: GPL-2.0-or-later
// `sift simulate sweep|shift|sequence|steady`: a CVODE time simulation of the DCT powertrain,
// written as a trace (CSV, NPY or float32 WAV in physical units) plus a JSON manifest beside it
// (`<trace>.manifest.json`): the parameters, the channel names and units, the sample rate, the
// rpm track and the clutch events.
#include "sift/sim/simulate.hpp"

#include <fmt/core.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include "app/command.hpp"
#include "app/option_groups.hpp"
#include "pipeline/budget.hpp"
#include "pipeline/errors.hpp"
#include "pipeline/figures.hpp"
#include "pipeline/inputs.hpp"
#include "pipeline/powertrain_config.hpp"
#include "sift/io/paths.hpp"
#include "sift/io/progress.hpp"
#include "sift/io/writers.hpp"
#include "sift/sim/dual_clutch.hpp"

namespace {

namespace sim = sift::sim;
namespace dual_clutch = sift::sim::dual_clutch;
using nlohmann::json;
using sift::cli::InputError;

struct Args {
  std::string scenario;
  sift::cli::PowertrainArgs powertrain;
  sift::cli::AbsorberArgs absorber;
  int gear = 2;
  int from = 2;
  int to = 3;
  std::string gears = "1,2,3,4,5,6";
  std::string rpm;
  std::optional<double> duration;
  double shift_at = 0.5;
  std::optional<double> interval;
  double fs = 10000.0;
  std::string excitation;
  std::string road = "balance";
  std::optional<double> rtol, atol;
  std::string channels;
  std::string path;
  sift::cli::PlotArgs plot;
};

std::vector<int> parse_gear_list(const std::string& text, const dual_clutch::Parameters& p) {
  std::vector<int> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto comma = std::min(text.find(',', start), text.size());
    const auto g = sift::cli::parse_gears(text.substr(start, comma - start), p, "--gears");
    if (g.size() != 1) throw InputError("--gears: list gears like 1,2,3 ('all' is not allowed)");
    out.push_back(g.front());
    start = comma + 1;
  }
  if (out.size() < 2) throw InputError("--gears: a sequence needs at least two gears");
  for (std::size_t k = 1; k < out.size(); ++k) {
    if (out[k] % 2 == out[k - 1] % 2) {
      throw InputError(fmt::format(
          "--gears: {} -> {} would shift on one clutch; consecutive gears must alternate odd "
          "and even (odd gears are on clutch 1, even ones on clutch 2)",
          out[k - 1], out[k]));
    }
  }
  return out;
}

const char* unit_of(const std::string& channel) {
  if (channel == "time_s") return "s";
  if (channel == "rpm") return "rpm";
  if (channel.rfind("theta_", 0) == 0 || channel.rfind("twist_", 0) == 0) return "rad";
  if (channel.rfind("omega_", 0) == 0 || channel.rfind("slip_", 0) == 0) return "rad/s";
  if (channel.rfind("accel_", 0) == 0) return "rad/s^2";
  if (channel.rfind("torque_", 0) == 0) return "N m";
  return "";
}

/// Keeps the named columns (plus time_s); all when `names` is empty.
sift::io::Table select(sim::Channels ch, const std::string& names) {
  sift::io::Table t;
  if (names.empty()) {
    t.names = std::move(ch.names);
    t.columns = std::move(ch.columns);
    return t;
  }
  t.names.push_back(ch.names.front());
  t.columns.push_back(std::move(ch.columns.front()));
  std::size_t start = 0;
  while (start <= names.size()) {
    const auto comma = std::min(names.find(',', start), names.size());
    const std::string name = names.substr(start, comma - start);
    const auto it = std::find(ch.names.begin(), ch.names.end(), name);
    if (it == ch.names.end()) {
      throw InputError(fmt::format("--channels: no channel '{}' (channels: {})", name,
                                   fmt::join(ch.names, ", ")));
    }
    if (name != "time_s") {
      t.names.push_back(name);
      t.columns.push_back(ch.columns[static_cast<std::size_t>(it - ch.names.begin())]);
    }
    start = comma + 1;
  }
  return t;
}

void run(const Args& a, const sift::cli::Command* cmd, const sift::cli::Globals& g) {
  sift::io::check_writable(a.path);
  const std::string ext = sift::io::extension_of(a.path);
  if (ext != ".csv" && ext != ".npy" && ext != ".wav") {
    throw InputError(fmt::format("{}: write the trace as .csv, .npy or .wav", a.path));
  }
  const std::string manifest_path = a.path + ".manifest.json";
  sift::io::check_writable(manifest_path);
  sift::cli::check_plot_outputs(a.plot);
  dual_clutch::Parameters p = sift::cli::load_powertrain(a.powertrain.config);
  if (a.excitation == "physical") p.engine.phase = sim::ExcitationPhase::physical;
  if (a.excitation == "paper-literal") p.engine.phase = sim::ExcitationPhase::paper_literal;

  const bool sweep = a.scenario == "sweep";
  const sift::cli::RpmRange rpm =
      sift::cli::parse_rpm(a.rpm.empty() ? (sweep ? "1500:4500" : "1500") : a.rpm, "--rpm");
  if (sweep && !rpm.ramp) throw InputError("--rpm: a sweep needs FROM:TO, e.g. 1500:4500");
  if (a.scenario == "steady" && rpm.ramp) {
    throw InputError("--rpm: steady runs at one speed; use 'simulate sweep' for FROM:TO");
  }
  sift::cli::apply_absorber(a.absorber, p, std::min(rpm.from, rpm.to), std::max(rpm.from, rpm.to));
  if (!(a.fs > 0.0 && std::isfinite(a.fs))) throw InputError("--fs must be > 0");
  if (ext == ".wav" && std::abs(a.fs - std::round(a.fs)) > 1e-9 * a.fs) {
    throw InputError(fmt::format("{}: WAV needs a whole-Hz --fs (got {})", a.path, a.fs));
  }

  // The scenario: network, shift times, duration.
  std::vector<int> gears;
  std::vector<double> shift_times;
  const double shift_len = dual_clutch::shift_duration(p);
  double duration = 0.0;
  if (a.scenario == "steady" || sweep) {
    gears = sift::cli::parse_gears(std::to_string(a.gear), p, "--gear");
    duration = a.duration.value_or(sweep ? 30.0 : 2.0);
  } else if (a.scenario == "shift") {
    gears = {sift::cli::parse_gears(std::to_string(a.from), p, "--from").front(),
             sift::cli::parse_gears(std::to_string(a.to), p, "--to").front()};
    if (a.from % 2 == a.to % 2) {
      throw InputError(fmt::format(
          "--from {} --to {}: both gears are on one clutch; a DCT shift goes odd <-> even", a.from,
          a.to));
    }
    shift_times = {a.shift_at};
    duration = a.duration.value_or(a.shift_at + shift_len + 1.0);
  } else {
    gears = parse_gear_list(a.gears, p);
    const double every = a.interval.value_or(shift_len + 1.0);
    if (every <= shift_len) {
      throw InputError(fmt::format("--interval {} s: a shift takes {} s", every, shift_len));
    }
    for (std::size_t k = 0; k + 1 < gears.size(); ++k) {
      shift_times.push_back(a.shift_at + static_cast<double>(k) * every);
    }
    duration = a.duration.value_or(shift_times.back() + shift_len + 1.0);
  }
  if (!(duration > 0.0 && std::isfinite(duration))) throw InputError("--duration must be > 0");
  if (!shift_times.empty() && (a.shift_at <= 0.0 || shift_times.back() + shift_len >= duration)) {
    throw InputError(
        fmt::format("--duration {} s ends before the last shift ({} s from {} s) is over", duration,
                    shift_len, shift_times.back()));
  }
  // The solver's output, the channels derived from it and the table written: up to 64 columns
  // (the traces have 40 to 57) of duration x fs rows, three times.
  const double rows = std::floor(duration * a.fs) + 1.0;
  sift::cli::check_table_memory(
      rows, 64.0, 3.0,
      fmt::format("--duration {:g} s at --fs {:g} Hz ({:g} rows)", duration, a.fs, rows),
      "give a shorter --duration or a lower --fs");

  sim::Drive drive = dual_clutch::drive(p, rpm.from);
  if (rpm.ramp) {
    drive.speed = {.mode = sim::SpeedMode::ramp,
                   .rpm = rpm.from,
                   .rpm_end = rpm.to,
                   .ramp_start = 0.0,
                   .ramp_end = duration};
  }
  if (a.road == "eq14") drive.road_mode = sim::RoadLoadMode::eq14;
  if (a.road == "none") drive.road_mode = sim::RoadLoadMode::none;
  sim::SolverOptions opts;
  opts.t_end = duration;
  opts.output_rate = a.fs;
  opts.variant = sift::cli::variant_of(a.powertrain.variant);
  if (a.rtol) opts.rtol = *a.rtol;
  if (a.atol) opts.atol = *a.atol;
  try {
    opts.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }

  sift::io::Progress bar("simulate " + a.scenario, 1000, sift::io::Progress::wanted(g.quiet));
  opts.progress = [&bar](double f) { bar.update(static_cast<std::size_t>(f * 1000.0)); };
  sim::SimResult r;
  if (gears.size() == 1) {
    r = sim::simulate(dual_clutch::gear_network(p, gears.front()), drive, opts);
  } else if (gears.size() == 2) {
    r = sim::simulate(dual_clutch::shift_network(p, gears[0], gears[1], shift_times.front()), drive,
                      opts);
  } else {
    r = dual_clutch::simulate_sequence(p, gears, shift_times, drive, opts);
  }
  if (!r.ok()) {
    throw sift::cli::ComputeError(
        fmt::format("simulate {}: the solver failed after {:.6g} s of {:.6g} s: {}", a.scenario,
                    r.t.empty() ? 0.0 : r.t.back(), duration, r.message));
  }
  bar.finish();

  const sift::io::Table table = select(sim::channels(r), a.channels);
  const sift::io::Provenance prov = sift::cli::provenance(cmd, g);
  std::vector<std::string> file_channels;
  json units = json::object();
  for (const auto& n : table.names) {
    if (ext == ".wav" && n == "time_s") continue;  // WAV drops the time axis
    file_channels.push_back(n);
    units[n] = unit_of(n);
  }
  json events = json::array();
  for (const auto& e : r.events) {
    events.push_back({{"time_s", e.time}, {"clutch", e.clutch}, {"locked", e.locked}});
  }
  json shifts = json::array();
  for (std::size_t k = 0; k < shift_times.size(); ++k) {
    shifts.push_back({{"start_s", shift_times[k]},
                      {"end_s", shift_times[k] + shift_len},
                      {"from", gears[k]},
                      {"to", gears[k + 1]}});
  }
  json rpm_track = rpm.ramp ? json{{"mode", "ramp"},
                                   {"rpm_start", rpm.from},
                                   {"rpm_end", rpm.to},
                                   {"t_start_s", 0.0},
                                   {"t_end_s", duration}}
                            : json{{"mode", "constant"}, {"rpm", rpm.from}};
  rpm_track["column"] =
      std::find(table.names.begin(), table.names.end(), "rpm") != table.names.end() ? json("rpm")
                                                                                    : json(nullptr);
  const json manifest = {
      {"trace", a.path},
      {"format", ext.substr(1)},
      {"encoding", ext == ".wav"   ? "float32, physical units (not scaled to [-1, 1])"
                   : ext == ".npy" ? "float64"
                                   : "text, 17 significant digits"},
      {"scenario", a.scenario},
      {"sample_rate", a.fs},
      {"t_start_s", r.t.front()},
      {"duration_s", r.t.back() - r.t.front()},
      {"rows", r.rows()},
      {"time_column", ext == ".wav" ? json(nullptr) : json("time_s")},
      {"channels", file_channels},
      {"units", units},
      {"rpm_track", rpm_track},
      {"gears", gears},
      {"shifts", shifts},
      {"clutch_events", events},
      {"variant", sim::to_string(opts.variant)},
      {"excitation",
       p.engine.phase == sim::ExcitationPhase::physical ? "physical" : "paper-literal"},
      {"road_load", a.road},
      {"solver",
       {{"rtol", opts.rtol},
        {"atol", opts.atol},
        {"steps", r.stats.steps},
        {"rhs_evals", r.stats.rhs_evals},
        {"jac_evals", r.stats.jac_evals},
        {"events", r.stats.events}}},
      {"parameters", sift::cli::powertrain_to_json(p)},
      {"provenance", sift::io::to_json(prov)}};
  sift::io::write_table(a.path, table, prov, a.fs);
  sift::io::write_json(manifest_path, manifest);
  if (a.plot.wanted()) {
    sift::cli::write_plot(
        sift::cli::trace_stack(
            table, a.plot.title.empty() ? "sift simulate " + a.scenario : a.plot.title, 8),
        a.plot);
  }
  if (!g.quiet) {
    fmt::print(stderr, "sift: {} rows x {} channels -> {} (+ {}); {} clutch events\n", r.rows(),
               file_channels.size(), a.path, manifest_path, r.events.size());
  }
}

void add_scenario(sift::cli::Command* parent, const char* name, const char* help,
                  const std::shared_ptr<Args>& a, sift::cli::Globals& g) {
  auto* cmd = parent->add_subcommand(name, help);
  sift::cli::add_powertrain_options(cmd, a->powertrain);
  a->plot.height = 800;
  sift::cli::add_plot_options(cmd, a->plot);
  const std::string scenario = name;
  if (scenario == "steady" || scenario == "sweep") {
    cmd->add_option("--gear", a->gear, "Gear 1..6")->check(sift::cli::Range(1, 99));
  }
  if (scenario == "shift") {
    cmd->add_option("--from", a->from, "Off-going gear")->check(sift::cli::Range(1, 99));
    cmd->add_option("--to", a->to, "On-coming gear (the other clutch: odd <-> even)")
        ->check(sift::cli::Range(1, 99));
  }
  if (scenario == "sequence") {
    cmd->add_option("--gears", a->gears, "Gears in order, alternating odd and even");
    cmd->add_option("--interval", a->interval,
                    "Seconds from one shift's start to the next (default: shift length + 1 s)")
        ->check(sift::cli::PositiveUpTo(1e6));
  }
  if (scenario == "shift" || scenario == "sequence") {
    cmd->add_option("--shift-at", a->shift_at, "Start of the (first) shift's torque phase, s")
        ->check(sift::cli::PositiveUpTo(1e6));
  }
  cmd->add_option("--rpm", a->rpm,
                  scenario == "sweep"
                      ? "Engine speed ramp FROM:TO in rpm over the run (default 1500:4500)"
                      : "Engine speed in rpm (default 1500), or FROM:TO for a ramp over the run");
  cmd->add_option("--duration", a->duration,
                  scenario == "sweep"    ? "Simulated seconds (default 30)"
                  : scenario == "steady" ? "Simulated seconds (default 2)"
                                         : "Simulated seconds (default: last shift end + 1 s)")
      ->check(sift::cli::PositiveUpTo(1e6));
  cmd->add_option("--fs", a->fs, "Output sample rate in Hz (dense output, exact grid)")
      ->check(sift::cli::PositiveUpTo(1e7));
  sift::cli::add_absorber_options(cmd, a->absorber);
  cmd->add_option("--excitation", a->excitation,
                  "Harmonic phase: physical (order x integrated engine angle) or paper-literal "
                  "(sin(n w(t) t) as Eq. 13 is printed); default: the configuration's")
      ->check(sift::cli::IsMember({"physical", "paper-literal"}));
  cmd->add_option("--road", a->road,
                  "Road load: balance (holds the mean engine torque, as the paper), eq14 "
                  "(Eq. 14 with the wheel speed) or none")
      ->check(sift::cli::IsMember({"balance", "eq14", "none"}));
  cmd->add_option("--rtol", a->rtol, "CVODE relative tolerance (default: the library's)")
      ->check(sift::cli::PositiveUpTo(0.5));
  cmd->add_option("--atol", a->atol, "CVODE absolute tolerance (default: the library's)")
      ->check(sift::cli::PositiveUpTo(1e3));
  cmd->add_option("--channels", a->channels,
                  "Comma-separated channels to write (default all: time_s, theta_/omega_/accel_ "
                  "per DOF, relative ones like theta_J2-theta_J1, twist_, torque_, slip_, rpm)");
  cmd->add_option("-o,--output", a->path,
                  "Trace: .csv, .npy or .wav (float32, physical units); the manifest goes to "
                  "<trace>.manifest.json")
      ->required();
  cmd->callback([a, cmd, &g, scenario] {
    a->scenario = scenario;
    run(*a, cmd, g);
  });
}

void setup(sift::cli::Command& app, sift::cli::Globals& g) {
  auto* cmd = app.add_subcommand(
      "simulate",
      "Time simulation of the DCT powertrain (CVODE BDF): engine sweep, single shift, shift "
      "sequence or steady speed; writes a trace and <trace>.manifest.json");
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
