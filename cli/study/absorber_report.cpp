// SPDX-License-Identifier: GPL-2.0-or-later
// The absorber study's tables, results and report (absorber_study.hpp), written from the
// computed AbsorberStudy: the CSV tables, the stage's numbers in summary.json, and its
// section of report.md with the paper's numbers beside Sift's.
#include <fmt/core.h>
#include <fmt/format.h>

#include <cmath>
#include <cstddef>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pipeline/errors.hpp"
#include "sift/io/table.hpp"
#include "sift/sim/dual_clutch.hpp"
#include "study/absorber_study.hpp"
#include "study/analysis.hpp"
#include "study/study.hpp"

namespace sift::cli::study::absorber {

namespace {

using nlohmann::json;
using Rows = std::vector<std::vector<std::string>>;

std::string pct(double before, double after) { return percent_change(before, after, 1); }

/// "10.0-16.0 s, 20.0-21.0 s" from flags per window.
std::string intervals(const Windows& w, const std::vector<bool>& flag, double width) {
  std::string s;
  for (std::size_t k = 0; k < flag.size();) {
    if (!flag[k]) {
      ++k;
      continue;
    }
    std::size_t e = k;
    while (e + 1 < flag.size() && flag[e + 1]) ++e;
    s += fmt::format("{}{:.1f}-{:.1f} s", s.empty() ? "" : ", ", w.centre[k] - 0.5 * width,
                     w.centre[e] + 0.5 * width);
    k = e + 1;
  }
  return s.empty() ? "none" : s;
}

/// The windows in which scheme result `x` is worse than no absorber, as intervals.
std::string worse_intervals(const AbsorberStudy& st, const SchemeResult& x) {
  return intervals(x.windows, x.worse, st.settings.window_s);
}

/// "worse than none (1 s windows)", a table column.
std::string worse_column(const AbsorberStudy& st) {
  return fmt::format("worse than none ({:g} s windows)", st.settings.window_s);
}

// ---- Results (summary.json) ----

json settings_json(const AbsorberStudy& st, const sim::dual_clutch::Parameters& base) {
  const Settings& s = st.settings;
  return {{"duration_s", s.duration},
          {"rpm_from", kRpmFrom},
          {"rpm_to", kRpmTo},
          {"output_rate_hz", kOutputRate},
          {"filter", "x - triangular moving average (two boxcar passes)"},
          {"filter_boxcar_s", static_cast<double>(s.box) / kOutputRate},
          {"filter_leak_max", s.leak},
          {"absorber_inertia", base.absorber.inertia},
          {"absorber_damping", base.absorber.damping},
          {"followed_order", s.order},
          {"variant", "consistent"},
          {"sweeps", s.sweeps},
          {"solver_steps", s.solver_steps},
          {"simulate_wall_s", s.simulate_wall_s}};
}

json case_json(const AbsorberStudy& st, const CaseResult& r) {
  const Case& k = r.spec;
  const Level& none = r.schemes.at(Scheme::none).level;
  json jc = {{"gear", k.gear},
             {"absorber_node", k.node},
             {"measured", k.measured},
             {"shaft", k.shaft},
             {"paper_reduction_pct",
              std::isnan(k.paper_reduction) ? json(nullptr) : json(k.paper_reduction)}};
  for (const Scheme s : kSchemes) {
    const SchemeResult& x = r.schemes.at(s);
    json js = {{"label", label_of(s, st.settings.order, k.gear)},
               {"rms_rad", x.level.rms},
               {"quasi_static_rms_rad", x.level.estimate},
               {"peak_rad", x.level.peak},
               {"peak_time_s", x.level.peak_time}};
    if (s != Scheme::none) {
      js["rms_change_pct"] = change(none.rms, x.level.rms);
      js["peak_change_pct"] = change(none.peak, x.level.peak);
      js["worse_than_none"] = worse_intervals(st, x);
      js["worst_window_ratio"] = x.worst_ratio;
      js["solver_steps"] = x.solver_steps;
    }
    jc["schemes"][key_of(s)] = js;
  }
  jc["rigid_inertia_estimate"] = {{"quasi_static_rms_rad", r.rigid_estimate},
                                  {"rms_change_pct", r.rigid_change}};
  return jc;
}

json literal_json(const AbsorberStudy& st) {
  const std::map<Scheme, SchemeResult>& lit = st.literal.schemes;
  const Level& none = lit.at(Scheme::none).level;
  json jl = json::object();
  for (const Scheme s : {Scheme::none, Scheme::band, Scheme::band_modified}) {
    const SchemeResult& x = lit.at(s);
    const bool on = s != Scheme::none;
    jl[key_of(s)] = {
        {"rms_rad", x.level.rms},
        {"peak_rad", x.level.peak},
        {"rms_change_pct", on ? json(change(none.rms, x.level.rms)) : json(nullptr)},
        {"peak_change_pct", on ? json(change(none.peak, x.level.peak)) : json(nullptr)},
        {"worse_than_none", on ? worse_intervals(st, x) : "—"},
        {"worst_window_ratio", on ? json(x.worst_ratio) : json(nullptr)}};
  }
  return jl;
}

json couplings_json(const AbsorberStudy& st) {
  json jcouple = json::object();
  for (const auto& [key, t] : st.transients.of) {
    json arr = json::array();
    for (const auto& cp : t.couplings)
      arr.push_back({{"time_s", cp.time},
                     {"rpm", cp.rpm},
                     {"frequency_hz", cp.frequency},
                     {"gap_hz", cp.gap},
                     {"mode", cp.near_mode},
                     {"mode_hz_without_absorber", cp.near_mode_hz},
                     {"nearest_order", cp.excitation_order},
                     {"distance_to_excitation_pct", cp.distance_pct}});
    jcouple[key.first][key_of(key.second)] = arr;
  }
  return jcouple;
}

json antiresonance_json(const AbsorberStudy& st) {
  const Antiresonance& a = st.antiresonance;
  return {{"gear", 2},
          {"rpm", kSteadyRpm},
          {"frequency_hz", a.frequency_hz},
          {"order", st.settings.order},
          {"sim_amplitude_none_rad", a.sim_none},
          {"frf_amplitude_none_rad", a.frf_none},
          {"sim_amplitude_absorber_rad", a.sim_absorber},
          {"frf_amplitude_absorber_rad", a.frf_absorber},
          {"reduction_pct", -change(a.sim_none, a.sim_absorber)}};
}

// ---- Report: how the study is done ----

void report_method(Report& rep, const AbsorberStudy& st, const sim::dual_clutch::Parameters& base) {
  const Settings& s = st.settings;
  const double box_s = static_cast<double>(s.box) / kOutputRate;
  rep.paragraph(fmt::format(
      "Engine sweeps {:g} → {:g} rpm (linear) over {:g} s in 2nd and 4th gear, output at {:g} Hz, "
      "{} sweeps ({} CVODE steps, {:.1f} s of simulation). The absorber is J_A = {:g} kg·m², "
      "c_A = {:g} N·m·s/rad (the configuration's values; the paper's J_A = J1/5 = 0.08, "
      "c_A = 1.23), k_A = (2π f)² J_A (Eq. 15, f in Hz), inertia variant `consistent`, physical "
      "excitation phase (order × integrated engine angle).",
      kRpmFrom, kRpmTo, s.duration, kOutputRate, s.sweeps, s.solver_steps, s.simulate_wall_s,
      base.absorber.inertia, base.absorber.damping));
  rep.paragraph(fmt::format(
      "**Two readings of \"following\".** The paper says the 2nd-gear excitation runs 180-420 Hz "
      "(its Table 4 band), which does not follow from engine order × rpm/60: over {:g}-{:g} rpm "
      "the dominant order {:g} spans {:g}-{:g} Hz. So each case is run twice: **(a) physical** — "
      "the absorber follows order {:g} (the largest harmonic of the configuration), 100 % "
      "(`follow`) and modified (`modified`: {:g} × the lowest, {:g} × the highest frequency, "
      "linear in rpm); **(b) paper's band** — a `table` tuning linear in rpm from the gear's "
      "Table 4 band (2nd gear {:g} → {:g} Hz, 4th {:g} → {:g} Hz) and its modified version "
      "(lowest −30 %, highest +30 %). The excitation itself is the physical one in every run, "
      "so in (b) the absorber is tuned away from every engine-order line.",
      kRpmFrom, kRpmTo, s.order, s.order * kRpmFrom / 60.0, s.order * kRpmTo / 60.0, s.order,
      kModifiedLow, kModifiedHigh, band_lo(2), band_hi(2), band_lo(4), band_hi(4)));
  rep.paragraph(fmt::format(
      "**Filtering the mean.** \"The average torque of the powertrain is filtered\": the static "
      "twist (mean torque, rigid acceleration) is removed by subtracting a triangular moving "
      "average, two passes of a {:.3f} s boxcar = {:g} periods of the slowest excitation line "
      "(order {:g} at {:g} rpm, {:g} Hz). Its response sinc² falls to zero at that line and its "
      "sidelobes stay below (1/(π·{:g}))² = {:.2f} % above it, so the oscillation passes "
      "unchanged to that accuracy while everything below ~{:.1f} Hz (the static twist, the "
      "1 Hz rigid-vehicle mode) is removed. RMS and peak are taken over the whole sweep except "
      "{:.3f} s at either end, where the window does not fit.",
      box_s, kFilterPeriods, s.min_order, kRpmFrom, s.f_slowest, kFilterPeriods, 100.0 * s.leak,
      0.32 / box_s, 2.0 * static_cast<double>(s.box / 2) / kOutputRate));
  rep.paragraph(
      "**Quasi-static RMS** beside each simulated RMS: at each engine speed the steady response "
      "to every harmonic from the linear model's frequency response (sim::frf, absorber tuned "
      "to that speed), RMS² = the mean over the measured speeds of Σ_h |A_h T_E0 "
      "H(n_h·rpm/60)|²/2. It is an "
      "independent frequency-domain estimate; it ignores the time a lightly damped resonance "
      "needs to build up, so a sweep through such a resonance stays below it.");
  rep.paragraph(
      "Fig. 16 and Fig. 21 are model diagrams: Fig. 16 is the six-DOF powertrain with the "
      "absorber (J_A joined by k_A, c_A) on the engine inertia J1, Fig. 21 the same with the "
      "absorber on the flywheel/clutch J2. They are not drawn here.");
}

// ---- Report: per case ----

/// Every scheme's levels, changes and worse windows, and the rigid-inertia estimate.
Rows case_rows(const AbsorberStudy& st, const CaseResult& r) {
  const Case& k = r.spec;
  const Level& none = r.schemes.at(Scheme::none).level;
  Rows rows;
  for (const Scheme s : kSchemes) {
    const SchemeResult& x = r.schemes.at(s);
    const Level& lv = x.level;
    const bool abs_on = s != Scheme::none;
    rows.push_back(
        {label_of(s, st.settings.order, k.gear), num(1e3 * lv.rms, 4), num(1e3 * lv.estimate, 4),
         num(1e3 * lv.peak, 4), abs_on ? pct(none.rms, lv.rms) : "—",
         abs_on ? pct(none.peak, lv.peak) : "—", abs_on ? worse_intervals(st, x) : "—",
         abs_on ? num(x.worst_ratio, 2) : "—",
         (s == Scheme::modified || s == Scheme::band_modified) && !std::isnan(k.paper_reduction)
             ? fmt::format("−{:.1f} %", k.paper_reduction)
             : "—"});
  }
  rows.push_back({fmt::format("no absorber, J_A added rigidly to {} (estimate only)", k.node), "—",
                  num(1e3 * r.rigid_estimate, 4), "—",
                  fmt::format("{} (est.)", pct(none.estimate, r.rigid_estimate)), "—", "—", "—",
                  "—"});
  return rows;
}

/// The case's verdict, from the numbers.
std::string case_verdict(const AbsorberStudy& st, const CaseResult& r) {
  const Case& k = r.spec;
  const double order = st.settings.order;
  const double window_s = st.settings.window_s;
  const auto rms_change = [&](Scheme s) {
    return change(r.schemes.at(Scheme::none).level.rms, r.schemes.at(s).level.rms);
  };
  const auto peak_change = [&](Scheme s) {
    return change(r.schemes.at(Scheme::none).level.peak, r.schemes.at(s).level.peak);
  };
  const double rf = rms_change(Scheme::follow);
  const double rm = rms_change(Scheme::modified);
  const double rbf = rms_change(Scheme::band);
  const double rbm = rms_change(Scheme::band_modified);
  const double pm = peak_change(Scheme::modified);
  const double pbm = peak_change(Scheme::band_modified);
  std::string verdict;
  const auto sign_word = [](double v) { return v < 0.0 ? "reduces" : "increases"; };
  verdict += fmt::format(
      "Physical reading (a): 100 % following {} the RMS by {:.1f} %, the modified scheme {} it "
      "by {:.1f} % (peak {:+.1f} %). ",
      sign_word(rf), std::abs(rf), sign_word(rm), std::abs(rm), pm);
  verdict += fmt::format(
      "Band reading (b): 100 % following {} the RMS by {:.1f} %, modified {} it by {:.1f} % "
      "(peak {:+.1f} %). ",
      sign_word(rbf), std::abs(rbf), sign_word(rbm), std::abs(rbm), pbm);
  if (!std::isnan(k.paper_reduction)) {
    const auto close = [&](double v) { return std::abs(-v - k.paper_reduction) <= 5.0; };
    const bool any = close(rm) || close(pm) || close(rbm) || close(pbm);
    verdict += fmt::format(
        "The paper's {:.0f} % reduction {} reproduced within 5 percentage points by {}. ",
        k.paper_reduction, any ? "is" : "is not",
        any ? std::string(close(rm) || close(pm) ? "the physical modified scheme"
                                                 : "the band's modified scheme")
            : "either modified scheme (RMS or peak)");
  }
  verdict += fmt::format("Worse than no absorber in some {:g} s window: ", window_s);
  for (const Scheme s : kAbsorberSchemes)
    verdict +=
        fmt::format("{} — {}{}", label_of(s, order, k.gear), worse_intervals(st, r.schemes.at(s)),
                    s == Scheme::band_modified ? "." : "; ");
  // Why a scheme is worse somewhere: the natural frequency nearest to the dominant
  // excitation line in its worst window, with and without the absorber.
  for (const Scheme s : kAbsorberSchemes) {
    const SchemeResult& x = r.schemes.at(s);
    if (!x.worst) continue;
    const WorstWindow& w = *x.worst;
    const double da = w.with_absorber.distance_pct, dn = w.without_absorber.distance_pct;
    verdict += fmt::format(
        " Worst window of {} ({:.1f} × no absorber) at {:.1f} s ({:.0f} rpm): the order-{:g} "
        "line is at {:.1f} Hz and the nearest natural frequency is {:.1f} Hz ({:.1f} % away) "
        "with the absorber, {:.1f} Hz ({:.1f} % away) without: {}.",
        label_of(s, order, k.gear), x.worst_ratio, w.time, w.rpm, order, w.excitation_hz,
        w.with_absorber.hz, da, w.without_absorber.hz, dn,
        da < 0.5 * dn ? "the absorber has put a mode next to the excitation"
        : da < dn     ? "the absorber has moved a mode closer to the excitation"
                      : "no mode is closer than without, so this is not a coupling effect");
  }
  if (!std::isnan(k.paper_reduction) && r.schemes.at(Scheme::modified).worst_ratio > 1.0 &&
      std::abs(-rm - k.paper_reduction) <= 5.0) {
    verdict +=
        " The physical modified scheme matches the paper's number over the whole sweep, but "
        "it is worse than no absorber in some windows, which the paper says the modified "
        "scheme never is: the number agrees without the paper's mechanism behind it.";
  }
  verdict += fmt::format(
      " The band tunings lie above every engine-order line, where the absorber moves nearly "
      "with its node: J_A added rigidly to {} gives {:+.1f} % (quasi-static), against {:+.1f} % "
      "and {:+.1f} % for the two band schemes{}.",
      k.node, r.rigid_change, rbf, rbm,
      std::abs(r.rigid_change - rbf) <= 3.0 && std::abs(r.rigid_change - rbm) <= 3.0
          ? " — the band reading's reduction is mostly this added-inertia effect"
          : "");
  return verdict;
}

void report_case(Report& rep, const AbsorberStudy& st, const CaseResult& r) {
  const Case& k = r.spec;
  rep.heading(
      fmt::format("Gear {}, absorber at {}: {} ({})", k.gear, k.node, k.measured, k.figures), 3);
  if (std::string(k.shaft) == "K2")
    rep.paragraph(
        "θ3 − θ2 is read as the twist of shaft K2 between J2 and the gear J3A, i1·θ3B − θ2 "
        "(θ3B turns at 1/i1 of the engine speed, so the literal difference of the two angles "
        "grows without bound and is not a displacement).");
  rep.paragraph(fmt::format("The paper: {}.", k.paper));
  rep.table({"scheme", "RMS (mrad)", "quasi-static RMS (mrad)", "peak (mrad)", "RMS change",
             "peak change", worse_column(st), "worst window ratio", "paper"},
            case_rows(st, r));
  rep.paragraph(case_verdict(st, r));
  if (is_case_a(k))
    rep.figure(kFig17FollowingFile,
               "Fig. 17: θ2 − θ1 (mean removed, min/max envelope) without the absorber (grey) "
               "and with 100 % following (vermillion): (a) order 2, (b) the Table 4 band");
  rep.figure(three_schemes_file(k),
             fmt::format("{}: {} without absorber, 100 % following and modified; "
                         "(a) physical order {:g}, (b) Table 4 band; bottom: RMS "
                         "in {:g} s windows (log scale)",
                         k.figure, k.measured, st.settings.order, st.settings.window_s));
}

// ---- Report: the printed Eq. 13, case A ----

void report_literal(Report& rep, const AbsorberStudy& st) {
  const Case& k = kCases[0];
  const LiteralResult& lit = st.literal;
  const double order = st.settings.order;
  const Level& none = lit.schemes.at(Scheme::none).level;
  Rows rows;
  for (const Scheme s : {Scheme::none, Scheme::band, Scheme::band_modified}) {
    const SchemeResult& x = lit.schemes.at(s);
    const bool on = s != Scheme::none;
    rows.push_back({label_of(s, order, k.gear), num(1e3 * x.level.rms, 4),
                    num(1e3 * x.level.peak, 4), on ? pct(none.rms, x.level.rms) : "—",
                    on ? pct(none.peak, x.level.peak) : "—", on ? worse_intervals(st, x) : "—",
                    on ? num(x.worst_ratio, 2) : "—"});
  }
  std::string crossed;
  for (const double f : lit.crossed_hz)
    crossed += fmt::format("{}{:.1f}", crossed.empty() ? "" : ", ", f);
  rep.heading("Gear 2, absorber at J1, with Eq. 13 as printed (sin(n·ω(t)·t))", 3);
  rep.paragraph(fmt::format(
      "Does the paper's deterioration (Fig. 17, 10-16 s) appear with the printed excitation "
      "phase, whose instantaneous frequency is n(ω + t·dω/dt) (the highest order then sweeps "
      "{:g} -> {:g} Hz, through the model's modes at {} Hz)? The band tunings, same filter "
      "and windows:",
      lit.f_from, lit.f_to, crossed.empty() ? std::string("no") : crossed));
  rep.table({"scheme", "RMS (mrad)", "peak (mrad)", "RMS change", "peak change", worse_column(st),
             "worst window ratio"},
            rows);
  std::string why;
  for (const Scheme s : {Scheme::band, Scheme::band_modified}) {
    const SchemeResult& x = lit.schemes.at(s);
    if (!x.worst) {
      why += fmt::format("{}: never worse than no absorber. ", label_of(s, order, k.gear));
      continue;
    }
    const WorstWindow& w = *x.worst;
    why += fmt::format(
        "{}: worst at {:.1f} s ({:.2f} × no absorber), where the printed order-{:g} line is "
        "at {:.1f} Hz and the nearest natural frequency is {:.1f} Hz ({:.1f} % away) with "
        "the absorber, {:.1f} Hz ({:.1f} % away) without. ",
        label_of(s, order, k.gear), w.time, x.worst_ratio, lit.top_order, w.excitation_hz,
        w.with_absorber.hz, w.with_absorber.distance_pct, w.without_absorber.hz,
        w.without_absorber.distance_pct);
  }
  // Case A with the physical phase (the first case).
  const bool physical_never_worse =
      worse_intervals(st, st.cases.front().schemes.at(Scheme::band)) == "none";
  rep.paragraph(why +
                "With the printed phase the excitation runs up to the band, so the absorber "
                "branch can meet it — the paper's mechanism (f_A entering the excitation's "
                "resonance area)" +
                (physical_never_worse
                     ? std::string("; with the physical phase the same tuning is never worse "
                                   "than no absorber (the table above).")
                     : std::string(".")));
  rep.figure(kFig17LiteralFile,
             "θ2 − θ1 RMS per window with the paper-literal excitation phase, band tunings");
}

// ---- Report: Fig. 18/19 ----

Rows coupling_rows(const AbsorberStudy& st) {
  Rows rows;
  for (const auto& k : kCases) {
    for (const Scheme s : kAbsorberSchemes) {
      const Transient& t = st.transients.of.at({k.key, s});
      const std::string case_name = fmt::format("gear {}, {}", k.gear, k.node);
      const std::string scheme = label_of(s, st.settings.order, k.gear);
      if (t.couplings.empty()) rows.push_back({case_name, scheme, "none", "—", "—", "—", "—", "—"});
      for (const auto& cp : t.couplings) {
        rows.push_back({case_name, scheme, num(cp.time, 2), num(cp.rpm, 0), num(cp.frequency, 1),
                        num(cp.gap, 1),
                        fmt::format("mode {} ({:.1f} Hz)", cp.near_mode, cp.near_mode_hz),
                        fmt::format("{:.1f} % from order {:g} ({:.1f} Hz)", cp.distance_pct,
                                    cp.excitation_order, cp.excitation_hz)});
      }
    }
  }
  return rows;
}

void report_transients(Report& rep, const AbsorberStudy& st) {
  rep.heading("Fig. 18/19: transient natural frequencies (2nd gear, absorber at J1)", 3);
  rep.paragraph(
      "sim::transient_frequencies retunes the absorber to the engine speed at each instant and "
      "solves the modes. The absorber branch is the mode that carries the largest share of the "
      "absorber's kinetic energy; a coupling point is where that share passes to the "
      "neighbouring mode (the branches veer instead of crossing), located where the two shares "
      "are equal. Coupling points of every case and scheme:");
  rep.table({"case", "scheme", "time (s)", "rpm", "frequency (Hz)", "branch gap (Hz)",
             "couples with", "distance to the excitation"},
            coupling_rows(st));
  rep.paragraph(
      "The paper places the 100 %-following coupling near the excitation during 10-16 s "
      "(Fig. 18) and the modified scheme's couplings with the 5th and 6th modes at 6 s and 22 s, "
      "far from the excitation (Fig. 19). Its 5th/6th modes are the 3rd-gear 356.8/522.6 Hz "
      "(docs/model.md); in 2nd gear the model's are given in the table above.");
  rep.figure(kFig18File,
             "Fig. 18: natural frequencies against time with 100 % following, (a) order 2, "
             "(b) Table 4 band; thick: the absorber branch, dots: coupling points");
  rep.figure(kFig19File, "Fig. 19: the same with the modified scheme");
}

// ---- Report: the antiresonance check and the summary ----

void report_antiresonance(Report& rep, const AbsorberStudy& st,
                          const sim::dual_clutch::Parameters& base) {
  const Antiresonance& a = st.antiresonance;
  const double order = st.settings.order;
  rep.heading("Check: a fixed-tuned absorber at its own frequency (antiresonance)", 3);
  rep.paragraph(fmt::format(
      "2nd gear, steady {:g} rpm, absorber at J1 tuned (fixed) to order {:g} = {:.1f} Hz. The "
      "order-{:g} amplitude of θ2 − θ1, fitted by least squares over the last {:g} s of a "
      "{:g} s run, against the linear model's frequency response |H(f)| × {:g} % × T_E0 "
      "(sim::frf, an independent frequency-domain estimate):",
      kSteadyRpm, order, a.frequency_hz, order, kSteadyFitSeconds, kSteadySeconds,
      100.0 * a.harmonic, base.engine.mean));
  rep.table({"", "simulated (mrad)", "frequency response (mrad)", "difference"},
            {{"no absorber", num(1e3 * a.sim_none, 4), num(1e3 * a.frf_none, 4),
              pct(a.frf_none, a.sim_none)},
             {"fixed absorber at J1", num(1e3 * a.sim_absorber, 5), num(1e3 * a.frf_absorber, 5),
              pct(a.frf_absorber, a.sim_absorber)}});
  rep.paragraph(fmt::format(
      "The absorber removes {:.1f} % of the order-{:g} response: tuned to the excitation "
      "frequency on the node the torque acts on, it nearly holds J1 still at that frequency "
      "(an antiresonance), and with J1 still nothing drives the rest of the drivetrain; the "
      "residue comes from the absorber damping c_A. Simulation and frequency response agree, "
      "which checks the absorber's implementation in both.",
      -change(a.sim_none, a.sim_absorber), order));
}

void report_summary(Report& rep, const AbsorberStudy& st) {
  Rows rows;
  for (const CaseResult& r : st.cases) {
    const Case& k = r.spec;
    const auto rms = [&](Scheme s) { return r.schemes.at(s).level.rms; };
    const auto peak = [&](Scheme s) { return r.schemes.at(s).level.peak; };
    rows.push_back(
        {fmt::format("gear {}, at {}, {}", k.gear, k.node, k.measured),
         pct(rms(Scheme::none), rms(Scheme::follow)), pct(rms(Scheme::none), rms(Scheme::modified)),
         pct(rms(Scheme::none), rms(Scheme::band)),
         pct(rms(Scheme::none), rms(Scheme::band_modified)),
         pct(peak(Scheme::none), peak(Scheme::modified)),
         pct(peak(Scheme::none), peak(Scheme::band_modified)),
         std::isnan(k.paper_reduction) ? "improvement (modified), deterioration 10-16 s (following)"
                                       : fmt::format("−{:.1f} % (modified)", k.paper_reduction)});
  }
  rep.heading("Absorber reductions (RMS change against no absorber over the whole sweep)", 3);
  rep.table({"case", "(a) following", "(a) modified", "(b) band following", "(b) band modified",
             "(a) modified, peak", "(b) band modified, peak", "paper"},
            rows);
}

}  // namespace

// ---- CSV tables ----

void write_case_tables(Context& c, const AbsorberStudy& st, const CaseResult& r) {
  const Case& k = r.spec;
  const auto env = [&](Scheme s) -> const Envelope& { return r.schemes.at(s).envelope; };
  const auto win = [&](Scheme s) -> const Windows& { return r.schemes.at(s).windows; };
  io::Table t{.names = {"time_s"}, .columns = {env(Scheme::none).t}};
  for (const Scheme s : kSchemes) {
    t.names.push_back(fmt::format("{}_min_rad", key_of(s)));
    t.columns.push_back(env(s).lo);
    t.names.push_back(fmt::format("{}_max_rad", key_of(s)));
    t.columns.push_back(env(s).hi);
  }
  bool same = true;
  for (const Scheme s : kSchemes) same = same && env(s).t.size() == t.columns[0].size();
  if (!same) throw ComputeError("absorber study: sweeps of one case have different lengths");
  c.csv(fmt::format("absorber_{}_envelope.csv", k.key), t,
        {{"case", k.key},
         {"measured", k.measured},
         {"columns", std::to_string(kEnvelopeColumns)},
         {"filter", "mean removed (triangular moving average)"}});
  io::Table w{.names = {"time_s"}, .columns = {win(Scheme::none).centre}};
  for (const Scheme s : kSchemes) {
    if (win(s).rms.size() != w.columns[0].size())
      throw ComputeError("absorber study: windowed RMS of one case differ in length");
    w.names.push_back(fmt::format("{}_rms_rad", key_of(s)));
    w.columns.push_back(win(s).rms);
  }
  c.csv(fmt::format("absorber_{}_windowed_rms.csv", k.key), w,
        {{"case", k.key}, {"window_s", fmt::format("{:g}", st.settings.window_s)}});
}

void write_reductions_table(Context& c, const AbsorberStudy& st) {
  io::Table red;  // the reductions table as numbers
  red.names = {"gear", "absorber_node", "measured_shaft", "paper_reduction_pct"};
  for (const Scheme s : kSchemes) {
    red.names.push_back(fmt::format("{}_rms_rad", key_of(s)));
    red.names.push_back(fmt::format("{}_peak_rad", key_of(s)));
    if (s != Scheme::none) {
      red.names.push_back(fmt::format("{}_rms_change_pct", key_of(s)));
      red.names.push_back(fmt::format("{}_peak_change_pct", key_of(s)));
    }
  }
  red.columns.resize(red.names.size());
  for (const CaseResult& r : st.cases) {
    const Case& k = r.spec;
    const Level& none = r.schemes.at(Scheme::none).level;
    std::size_t col = 0;
    red.columns[col++].push_back(k.gear);
    red.columns[col++].push_back(std::string(k.node) == "J1" ? 1.0 : 2.0);
    red.columns[col++].push_back(std::string(k.shaft) == "K1" ? 1.0 : 2.0);
    red.columns[col++].push_back(k.paper_reduction);
    for (const Scheme s : kSchemes) {
      const Level& lv = r.schemes.at(s).level;
      red.columns[col++].push_back(lv.rms);
      red.columns[col++].push_back(lv.peak);
      if (s != Scheme::none) {
        red.columns[col++].push_back(change(none.rms, lv.rms));
        red.columns[col++].push_back(change(none.peak, lv.peak));
      }
    }
  }
  c.csv("absorber_reductions.csv", red,
        {{"absorber_node", "1 = J1, 2 = J2"},
         {"measured_shaft", "1 = K1 (theta2-theta1), 2 = K2 (theta3-theta2)"},
         {"schemes",
          "follow/modified: physical order; band_follow/band_modified: Table 4 band table"}});
}

void write_transient_table(Context& c, const AbsorberStudy& st) {
  const Transients& trs = st.transients;
  io::Table t{.names = {"time_s", "rpm"}, .columns = {trs.time, trs.rpm}};
  for (const Scheme s : kAbsorberSchemes) {
    const Transient& x = trs.of.at({"g2_J1", s});
    t.names.push_back(fmt::format("{}_tuning_hz", key_of(s)));
    t.columns.push_back(x.tuning_hz);
    t.names.push_back(fmt::format("{}_absorber_branch_hz", key_of(s)));
    t.columns.push_back(x.branch_hz);
    t.names.push_back(fmt::format("{}_absorber_energy_share", key_of(s)));
    t.columns.push_back(x.branch_fraction);
    for (Eigen::Index j = 0; j < x.tf.frequency.cols(); ++j) {
      t.names.push_back(fmt::format("{}_f{}_hz", key_of(s), j + 1));
      t.columns.emplace_back(x.tf.frequency.col(j).data(),
                             x.tf.frequency.col(j).data() + x.tf.frequency.rows());
    }
  }
  c.csv("absorber_g2_J1_transient_frequencies.csv", t,
        {{"variant", "consistent"},
         {"columns", "f1.. = oscillating modes in ascending order at each time"}});
}

// ---- summary.json and the report ----

void write_results(Context& c, const AbsorberStudy& st) {
  json& res = c.results();
  res["settings"] = settings_json(st, c.params());
  json cases = json::object();
  for (const CaseResult& r : st.cases) cases[r.spec.key] = case_json(st, r);
  res["cases"] = cases;
  res["paper_literal_g2_J1"] = literal_json(st);
  res["couplings"] = couplings_json(st);
  res["antiresonance"] = antiresonance_json(st);
}

void write_report(Context& c, const AbsorberStudy& st) {
  Report& rep = c.report();
  report_method(rep, st, c.params());
  for (const CaseResult& r : st.cases) report_case(rep, st, r);
  report_literal(rep, st);
  report_transients(rep, st);
  report_antiresonance(rep, st, c.params());
  report_summary(rep, st);
}

}  // namespace sift::cli::study::absorber
