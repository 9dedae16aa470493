// SPDX-License-Identifier: GPL-2.0-or-later
// Study stage `excitation`: Fig. 9 (the engine torque of Eq. 13 as a percentage of its mean at
// 100 rad/s) and Fig. 10 (the two clutch pressures through the 1 -> 6 shift sequence, from the
// same pressure schedules the simulator integrates).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sift/sim/dual_clutch.hpp"
#include "study/analysis.hpp"
#include "study/study.hpp"

namespace sift::cli::study {

namespace {

/// Fig. 9's curve: Eq. 13 over two engine revolutions (four firing periods of the inline four).
struct TorqueCurve {
  io::Table table;
  double min_pct = 1e300, max_pct = -1e300;
};

TorqueCurve engine_torque_curve(const sim::EngineTorque& e, double omega) {
  TorqueCurve out;
  io::Table& t = out.table;
  t = {.names = {"time_s", "torque_pct_of_mean"}, .columns = {{}, {}}};
  const double t_end = 4.0 * std::numbers::pi / omega;
  for (int i = 0; i <= 2000; ++i) {
    const double ti = t_end * i / 2000.0;
    // Eq. 13 with the physical phase (the engine angle ω t at constant speed).
    double te = e.mean;
    for (const auto& h : e.harmonics) te += h.amplitude * e.mean * std::sin(h.order * omega * ti);
    const double pct = 100.0 * te / e.mean;
    t.columns[0].push_back(ti);
    t.columns[1].push_back(pct);
    out.min_pct = std::min(out.min_pct, pct);
    out.max_pct = std::max(out.max_pct, pct);
  }
  return out;
}

plot::Figure torque_figure(const io::Table& t, double mean) {
  plot::Panel p9{.x = {.label = "time (s)"}, .y = {.label = "engine torque (% of mean)"}};
  p9.lines.push_back({.x = t.columns[0], .y = t.columns[1], .width = 2.0});
  p9.legend = false;
  return {.title = fmt::format("Fig. 9: engine torque, T_E0 = {:g} N m, 100 rad/s", mean),
          .panels = {std::move(p9)}};
}

void report_torque(Context& c, const sim::EngineTorque& e, const TorqueCurve& curve) {
  std::string harmonics;
  for (const auto& h : e.harmonics)
    harmonics += fmt::format("{}order {:g} at {:g}·T_E0", harmonics.empty() ? "" : ", ", h.order,
                             h.amplitude);
  c.report().paragraph(fmt::format(
      "Eq. 13 with T_E0 = {:g} N·m and {} at 100 rad/s: the torque swings between {:.0f} % and "
      "{:.0f} % of its mean, once per firing (two firings per revolution of an inline four). "
      "Sift's phase is the order times the integrated engine angle; at constant speed that is "
      "the printed sin(n·θ̇·t).",
      e.mean, harmonics, curve.min_pct, curve.max_pct));
  c.report().figure("fig09_engine_torque.png", "Fig. 9: engine torque in % of the mean");
  c.results()["torque_min_pct"] = curve.min_pct;
  c.results()["torque_max_pct"] = curve.max_pct;
}

/// Fig. 10's curves: the pressures of the shift networks, each over its own part of the
/// sequence.
io::Table clutch_pressures(const sim::dual_clutch::Parameters& p, const ShiftPlan& plan) {
  std::vector<sim::Network> nets;
  for (std::size_t k = 0; k + 1 < plan.gears.size(); ++k)
    nets.push_back(
        sim::dual_clutch::shift_network(p, plan.gears[k], plan.gears[k + 1], plan.times[k]));
  io::Table pr{.names = {"time_s", "clutch1_odd_bar", "clutch2_even_bar", "gear"},
               .columns = {{}, {}, {}, {}}};
  const std::size_t n = 4000;
  for (std::size_t i = 0; i <= n; ++i) {
    const double ti = plan.duration * static_cast<double>(i) / static_cast<double>(n);
    std::size_t k = 0;
    while (k + 1 < plan.times.size() && ti >= plan.times[k + 1]) ++k;
    double odd = 0.0, even = 0.0;
    for (const auto& cl : nets[k].clutches) {
      (cl.name == "clutch_odd" ? odd : even) = cl.pressure.at(ti) / 1e5;
    }
    pr.columns[0].push_back(ti);
    pr.columns[1].push_back(odd);
    pr.columns[2].push_back(even);
    pr.columns[3].push_back(ti < plan.times[k] ? plan.gears[k] : plan.gears[k + 1]);
  }
  return pr;
}

plot::Figure pressure_figure(const io::Table& pr) {
  plot::Panel p10{.x = {.label = "time (s)"}, .y = {.label = "clutch pressure (bar)"}};
  p10.lines.push_back(
      {.x = pr.columns[0], .y = pr.columns[1], .width = 2.0, .label = "clutch 1 (gears 1, 3, 5)"});
  p10.lines.push_back({.x = pr.columns[0],
                       .y = pr.columns[2],
                       .width = 2.0,
                       .dashed = true,
                       .label = "clutch 2 (gears 2, 4, 6)"});
  return {.title = "Fig. 10: clutch pressures through the 1 -> 6 sequence",
          .panels = {std::move(p10)}};
}

void report_pressures(Context& c, const sim::dual_clutch::ClutchData& cd, const ShiftPlan& plan) {
  c.report().paragraph(fmt::format(
      "Each shift is a torque phase of {:g} s (the off-going pressure falls from {:g} bar to 0 "
      "while the on-coming one rises to {:g} bar), an inertia phase of {:g} s at that level, and "
      "an apply ramp of {:g} s to {:g} bar; shifts start at {} s. The paper gives Fig. 10 as a "
      "picture without numbers, so these levels are Sift's (samples/dct_powertrain.json): the "
      "engaged capacity μ·P·A·r·n is {:.0f} N·m against the 100 N·m mean engine torque.",
      cd.torque_phase, cd.pressure_full / 1e5, cd.pressure_fill / 1e5, cd.inertia_phase,
      cd.apply_ramp, cd.pressure_full / 1e5, fmt::join(plan.times, ", "),
      cd.friction_coefficient * cd.pressure_full * cd.area * cd.mean_radius * cd.surfaces));
  c.report().figure("fig10_clutch_pressures.png", "Fig. 10: clutch pressures");
  c.results()["shift_times_s"] = plan.times;
}

}  // namespace

void excitation_stage(Context& c) {
  const sim::dual_clutch::Parameters& p = c.params();
  const ShiftPlan plan = paper_sequence(c);
  const double omega = plan.rpm * std::numbers::pi / 30.0;

  const TorqueCurve torque = engine_torque_curve(p.engine, omega);
  c.csv("fig09_engine_torque.csv", torque.table, {{"rpm", fmt::format("{:.2f}", plan.rpm)}});
  c.png("fig09_engine_torque.png", torque_figure(torque.table, p.engine.mean), 1000, 450);
  report_torque(c, p.engine, torque);
  c.progress(0.5);

  const io::Table pressures = clutch_pressures(p, plan);
  c.csv("fig10_clutch_pressures.csv", pressures);
  c.png("fig10_clutch_pressures.png", pressure_figure(pressures), 1200, 450);
  report_pressures(c, p.clutch, plan);
  c.progress(1.0);
}

}  // namespace sift::cli::study
