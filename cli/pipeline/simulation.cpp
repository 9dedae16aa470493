// SPDX-License-Identifier: GPL-2.0-or-later
#include "pipeline/simulation.hpp"

#include <fmt/core.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "pipeline/budget.hpp"
#include "pipeline/errors.hpp"
#include "pipeline/inputs.hpp"
#include "sift/io/limits.hpp"
#include "sift/io/progress.hpp"
#include "sift/io/quote.hpp"
#include "sift/io/writers.hpp"
#include "sift/sim/dual_clutch.hpp"
#include "sift/sim/modes.hpp"
#include "sift/sim/simulate.hpp"

namespace sift::cli {
namespace {

namespace dual_clutch = sim::dual_clutch;
using nlohmann::json;

std::vector<int> parse_gear_list(const std::string& text, const dual_clutch::Parameters& p) {
  std::vector<int> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto comma = std::min(text.find(',', start), text.size());
    const auto g = parse_gears(text.substr(start, comma - start), p, "--gears");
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
io::Table select(sim::Channels ch, const std::string& names) {
  io::Table t;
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

/// JSON number or null (rigid/overdamped modes have no finite paper ratio).
json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace

ModesReport modes_report(const PowertrainArgs& powertrain, const AbsorberArgs& absorber,
                         const std::string& gear, double rpm) {
  dual_clutch::Parameters p = load_powertrain(powertrain.config);
  apply_absorber(absorber, p);
  const sim::InertiaVariant variant = variant_of(powertrain.variant);
  const auto gears = parse_gears(gear, p, "--gear");
  ModesReport r;
  r.variant = sim::to_string(variant);
  r.json = {{"variant", r.variant},
            {"config", powertrain_source(powertrain.config)},
            {"gears", json::array()}};
  for (const int g : gears) {
    const sim::Network net = dual_clutch::gear_network(p, g);
    GearModes gm{g, sim::assemble(net, {.variant = variant, .rpm = rpm}), {}};
    gm.modes = sim::modes(gm.model);
    const sim::LinearModel& lin = gm.model;
    json jg = {{"gear", g}, {"dofs", lin.dofs}, {"modes", json::array()}};
    for (std::size_t k = 0; k < gm.modes.size(); ++k) {
      const sim::Mode& m = gm.modes[k];
      json shape = json::object();
      for (std::size_t d = 0; d < lin.dofs.size(); ++d) {
        const auto v = m.shape(static_cast<Eigen::Index>(d));
        shape[lin.dofs[d]] = {v.real(), v.imag()};
      }
      jg["modes"].push_back({{"mode", k + 1},
                             {"frequency_hz", m.frequency},
                             {"damping_paper", finite_or_null(m.damping_paper)},
                             {"damping", m.damping},
                             {"eigenvalue", {m.eigenvalue.real(), m.eigenvalue.imag()}},
                             {"rigid", m.rigid},
                             {"shape", shape}});
    }
    r.json["gears"].push_back(std::move(jg));
    r.gears.push_back(std::move(gm));
  }
  return r;
}

Simulation simulate_trace(const SimulationArgs& a, const std::string& path, const std::string& ext,
                          const io::Provenance& prov, const Globals& g) {
  Simulation out;
  dual_clutch::Parameters p = load_powertrain(a.powertrain.config);
  if (!a.excitation.empty()) {
    const auto v = parse_name(sim::parse_excitation_phase, a.excitation);
    if (!v) {
      throw InputError(
          fmt::format("--excitation {}: use physical or paper-literal", io::quoted(a.excitation)));
    }
    p.engine.phase = *v;
  }

  const bool sweep = a.scenario == "sweep";
  const RpmRange rpm = parse_rpm(a.rpm.empty() ? (sweep ? "1500:4500" : "1500") : a.rpm, "--rpm");
  if (sweep && !rpm.ramp) throw InputError("--rpm: a sweep needs FROM:TO, e.g. 1500:4500");
  if (a.scenario == "steady" && rpm.ramp) {
    throw InputError("--rpm: steady runs at one speed; use 'simulate sweep' for FROM:TO");
  }
  apply_absorber(a.absorber, p, std::min(rpm.from, rpm.to), std::max(rpm.from, rpm.to));
  if (!(a.fs > 0.0 && std::isfinite(a.fs))) throw InputError("--fs must be > 0");
  if (ext == ".wav" && std::abs(a.fs - std::round(a.fs)) > 1e-9 * a.fs) {
    throw InputError(fmt::format("{}: WAV needs a whole-Hz --fs (got {})", path, a.fs));
  }

  // The scenario: network, shift times, duration.
  std::vector<int> gears;
  std::vector<double> shift_times;
  const double shift_len = dual_clutch::shift_duration(p);
  double duration = 0.0;
  if (a.scenario == "steady" || sweep) {
    gears = parse_gears(std::to_string(a.gear), p, "--gear");
    duration = a.duration.value_or(sweep ? 30.0 : 2.0);
  } else if (a.scenario == "shift") {
    gears = {parse_gears(std::to_string(a.from), p, "--from").front(),
             parse_gears(std::to_string(a.to), p, "--to").front()};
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
  check_table_memory(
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
  opts.variant = variant_of(a.powertrain.variant);
  if (a.rtol) opts.rtol = *a.rtol;
  if (a.atol) opts.atol = *a.atol;
  if (!a.integrator.empty()) {
    const auto v = parse_name(sim::parse_integrator, a.integrator);
    if (!v) {
      throw InputError(
          fmt::format("--integrator {}: use auto, bdf or erk", io::quoted(a.integrator)));
    }
    opts.integrator = *v;
  }
  try {
    opts.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }

  io::Progress bar("simulate " + a.scenario, 1000, io::Progress::wanted(g.quiet));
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
    throw ComputeError(fmt::format("simulate {}: the solver failed after {:.6g} s of {:.6g} s: {}",
                                   a.scenario, r.t.empty() ? 0.0 : r.t.back(), duration,
                                   r.message));
  }
  bar.finish();

  out.table = select(sim::channels(r), a.channels);
  const io::Table& table = out.table;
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
  out.manifest = {{"trace", path},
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
                   {{"integrator", sim::to_string(r.integrator)},
                    {"rtol", opts.rtol},
                    {"atol", opts.atol},
                    {"steps", r.stats.steps},
                    {"rhs_evals", r.stats.rhs_evals},
                    {"jac_evals", r.stats.jac_evals},
                    {"events", r.stats.events}}},
                  {"parameters", powertrain_to_json(p)},
                  {"provenance", io::to_json(prov)}};
  out.rows = r.rows();
  out.events = r.events.size();
  out.channels = file_channels.size();
  return out;
}

FrfTable frf_table(const FrfArgs& a) {
  if (!(a.fmax > a.fmin)) {
    throw InputError(fmt::format("--fmin {} must be below --fmax {}", a.fmin, a.fmax));
  }
  if (a.points < 2) throw InputError(fmt::format("--points {}: at least 2", a.points));
  if (a.quantity != "angle" && a.quantity != "velocity" && a.quantity != "acceleration") {
    throw InputError(
        fmt::format("--quantity '{}': use angle, velocity or acceleration", a.quantity));
  }
  // The frequencies, the response and the five columns written (--points is range-checked).
  io::check_memory(static_cast<double>(a.points) * 8.0 * 8.0, fmt::format("--points {}", a.points),
                   "give fewer --points");
  sim::dual_clutch::Parameters p = load_powertrain(a.powertrain.config);
  apply_absorber(a.absorber, p);
  const auto gears = parse_gears(a.gear, p, "--gear");
  if (gears.size() != 1) throw InputError("--gear: give one gear for frf");
  const sim::InertiaVariant variant = variant_of(a.powertrain.variant);
  const sim::LinearModel lin = sim::assemble(sim::dual_clutch::gear_network(p, gears.front()),
                                             {.variant = variant, .rpm = a.rpm});
  const sim::Coordinate out = parse_coordinate(a.output_coordinate);
  for (const std::string* name : {&a.input, &out.a, &out.b}) {
    if (name->empty()) continue;
    const auto& known = lin.node_names;
    if (std::find(known.begin(), known.end(), *name) == known.end()) {
      throw InputError(fmt::format("node '{}' is not in the gear {} model (nodes: {})", *name,
                                   gears.front(), fmt::join(known, ", ")));
    }
  }
  std::vector<double> f(a.points);
  for (std::size_t k = 0; k < a.points; ++k) {
    const double u = static_cast<double>(k) / static_cast<double>(a.points - 1);
    f[k] = a.log ? a.fmin * std::pow(a.fmax / a.fmin, u) : a.fmin + (a.fmax - a.fmin) * u;
  }
  f.back() = a.fmax;
  const auto q = parse_name(sim::parse_response, a.quantity);
  if (!q) {
    throw InputError(
        fmt::format("--quantity {}: use angle, velocity or acceleration", io::quoted(a.quantity)));
  }
  const auto h = sim::frf(lin, a.input, out, f, *q);
  io::Table t;
  t.names = {"freq_hz", "magnitude", "phase_deg", "real", "imag"};
  t.columns.assign(5, {});
  for (std::size_t k = 0; k < f.size(); ++k) {
    t.columns[0].push_back(f[k]);
    t.columns[1].push_back(std::abs(h[k]));
    t.columns[2].push_back(std::arg(h[k]) * 180.0 / std::numbers::pi);
    t.columns[3].push_back(h[k].real());
    t.columns[4].push_back(h[k].imag());
  }
  return {std::move(t), gears.front()};
}

}  // namespace sift::cli
