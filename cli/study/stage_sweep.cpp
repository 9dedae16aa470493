// SPDX-License-Identifier: GPL-2.0-or-later
// Study stage `sweep`: Fig. 13-14 and Table 4. The engine sweeps 1500 -> 4500 rpm in each gear,
// one after another as in Fig. 13, and the dominant frequency of θ̈2 − θ̈1 tracked by the HHT
// and by the STFT; the per-gear bands beside Table 4, once with the physical excitation and
// once with the printed sin(n·θ̇·t) (`paper-literal`), whose instantaneous frequency
// n·(θ̇ + t·θ̈) grows with the absolute time t and so with the gear's place in the sequence.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

#include "pipeline/errors.hpp"
#include "sift/sim/dual_clutch.hpp"
#include "study/analysis.hpp"
#include "study/study.hpp"

namespace sift::cli::study {

namespace {

/// Table 4 as printed, Hz.
constexpr double kTable4[6][2] = {{64, 320},  {180, 420}, {320, 560},
                                  {420, 680}, {560, 800}, {680, 960}};
constexpr double kRpmFrom = 1500.0, kRpmTo = 4500.0;

struct GearRun {
  int gear = 0;
  bool literal = false;
  TimeFrequency stft, hht;
  TimeFrequency masked;  ///< physical excitation only: the order-masked HHT (orders 4, 2)
};

/// The band a dominant track covers: its 5th to 95th percentile (robust to the few steps at
/// the ends of a sweep where the analysis windows run off the data).
std::pair<double, double> band(const std::vector<double>& f) {
  return {percentile(f, 5.0), percentile(f, 95.0)};
}

std::string band_text(std::pair<double, double> b) {
  return num(b.first, 0) + "–" + num(b.second, 0);
}

/// Every gear's sweep, physical and paper-literal, analysed (the compute part of the stage).
struct Sweeps {
  int gears = 0;
  double T = 0.0;   ///< s per gear
  double fs = 0.0;  ///< output rate, Hz
  Grid grid;
  std::vector<GearRun> runs;  ///< physical gears 1..n, then paper-literal gears 1..n
  io::Table speed;            ///< Fig. 13's engine speed and ratios (every 40th sample)
  [[nodiscard]] const GearRun& physical(int gear) const {
    return runs[static_cast<std::size_t>(gear - 1)];
  }
  [[nodiscard]] const GearRun& literal(int gear) const {
    return runs[static_cast<std::size_t>(gears + gear - 1)];
  }
};

Sweeps run_sweeps(Context& c) {
  const sim::dual_clutch::Parameters& p = c.params();
  Sweeps w;
  w.gears = static_cast<int>(p.gears.size());
  w.T = c.duration(30.0, 2.0);
  w.fs = 4000.0;
  w.grid = Grid{.fs = w.fs,
                .t0 = 0.0,
                .frame = 1024,
                .hop = 256,
                .fmax = 1800.0,
                .band_lo = 10.0,
                .band_hi = 1800.0};
  const double T = w.T, fs = w.fs;
  const int gears = w.gears;
  w.speed = io::Table{.names = {"time_s", "rpm", "gear", "i1", "i2", "i3"},
                      .columns = std::vector<std::vector<double>>(6)};
  const int total = 2 * gears;
  int done = 0;
  for (const bool literal : {false, true}) {
    for (int gear = 1; gear <= gears; ++gear) {
      sim::dual_clutch::Parameters pg = p;
      pg.absorber.node.clear();
      pg.engine.phase =
          literal ? sim::ExcitationPhase::paper_literal : sim::ExcitationPhase::physical;
      // Gear g sweeps during [(g-1) T, g T] of one timeline (Fig. 13).
      const double t0 = (gear - 1) * T;
      sim::dual_clutch::Scenario sc = sim::dual_clutch::sweep(pg, gear, kRpmFrom, kRpmTo, T, fs);
      sc.drive.speed.ramp_start = t0;
      sc.drive.speed.ramp_end = t0 + T;
      sc.options.t_start = t0;
      sc.options.t_end = t0 + T;
      sc.options.progress = [&c, done, total](double f) {
        c.progress((static_cast<double>(done) + 0.6 * f) / total);
      };
      const sim::SimResult r = sim::simulate(sc.network, sc.drive, sc.options);
      if (!r.ok())
        throw ComputeError(fmt::format("study sweep: gear {} ({}) failed at {:.4g} s: {}", gear,
                                       literal ? "paper-literal" : "physical",
                                       r.t.empty() ? 0.0 : r.t.back(), r.message));
      const sim::Channels ch = sim::channels(r);
      const std::vector<double> a = channel(ch, "accel_J2-accel_J1");
      Grid g = w.grid;
      g.t0 = t0;
      GearRun run{.gear = gear,
                  .literal = literal,
                  .stft = stft_analysis(a, g),
                  .hht = hht_analysis(a, g, EmdArgs{}, "HHT (EMD)"),
                  .masked = {}};
      if (!literal) {
        // The orders follow the engine angle here, so masks that follow them along the engine
        // speed apply (the printed phase does not follow the engine speed).
        EmdArgs masked;
        masked.mask = "orders:4,2";
        run.masked = hht_analysis(a, g, masked, "HHT (order-masked EMD)", channel(ch, "rpm"));
        const auto& gr = p.gear(gear);
        const std::vector<double> rpm = channel(ch, "rpm"), tt = channel(ch, "time_s");
        for (std::size_t i = 0; i < tt.size(); i += 40) {
          const double row[] = {tt[i], rpm[i], static_cast<double>(gear), gr.i1, gr.i2, gr.i3};
          for (std::size_t k = 0; k < 6; ++k) w.speed.columns[k].push_back(row[k]);
        }
      }
      w.runs.push_back(std::move(run));
      ++done;
      c.progress(static_cast<double>(done) / total);
    }
  }
  return w;
}

/// The five analyses whose bands stand beside Table 4, in the table's column order.
constexpr std::array<const char*, 5> kAnalyses = {"physical, STFT", "physical, HHT",
                                                  "paper-literal, STFT", "paper-literal, HHT",
                                                  "paper-literal order 2, formula"};
constexpr std::array<const char*, 5> kAnalysisKeys = {
    "physical_stft", "physical_hht", "literal_stft", "literal_hht", "literal_order2_formula"};

/// One gear's bands: Table 4's (when printed) and each analysis's, in kAnalyses order.
struct GearBands {
  int gear = 0;
  std::optional<std::pair<double, double>> paper;
  std::array<std::pair<double, double>, 5> bands;
};

std::vector<GearBands> bands_of(const Sweeps& w) {
  const double w0 = kRpmFrom * std::numbers::pi / 30.0, w1 = kRpmTo * std::numbers::pi / 30.0;
  std::vector<GearBands> out;
  for (int gear = 1; gear <= w.gears; ++gear) {
    const GearRun& ph = w.physical(gear);
    const GearRun& li = w.literal(gear);
    // The printed phase's order-2 frequency at the ends of gear g's sweep, from n(ω + t dω/dt).
    const double t0 = (gear - 1) * w.T, rate = (w1 - w0) / w.T;
    const double lit_lo = 2.0 * (w0 + t0 * rate) / (2 * std::numbers::pi);
    const double lit_hi = 2.0 * (w1 + (t0 + w.T) * rate) / (2 * std::numbers::pi);
    GearBands g{.gear = gear,
                .paper = std::nullopt,
                .bands = {band(ph.stft.track_f), band(ph.hht.track_f), band(li.stft.track_f),
                          band(li.hht.track_f), std::pair{lit_lo, lit_hi}}};
    if (gear <= 6) g.paper = std::pair{kTable4[gear - 1][0], kTable4[gear - 1][1]};
    out.push_back(g);
  }
  return out;
}

/// Mean |difference| of each analysis's band ends from Table 4's, over every printed gear.
std::array<double, 5> deviations_from_table4(const std::vector<GearBands>& bands) {
  std::array<double, 5> dev{};
  int count = 0;
  for (const GearBands& g : bands) {
    if (!g.paper) continue;
    for (std::size_t k = 0; k < 5; ++k) {
      dev[k] += std::abs(g.bands[k].first - g.paper->first);
      dev[k] += std::abs(g.bands[k].second - g.paper->second);
    }
    count += 2;
  }
  for (double& d : dev) d /= std::max(count, 1);
  return dev;
}

void write_tables(Context& c, const Sweeps& w) {
  c.csv("fig13_engine_speed.csv", w.speed);
  io::Table tracks{.names = {"excitation", "gear", "method", "time_s", "freq_hz"},
                   .columns = std::vector<std::vector<double>>(5)};
  for (int gear = 1; gear <= w.gears; ++gear) {
    for (const GearRun* r : {&w.physical(gear), &w.literal(gear)}) {
      for (const auto* m : {&r->stft, &r->hht}) {
        for (std::size_t i = 0; i < m->track_t.size(); ++i) {
          const double row[] = {r->literal ? 1.0 : 0.0, static_cast<double>(gear),
                                m == &r->stft ? 0.0 : 1.0, m->track_t[i], m->track_f[i]};
          for (std::size_t k = 0; k < 5; ++k) tracks.columns[k].push_back(row[k]);
        }
      }
    }
  }
  c.csv("fig14_dominant_tracks.csv", tracks,
        {{"excitation", "0 = physical, 1 = paper-literal"}, {"method", "0 = STFT, 1 = HHT (EMD)"}});
}

void draw_engine_speed(Context& c, const Sweeps& w) {
  const io::Table& speed = w.speed;
  plot::Panel s13{.x = {.label = "time (s)"}, .y = {.label = "engine speed (rpm)"}};
  s13.lines.push_back({.x = speed.columns[0], .y = speed.columns[1], .width = 2.0});
  s13.legend = false;
  plot::Panel r13{.x = {.label = "time (s)"}, .y = {.label = "ratio"}};
  r13.lines.push_back(
      {.x = speed.columns[0], .y = speed.columns[3], .width = 2.0, .label = "i1 (gear)"});
  r13.lines.push_back(
      {.x = speed.columns[0], .y = speed.columns[4], .width = 1.5, .dashed = true, .label = "i2"});
  r13.lines.push_back(
      {.x = speed.columns[0], .y = speed.columns[5], .width = 1.5, .dashed = true, .label = "i3"});
  c.png("fig13_engine_speed.png",
        plot::stacked({std::move(s13), std::move(r13)},
                      "Fig. 13: engine speed and gear ratios, one sweep per gear"),
        1200, 600);
}

void draw_dominant_tracks(Context& c, const Sweeps& w) {
  std::vector<plot::Panel> panels;
  for (const bool literal : {false, true}) {
    plot::Panel pn{.title = literal ? "paper-literal sin(n·θ̇·t)" : "physical: n × engine angle",
                   .x = {.label = "time (s)"},
                   .y = {.label = "dominant frequency (Hz)"}};
    for (const GearRun& r : w.runs) {
      if (r.literal != literal) continue;
      const bool first = r.gear == 1;
      pn.lines.push_back({.x = r.stft.track_t,
                          .y = r.stft.track_f,
                          .color = plot::Color{0.1, 0.3, 0.8},
                          .width = 1.0,
                          .label = first ? "STFT" : ""});
      pn.lines.push_back({.x = r.hht.track_t,
                          .y = r.hht.track_f,
                          .color = plot::Color{0.85, 0.3, 0.1},
                          .width = 1.0,
                          .label = first ? "HHT (EMD)" : ""});
      if (r.gear <= 6) {
        const double t0 = (r.gear - 1) * w.T;
        for (const double f : kTable4[r.gear - 1])
          pn.lines.push_back({.x = {t0, t0 + w.T},
                              .y = {f, f},
                              .color = plot::Color{0.2, 0.2, 0.2},
                              .width = 1.0,
                              .dashed = true,
                              .label = first && f == kTable4[0][0] ? "Table 4" : ""});
      }
    }
    panels.push_back(std::move(pn));
  }
  c.png("fig14_dominant_tracks.png",
        plot::stacked(std::move(panels), "Fig. 14: dominant frequency of θ̈2 − θ̈1 per gear"), 1400,
        800);
}

/// The 2nd gear's maps: both excitations by STFT and plain EMD, the physical one also by the
/// order-masked HHT.
void draw_gear2_maps(Context& c, const Sweeps& w) {
  std::vector<plot::Panel> maps;
  for (const GearRun* r : {&w.physical(2), &w.literal(2)}) {
    std::vector<const TimeFrequency*> ms = {&r->stft, &r->hht};
    if (!r->literal) ms.push_back(&r->masked);
    for (const TimeFrequency* m : ms) {
      plot::Panel pm = map_panel(
          *m, fmt::format("gear 2, {}: {}", r->literal ? "paper-literal" : "physical", m->label));
      pm.y.max = 1200.0;
      maps.push_back(std::move(pm));
    }
  }
  c.png("fig14_gear2_maps.png",
        {.title = "2nd-gear sweep, θ̈2 − θ̈1: STFT, Hilbert spectrum by EMD and by order-masked EMD",
         .panels = std::move(maps),
         .columns = 3,
         .share_x = false,
         .share_y = true},
        1800, 900);
}

void report_table4(Context& c, const Sweeps& w, const std::vector<GearBands>& bands) {
  std::vector<std::vector<std::string>> rows;
  nlohmann::json jb = nlohmann::json::array();
  for (const GearBands& g : bands) {
    std::vector<std::string> row = {fmt::format("{}", g.gear),
                                    g.paper ? band_text(*g.paper) : std::string("—")};
    for (const auto& b : g.bands) row.push_back(band_text(b));
    rows.push_back(std::move(row));
    nlohmann::json jg = {
        {"gear", g.gear},
        {"paper", g.paper ? nlohmann::json{g.paper->first, g.paper->second} : nlohmann::json()}};
    for (std::size_t k = 0; k < 5; ++k)
      jg[kAnalysisKeys[k]] = {g.bands[k].first, g.bands[k].second};
    jb.push_back(std::move(jg));
  }
  c.results()["table4"] = jb;
  c.results()["seconds_per_gear"] = w.T;

  auto& rep = c.report();
  rep.paragraph(fmt::format(
      "One sweep of {:g} s per gear, 1500 -> 4500 rpm, gear g during [(g−1)·{:g}, g·{:g}] s of one "
      "timeline (Fig. 13), output at {:g} Hz, no absorber. Each band is the 5th–95th percentile "
      "of the dominant-frequency track of θ̈2 − θ̈1 (STFT: Hann {} / hop {}; HHT: EMD, the same "
      "bins and steps). The last column is the order-2 frequency n·(θ̇ + t·θ̈)/2π that the "
      "printed phase gives at the ends of each gear's sweep.",
      w.T, w.T, w.T, w.fs, w.grid.frame, w.grid.hop));
  rep.table({"gear", "Table 4 (Hz)", kAnalyses[0], kAnalyses[1], kAnalyses[2], kAnalyses[3],
             kAnalyses[4]},
            rows);
  // Which analysis lands closest to Table 4.
  const std::array<double, 5> dev = deviations_from_table4(bands);
  int best = 0;
  std::vector<std::vector<std::string>> drows;
  nlohmann::json jd = nlohmann::json::object();
  for (int k = 0; k < 5; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    if (dev[ku] < dev[static_cast<std::size_t>(best)]) best = k;
    drows.push_back({kAnalyses[ku], num(dev[ku], 0)});
    jd[kAnalyses[ku]] = dev[ku];
  }
  const auto bu = static_cast<std::size_t>(best);
  c.results()["table4_mean_abs_deviation_hz"] = jd;
  c.results()["table4_closest"] = kAnalyses[bu];
  rep.paragraph("Mean distance of each column's band ends from Table 4's (Hz):");
  rep.table({"analysis", "mean distance of the band ends from Table 4 (Hz)"}, drows);
  rep.paragraph(
      fmt::format("Closest to Table 4: **{}** ({:.0f} Hz on average).", kAnalyses[bu], dev[bu]));
  rep.paragraph(
      "Why they differ. With the physical excitation the harmonics sit at n × rpm/60 whatever "
      "the gear: order 2 runs 50 -> 150 Hz and order 4 100 -> 300 Hz in every gear, so the "
      "dominant frequency does not fall into gear-specific segments; the gear only changes "
      "which resonance (Fig. 15) lifts which order. The printed sin(n·θ̇(t)·t) has the phase "
      "derivative n·(θ̇ + t·θ̈): the term t·θ̈ grows with the absolute time, so each later gear "
      "of the sequence is pushed higher, and the segments climb with the gear as Table 4's do. "
      "On top of that, plain EMD leaves orders 2 and 4 (an octave apart, very unequal in "
      "amplitude) in one IMF whose instantaneous frequency lingers near the top of its swing, so "
      "the "
      "HHT's track sits above the order-2 line (the same bias as the 2 -> 3 shift's "
      "37 Hz against 31.8 Hz).");
  rep.paragraph(
      best == 3 ? "So Table 4 is what the HHT (plain EMD) of the paper-literal excitation gives; "
                  "the physical excitation does not produce it."
                : "The run above does not single out the HHT of the paper-literal "
                  "excitation as Table 4's origin; see the distances.");
}

/// The order-masked HHT per gear: how closely each IMF follows its order line.
void report_order_masks(Context& c, const Sweeps& w) {
  std::vector<std::vector<std::string>> orows;
  nlohmann::json jo = nlohmann::json::array();
  double worst = 0.0;
  for (int gear = 1; gear <= w.gears; ++gear) {
    const TimeFrequency& m = w.physical(gear).masked;
    const auto pct = [&](std::size_t k) {
      if (k >= m.order_deviation.size()) return std::string("—");
      worst = std::max(worst, m.order_deviation[k]);
      return fmt::format("{:.2f} %", 100.0 * m.order_deviation[k]);
    };
    orows.push_back({fmt::format("{}", gear), pct(0), pct(1)});
    jo.push_back({{"gear", gear}, {"imf_if_median_deviation_from_order", m.order_deviation}});
  }
  c.results()["order_masked_sweeps"] = jo;
  auto& rep = c.report();
  rep.paragraph(fmt::format(
      "The order-masked HHT (physical excitation; masks following orders 4 and 2 along the "
      "engine speed, `--mask orders:4,2 --rpm-column rpm`) gives two IMFs, one per order line. "
      "The median distance of each IMF's instantaneous frequency from its order line, per gear "
      "(at most {:.2f} %):",
      100.0 * worst));
  rep.table({"gear", "IMF 1 from order 4", "IMF 2 from order 2"}, orows);
  rep.figure("fig13_engine_speed.png", "Fig. 13: engine speed and ratios");
  rep.figure("fig14_dominant_tracks.png",
             "Fig. 14: dominant-frequency tracks, physical and paper-literal");
  rep.figure("fig14_gear2_maps.png",
             "2nd gear: STFT and Hilbert spectra for both excitations, and the order-masked HHT");
}

}  // namespace

void sweep_stage(Context& c) {
  const Sweeps w = run_sweeps(c);
  write_tables(c, w);
  draw_engine_speed(c, w);
  draw_dominant_tracks(c, w);
  draw_gear2_maps(c, w);
  report_table4(c, w, bands_of(w));
  report_order_masks(c, w);
}

}  // namespace sift::cli::study
