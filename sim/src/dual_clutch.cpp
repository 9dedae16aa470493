// SPDX-License-Identifier: GPL-2.0-or-later
#include "sift/sim/dual_clutch.hpp"

#include <cmath>
#include <string>

#include "check.hpp"
#include "check_text.hpp"

namespace sift::sim::dual_clutch {

using detail::format_value;
using detail::require;
using detail::require_text;

void Parameters::validate() const {
  constexpr const char* where = "sim::dual_clutch::Parameters";
  const auto positive = [&](double v, const char* name) {
    require(v > 0.0 && std::isfinite(v), where, name, v, "not in (0, inf)");
  };
  const auto non_negative = [&](double v, const char* name) {
    require(v >= 0.0 && std::isfinite(v), where, name, v, "not in [0, inf)");
  };
  positive(J1, "J1");
  positive(J2, "J2");
  positive(J3A, "J3A");
  positive(J3B, "J3B");
  positive(J4, "J4");
  positive(J5A, "J5A");
  positive(J5B, "J5B");
  positive(J5C, "J5C");
  positive(J6, "J6");
  positive(K1, "K1");
  positive(K2, "K2");
  positive(K3, "K3");
  positive(K4, "K4");
  positive(K5, "K5");
  non_negative(C1, "C1");
  non_negative(C2, "C2");
  require_text(!gears.empty(), "sim::dual_clutch::Parameters: gears is empty");
  for (std::size_t g = 0; g < gears.size(); ++g) {
    const auto& r = gears[g];
    require_text(r.i1 > 0.0 && r.i2 > 0.0 && r.i3 > 0.0 && std::isfinite(r.i1 * r.i2 * r.i3),
                 "sim::dual_clutch::Parameters: gears[" + format_value(g) +
                     "]: i1 = " + format_value(r.i1) + ", i2 = " + format_value(r.i2) +
                     ", i3 = " + format_value(r.i3) + ": i1, i2, i3 must be finite and > 0");
  }
  positive(clutch.friction_coefficient, "clutch.friction_coefficient");
  positive(clutch.area, "clutch.area");
  positive(clutch.mean_radius, "clutch.mean_radius");
  require(clutch.surfaces >= 1, where, "clutch.surfaces", clutch.surfaces, "must be >= 1");
  positive(clutch.hub_inertia, "clutch.hub_inertia");
  positive(clutch.pressure_full, "clutch.pressure_full");
  non_negative(clutch.pressure_fill, "clutch.pressure_fill");
  positive(clutch.torque_phase, "clutch.torque_phase");
  positive(clutch.inertia_phase, "clutch.inertia_phase");
  positive(clutch.apply_ramp, "clutch.apply_ramp");
  road.validate();
  if (!absorber.node.empty()) {
    positive(absorber.inertia, "absorber.inertia");
    non_negative(absorber.damping, "absorber.damping");
    absorber.tuning.validate();
  }
}

const GearRatios& Parameters::gear(int g) const {
  require(g >= 1 && static_cast<std::size_t>(g) <= gears.size(), "sim::dual_clutch", "gear", g,
          "not in [1, " + format_value(gears.size()) + "]");
  return gears[static_cast<std::size_t>(g - 1)];
}

namespace {

void add_absorber(const Parameters& p, Network& net) {
  if (!p.absorber.node.empty()) net.absorbers.push_back(p.absorber);
}

}  // namespace

Network gear_network(const Parameters& p, int gear) {
  p.validate();
  const GearRatios& r = p.gear(gear);
  Network net;
  net.nodes = {{"J1", p.J1},   {"J2", p.J2},   {"J3A", p.J3A}, {"J3B", p.J3B}, {"J4", p.J4},
               {"J5A", p.J5A}, {"J5B", p.J5B}, {"J5C", p.J5C}, {"J6", p.J6}};
  net.meshes = {
      {"J3A", "J3B", r.i1, false}, {"J5A", "J5B", r.i2, true}, {"J5C", "J5B", r.i3, false}};
  net.shafts = {{"K1", "J1", "J2", p.K1, p.C1, 1.0, 1.0},
                {"K2", "J2", "J3A", p.K2, 0.0, 1.0, 1.0},
                {"K3", "J3B", "J5A", p.K3, 0.0, 1.0, 1.0},
                {"K4", "J4", "J5C", p.K4, 0.0, 1.0, 1.0},
                {"K5", "J5B", "J6", p.K5, p.C2, 1.0, 1.0}};
  add_absorber(p, net);
  return net;
}

Drive drive(const Parameters& p, double rpm) {
  Drive d;
  d.engine_node = "J1";
  d.wheel_node = "J6";
  d.torque = p.engine;
  d.road = p.road;
  d.road_mode = RoadLoadMode::balance;
  d.speed.mode = SpeedMode::constant;
  d.speed.rpm = rpm;
  return d;
}

Scenario sweep(const Parameters& p, int gear, double rpm_from, double rpm_to, double duration,
               double output_rate) {
  Scenario s{gear_network(p, gear), drive(p, rpm_from), {}};
  s.drive.speed = {.mode = SpeedMode::ramp,
                   .rpm = rpm_from,
                   .rpm_end = rpm_to,
                   .ramp_start = 0.0,
                   .ramp_end = duration};
  s.options.t_start = 0.0;
  s.options.t_end = duration;
  s.options.output_rate = output_rate;
  return s;
}

double shift_duration(const Parameters& p) noexcept {
  return p.clutch.torque_phase + p.clutch.inertia_phase + p.clutch.apply_ramp;
}

Network shift_network(const Parameters& p, int from, int to, std::optional<double> shift_time) {
  p.validate();
  require_text((from % 2) != (to % 2), "sim::dual_clutch::shift_network: gears " +
                                           format_value(from) + " and " + format_value(to) +
                                           " are on the same clutch");
  const int odd = (from % 2 == 1) ? from : to;
  const int even = (from % 2 == 1) ? to : from;
  const GearRatios& base = p.gear(1);
  // Lay shaft a (node J3B, pinion J5A) carries the gears whose i2 is gear 1's; lay shaft b
  // (node J4, pinion J5C) the others.
  const auto lay = [&](int g) { return p.gear(g).i2 == base.i2 ? "J3B" : "J4"; };
  Network net;
  const double h = p.clutch.hub_inertia;
  net.nodes = {{"J1", p.J1},       {"J2", p.J2},        {"H_odd", h},   {"H_even", h},
               {"J3A_odd", p.J3A}, {"J3A_even", p.J3A}, {"J3B", p.J3B}, {"J4", p.J4},
               {"J5A", p.J5A},     {"J5B", p.J5B},      {"J5C", p.J5C}, {"J6", p.J6}};
  net.meshes = {{"J3A_odd", lay(odd), p.gear(odd).i1, false},
                {"J3A_even", lay(even), p.gear(even).i1, false},
                {"J5A", "J5B", base.i2, true},
                {"J5C", "J5B", base.i3, false}};
  net.shafts = {{"K1", "J1", "J2", p.K1, p.C1, 1.0, 1.0},
                {"K2_odd", "H_odd", "J3A_odd", p.K2, 0.0, 1.0, 1.0},
                {"K2_even", "H_even", "J3A_even", p.K2, 0.0, 1.0, 1.0},
                {"K3", "J3B", "J5A", p.K3, 0.0, 1.0, 1.0},
                {"K4", "J4", "J5C", p.K4, 0.0, 1.0, 1.0},
                {"K5", "J5B", "J6", p.K5, p.C2, 1.0, 1.0}};
  const auto& cd = p.clutch;
  const auto clutch = [&](const char* name, const char* hub, bool off_going) {
    Clutch c;
    c.name = name;
    c.from = "J2";
    c.to = hub;
    c.friction_coefficient = cd.friction_coefficient;
    c.area = cd.area;
    c.mean_radius = cd.mean_radius;
    c.surfaces = cd.surfaces;
    c.initially_locked = off_going;
    if (!shift_time) {
      c.pressure.points = {{0.0, off_going ? cd.pressure_full : 0.0}};
    } else if (off_going) {
      const double ts = *shift_time;
      c.pressure.points = {{ts, cd.pressure_full}, {ts + cd.torque_phase, 0.0}};
    } else {
      const double ts = *shift_time;
      const double t1 = ts + cd.torque_phase;
      const double t2 = t1 + cd.inertia_phase;
      c.pressure.points = {{ts, 0.0},
                           {t1, cd.pressure_fill},
                           {t2, cd.pressure_fill},
                           {t2 + cd.apply_ramp, cd.pressure_full}};
    }
    return c;
  };
  net.clutches = {clutch("clutch_odd", "H_odd", from == odd),
                  clutch("clutch_even", "H_even", from == even)};
  add_absorber(p, net);
  return net;
}

SimResult simulate_sequence(const Parameters& p, const std::vector<int>& gears,
                            const std::vector<double>& shift_times, const Drive& drive,
                            const SolverOptions& opts) {
  constexpr const char* where = "sim::dual_clutch::simulate_sequence";
  require(gears.size() >= 2, where, "gears.size()", gears.size(), "needs at least two entries");
  require(shift_times.size() == gears.size() - 1, where, "shift_times.size()", shift_times.size(),
          "needs one entry per shift (" + format_value(gears.size() - 1) + ")");
  const double dur = shift_duration(p);
  for (std::size_t k = 0; k < shift_times.size(); ++k) {
    const double prev = k == 0 ? opts.t_start : shift_times[k - 1] + dur;
    require(shift_times[k] > prev, where, "shift_times[" + format_value(k) + "]", shift_times[k],
            "must come after " + format_value(prev));
  }
  require(opts.t_end > shift_times.back() + dur, where, "t_end", opts.t_end,
          "must come after the last shift has ended at " + format_value(shift_times.back() + dur));
  SimResult all;
  State state;
  double t = opts.t_start;
  for (std::size_t k = 0; k + 1 < gears.size(); ++k) {
    const Network net = shift_network(p, gears[k], gears[k + 1], shift_times[k]);
    double end = opts.t_end;
    if (k + 2 < gears.size()) {
      const double mid = 0.5 * (shift_times[k] + dur + shift_times[k + 1]);
      end = opts.t_start + std::round((mid - opts.t_start) * opts.output_rate) / opts.output_rate;
    }
    SolverOptions o = opts;
    o.t_start = t;
    o.t_end = end;
    if (opts.progress) {
      const double a = (t - opts.t_start) / (opts.t_end - opts.t_start);
      const double b = (end - opts.t_start) / (opts.t_end - opts.t_start);
      o.progress = [&opts, a, b](double f) { opts.progress(a + (b - a) * f); };
    }
    if (k > 0) {
      // Pre-selection: the idle side (the clutch of gears[k+1]) meshes the new gear; its hub
      // takes the speed and angle of zero twist of its input shaft.
      const LinearModel lin = assemble(net, {.variant = opts.variant});
      const bool idle_odd = gears[k + 1] % 2 == 1;
      const NodeRef hub = lin.ref(idle_odd ? "H_odd" : "H_even");
      const NodeRef gear = lin.ref(idle_odd ? "J3A_odd" : "J3A_even");
      const auto hd = static_cast<Eigen::Index>(hub.dof);
      const auto gd = static_cast<Eigen::Index>(gear.dof);
      state.theta(hd) = gear.factor * state.theta(gd) / hub.factor;
      state.omega(hd) = gear.factor * state.omega(gd) / hub.factor;
    }
    SimResult part = simulate(net, drive, o, state);
    if (k == 0) {
      all = std::move(part);
    } else {
      append(all, part);
    }
    if (!all.ok()) break;
    state = all.final_state;
    t = end;
  }
  return all;
}

}  // namespace sift::sim::dual_clutch
