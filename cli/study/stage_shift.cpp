// SPDX-License-Identifier: GPL-2.0-or-later
// Study stage `shift`: Fig. 11 (θ̈2 − θ̈1 through the 1 -> 6 shift sequence at 100 rad/s) and
// Fig. 12 (the Hilbert spectrum of the 2 -> 3 shift and its dominant frequencies, by plain EMD,
// by the noise-assisted methods and by order-masked EMD, with the STFT of the same signal).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "pipeline/errors.hpp"
#include "sift/sim/dual_clutch.hpp"
#include "study/analysis.hpp"
#include "study/study.hpp"

namespace sift::cli::study {

namespace {

std::string freqs_text(const std::vector<double>& f) {
  std::vector<std::string> s;
  for (const double v : f) s.push_back(fmt::format("{:.1f}", v));
  return s.empty() ? "—" : fmt::format("{}", fmt::join(s, ", "));
}

/// The 1 -> 6 sequence, simulated (Fig. 11).
struct Sequence {
  ShiftPlan plan;
  sim::SimResult result;
  std::vector<double> t, a, rpm;  ///< time, θ̈2 − θ̈1, engine speed
};

Sequence run_sequence(Context& c) {
  const sim::dual_clutch::Parameters& p = c.params();
  Sequence q{.plan = paper_sequence(c), .result = {}, .t = {}, .a = {}, .rpm = {}};
  const ShiftPlan& plan = q.plan;
  sim::Drive drive = sim::dual_clutch::drive(p, plan.rpm);
  sim::SolverOptions so;
  so.t_end = plan.duration;
  so.output_rate = plan.fs;
  so.progress = [&c](double f) { c.progress(0.4 * f); };
  q.result = sim::dual_clutch::simulate_sequence(p, plan.gears, plan.times, drive, so);
  const sim::SimResult& r = q.result;
  if (!r.ok())
    throw ComputeError(fmt::format("study shift: the 1 -> 6 sequence failed at {:.4g} s: {}",
                                   r.t.empty() ? 0.0 : r.t.back(), r.message));
  const sim::Channels ch = sim::channels(r);
  q.t = channel(ch, "time_s");
  q.a = channel(ch, "accel_J2-accel_J1");
  q.rpm = channel(ch, "rpm");
  return q;
}

void write_sequence(Context& c, const Sequence& q) {
  c.csv("fig11_sequence.csv",
        {.names = {"time_s", "accel_J2-accel_J1", "rpm"}, .columns = {q.t, q.a, q.rpm}},
        {{"fs_hz", fmt::format("{:g}", q.plan.fs)}, {"rpm", fmt::format("{:.2f}", q.plan.rpm)}});
  plot::Panel p11{.x = {.label = "time (s)"}, .y = {.label = "θ̈2 − θ̈1 (rad/s²)"}};
  p11.lines.push_back(envelope_line(q.t, q.a));
  p11.legend = false;
  c.png("fig11_sequence_accel.png",
        {.title = "Fig. 11: θ̈2 − θ̈1 through the 1 -> 6 shift sequence (100 rad/s)",
         .panels = {std::move(p11)}},
        1400, 500);
}

void report_sequence(Context& c, const Sequence& q) {
  const ShiftPlan& plan = q.plan;
  const sim::SimResult& r = q.result;
  std::size_t locks = 0;
  for (const auto& e : r.events) locks += e.locked ? 1 : 0;
  c.report().paragraph(fmt::format(
      "The 1 -> 6 sequence at a constant 100 rad/s ({:.2f} rpm), shifts at {} s, output at "
      "{:g} Hz: {} CVODE steps, {} clutch stick/slip events ({} lock-ups). Fig. 11 draws the "
      "min/max envelope of θ̈2 − θ̈1 (fig11_sequence.csv holds every sample).",
      plan.rpm, fmt::join(plan.times, ", "), plan.fs, r.stats.steps, r.events.size(), locks));
  c.report().figure("fig11_sequence_accel.png", "Fig. 11: θ̈2 − θ̈1 through the sequence");
}

/// Fig. 12: the 2 -> 3 shift's window, analysed by the STFT, plain and noise-assisted EMD and
/// the order-masked EMD.
struct ShiftMaps {
  double ts = 0.0;             ///< the 2 -> 3 shift's start, s
  std::size_t i0 = 0, i1 = 0;  ///< the window [i0, i1) of the sequence's samples
  Grid g;
  double f2 = 0.0, f4 = 0.0;  ///< engine orders 2 and 4, Hz
  std::size_t members = 0;
  std::vector<TimeFrequency> maps;  ///< STFT, EMD, EEMD, ICEEMDAN, order-masked EMD
};

ShiftMaps analyse_shift(Context& c, const Sequence& q) {
  const ShiftPlan& plan = q.plan;
  const std::vector<double>& t = q.t;
  ShiftMaps s;
  // From 3 s before the shift's start to 4 s after (quick: 1 s / 1.4 s).
  s.ts = plan.times[1];
  const double w0 = s.ts - c.duration(3.0, 0.5), w1 = s.ts + c.duration(4.0, 1.0);
  std::size_t i0 = 0, i1 = t.size();
  while (i0 < t.size() && t[i0] < w0) ++i0;
  while (i1 > i0 && t[i1 - 1] > w1) --i1;
  s.i0 = i0;
  s.i1 = i1;
  const std::vector<double> x(q.a.begin() + static_cast<std::ptrdiff_t>(i0),
                              q.a.begin() + static_cast<std::ptrdiff_t>(i1));
  s.g = Grid{.fs = plan.fs,
             .t0 = t[i0],
             .frame = 512,
             .hop = 64,
             .fmax = 200.0,
             .band_lo = 10.0,
             .band_hi = 200.0};
  s.f2 = 2.0 * plan.rpm / 60.0;
  s.f4 = 4.0 * plan.rpm / 60.0;

  s.maps.push_back(stft_analysis(x, s.g));
  c.progress(0.45);
  s.members = c.options().quick ? 10 : 100;
  struct Method {
    const char* name;
    const char* label;
  };
  const Method methods[] = {
      {"emd", "HHT, EMD"}, {"eemd", "HHT, EEMD"}, {"iceemdan", "HHT, ICEEMDAN"}};
  for (std::size_t m = 0; m < std::size(methods); ++m) {
    EmdArgs e;
    e.method = methods[m].name;
    e.ensemble = s.members;
    e.noise = 0.2;
    e.seed = c.options().seed;
    e.threads = c.options().threads;
    s.maps.push_back(hht_analysis(x, s.g, e, methods[m].label));
    c.progress(0.45 + 0.5 * static_cast<double>(m + 1) / static_cast<double>(std::size(methods)));
  }
  // The order-masked HHT: masks that follow orders 4 and 2 along the simulated engine speed
  // (`sift emd --mask orders:4,2 --rpm-column rpm`).
  const std::vector<double> rpm(q.rpm.begin() + static_cast<std::ptrdiff_t>(i0),
                                q.rpm.begin() + static_cast<std::ptrdiff_t>(i1));
  EmdArgs masked;
  masked.mask = "orders:4,2";
  // The instantaneous frequency needs no STFT-sized bins: 0.25 Hz.
  Grid fine = s.g;
  fine.hht_bin_hz = 0.25;
  s.maps.push_back(hht_analysis(x, fine, masked, "HHT, order-masked EMD (orders 4, 2)", rpm));
  return s;
}

void write_shift_tracks(Context& c, const ShiftMaps& s) {
  for (const auto& m : s.maps) {
    io::Table tr{.names = {"time_s", "freq_hz"}, .columns = {m.track_t, m.track_f}};
    c.csv("fig12_track_" + slug(m.label) + ".csv", tr);
  }
}

void draw_shift_maps(Context& c, const ShiftMaps& s) {
  std::vector<plot::Panel> panels;
  for (const auto& m : s.maps) {
    plot::Panel pm =
        map_panel(m, m.imfs > 0 ? fmt::format("{} ({} IMFs)", m.label, m.imfs) : m.label);
    pm.x.label = "time (s)";
    for (const double f : {s.f2, s.f4})
      pm.lines.push_back({.x = {m.times.front(), m.times.back()},
                          .y = {f, f},
                          .color = plot::Color{1, 1, 1, 0.6},
                          .width = 1.0,
                          .dashed = true});
    panels.push_back(std::move(pm));
  }
  c.png("fig12_shift23_hht_stft.png",
        {.title = fmt::format("Fig. 12: the 2 -> 3 shift (starts {:g} s), θ̈2 − θ̈1; dashed: "
                              "orders 2 and 4",
                              s.ts),
         .panels = std::move(panels),
         .columns = 2,
         .share_x = true,
         .share_y = true},
        1400, 1200);
}

/// The two-tone explanation, from the STFT's own spectrum: amplitude ratio r of order 4 to
/// order 2 in the response, and the instantaneous frequency of one IMF holding both, which
/// swings between f2 - (f4 - f2) r/(1 - r) and f2 + (f4 - f2) r/(1 + r), dwelling at the top.
struct TwoTones {
  double ratio = 0.0, top = 0.0, bottom = 0.0;
};

TwoTones two_tones(const ShiftMaps& s) {
  const TimeFrequency& st = s.maps.front();
  const auto power_at = [&](double f) {
    std::size_t b = 0;
    for (std::size_t i = 0; i < st.freqs.size(); ++i)
      if (std::abs(st.freqs[i] - f) < std::abs(st.freqs[b] - f)) b = i;
    double best = 0.0;
    for (std::size_t i = b > 0 ? b - 1 : 0; i <= std::min(b + 1, st.freqs.size() - 1); ++i)
      best = std::max(best, st.marginal[i]);
    return best;
  };
  TwoTones w;
  w.ratio = std::sqrt(power_at(s.f4) / power_at(s.f2));
  w.top = s.f2 + (s.f4 - s.f2) * w.ratio / (1.0 + w.ratio);
  w.bottom = w.ratio < 1.0 ? s.f2 - (s.f4 - s.f2) * w.ratio / (1.0 - w.ratio)
                           : std::numeric_limits<double>::quiet_NaN();
  return w;
}

void report_shift(Context& c, const Sequence& q, const ShiftMaps& s) {
  const Grid& g = s.g;
  std::vector<std::vector<std::string>> rows;
  nlohmann::json jm = nlohmann::json::array();
  for (const auto& m : s.maps) {
    const double mode = track_mode(m.track_f, 0.5);
    const std::vector<double> peaks = strongest_peaks(m.freqs, m.marginal, g.band_lo, g.band_hi, 2);
    rows.push_back({m.label, num(mode, 1), freqs_text(peaks),
                    num(percentile(m.track_f, 10), 1) + " – " + num(percentile(m.track_f, 90), 1)});
    jm.push_back({{"method", m.label},
                  {"track_mode_hz", mode},
                  {"marginal_peaks_hz", peaks},
                  {"track_p10_hz", percentile(m.track_f, 10)},
                  {"track_p90_hz", percentile(m.track_f, 90)}});
    if (!m.order_deviation.empty())
      jm.back()["imf_if_median_deviation_from_order"] = m.order_deviation;
  }
  c.results()["shift_2_3"] = jm;
  c.results()["order2_hz"] = s.f2;
  c.results()["order4_hz"] = s.f4;

  auto& rep = c.report();
  rep.paragraph(fmt::format(
      "Fig. 12 analyses θ̈2 − θ̈1 from {:.1f} s to {:.1f} s (the 2 -> 3 shift starts at {:g} s and "
      "lasts {:g} s). Engine orders 2 and 4 at {:.2f} rpm are {:.2f} Hz and {:.2f} Hz; the paper "
      "reports 32 Hz and 64 Hz. Every map has bins of {:.2f} Hz and steps of {:g} ms; the "
      "dominant track is the strongest bin in {:g}-{:g} Hz per step (no continuity penalty). "
      "Noise-assisted methods: {} members, noise 0.2·std, seed {}.",
      q.t[s.i0], q.t[s.i1 - 1], s.ts, sim::dual_clutch::shift_duration(c.params()), q.plan.rpm,
      s.f2, s.f4, q.plan.fs / static_cast<double>(g.frame),
      1000.0 * static_cast<double>(g.hop) / q.plan.fs, g.band_lo, g.band_hi, s.members,
      c.options().seed));
  rep.table({"method", "track's most frequent value (Hz)", "two strongest marginal peaks (Hz)",
             "track 10th–90th percentile (Hz)"},
            rows);
  const TwoTones w = two_tones(s);
  c.results()["response_amplitude_ratio_order4_to_order2"] = w.ratio;
  c.results()["mixed_imf_if_top_hz"] = w.top;
  rep.paragraph(fmt::format(
      "Read the table this way: the STFT resolves both orders; its track sits on order 2 and its "
      "spectrum peaks at both. In this response order 4 has {:.2f} times the amplitude of order "
      "2 (from the STFT), so the two are an octave apart with very unequal amplitudes, where EMD "
      "does not separate them (Rilling and Flandrin 2008): they share an IMF whose instantaneous "
      "frequency swings between {:.1f} Hz and {:.1f} Hz and dwells near the top, where its "
      "amplitude is largest. The HHT tracks above sit at {:.1f} Hz (EMD), against the {:.1f} Hz "
      "that the two-tone formula predicts; adding noise (EEMD, ICEEMDAN) does not split the "
      "pair. So the paper's \"32 Hz and 64 Hz\" is what the STFT shows; the plain HHT shows a "
      "dominant frequency biased upwards from order 2 and order 4 at most as a shoulder.",
      w.ratio, w.bottom, w.top, track_mode(s.maps[1].track_f, 0.5), w.top));
  const TimeFrequency& om = s.maps.back();
  const std::vector<double> mp = strongest_peaks(om.freqs, om.marginal, g.band_lo, g.band_hi, 2);
  rep.paragraph(fmt::format(
      "The order-masked HHT (last row and panel: masks that follow orders 4 and 2 along the "
      "simulated engine speed, Sift's adaptive mask rule, docs/conventions-emd.md; bins of "
      "0.25 Hz) gives one IMF per order. Its marginal spectrum peaks at {} Hz, against {:.2f} and "
      "{:.2f} Hz for orders 2 "
      "and 4, and the median distance of each IMF's instantaneous frequency from its order line "
      "is {} (order 4) and {} (order 2): the HHT now reads what the STFT reads, with the time "
      "resolution of the instantaneous frequency.",
      freqs_text(mp), s.f2, s.f4,
      om.order_deviation.size() > 0 ? fmt::format("{:.2f} %", 100.0 * om.order_deviation[0]) : "—",
      om.order_deviation.size() > 1 ? fmt::format("{:.2f} %", 100.0 * om.order_deviation[1])
                                    : "—"));
  rep.figure("fig12_shift23_hht_stft.png", "Fig. 12: STFT and Hilbert spectra of the 2 -> 3 shift");
}

}  // namespace

void shift_stage(Context& c) {
  const Sequence q = run_sequence(c);
  write_sequence(c, q);
  const ShiftMaps s = analyse_shift(c, q);
  write_shift_tracks(c, s);
  draw_shift_maps(c, s);
  report_sequence(c, q);
  report_shift(c, q, s);
  c.progress(1.0);
}

}  // namespace sift::cli::study
