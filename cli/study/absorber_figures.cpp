// SPDX-License-Identifier: GPL-2.0-or-later
// The absorber study's figures (absorber_study.hpp), drawn from the computed AbsorberStudy:
// the three schemes of each case (Fig. 20, 22, 23), Fig. 17 with the physical and with the
// paper-literal phase, and the transient natural frequencies (Fig. 18/19).
#include <fmt/core.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "sift/plot/figure.hpp"
#include "study/absorber_study.hpp"
#include "study/analysis.hpp"
#include "study/study.hpp"

namespace sift::cli::study::absorber {

namespace {

plot::Line envelope_polyline(const Envelope& e, plot::Color color, std::string label) {
  plot::Line l = envelope_line(e);
  l.color = color;
  l.label = std::move(label);
  return l;
}

constexpr plot::Color kGrey{0.45, 0.45, 0.45, 0.85};
constexpr plot::Color kBlue{0.000, 0.447, 0.698, 0.85};
constexpr plot::Color kVermillion{0.835, 0.369, 0.000, 0.85};
constexpr plot::Color kGreen{0.000, 0.620, 0.451, 0.9};
constexpr plot::Color kOrange{0.902, 0.624, 0.000, 1.0};
constexpr plot::Color kPurple{0.800, 0.475, 0.655, 1.0};

plot::Color color_of(Scheme s) {
  switch (s) {
    case Scheme::none:
      return kGrey;
    case Scheme::follow:
    case Scheme::band:
      return kVermillion;
    case Scheme::modified:
    case Scheme::band_modified:
      return kGreen;
  }
  return kGrey;
}

// ---- Per case ----

/// The largest |twist| of any scheme's envelope, with a 5 % margin: one y range for a case.
double envelope_range(const CaseResult& r) {
  double ymax = 0.0;
  for (const Scheme s : kSchemes) {
    const Envelope& e = r.schemes.at(s).envelope;
    for (std::size_t i = 0; i < e.t.size(); ++i)
      ymax = std::max({ymax, std::abs(e.lo[i]), std::abs(e.hi[i])});
  }
  return ymax * 1.05;
}

/// One scheme's envelope of the measured twist.
plot::Panel trace_panel(const AbsorberStudy& st, const CaseResult& r, Scheme s,
                        const std::string& title, double ymax) {
  const Case& k = r.spec;
  plot::Panel p{.title = title,
                .x = {.label = "time (s)"},
                .y = {.label = fmt::format("{} (rad)", k.measured), .min = -ymax, .max = ymax},
                .legend = false};
  p.lines.push_back(envelope_polyline(r.schemes.at(s).envelope, color_of(s),
                                      label_of(s, st.settings.order, k.gear)));
  return p;
}

/// RMS against time of no absorber and schemes `a` and `b`.
plot::Panel rms_panel(const AbsorberStudy& st, const CaseResult& r, Scheme a, Scheme b,
                      const std::string& title) {
  plot::Panel p{.title = title,
                .x = {.label = "time (s)"},
                .y = {.label = fmt::format("RMS over {:g} s (rad)", st.settings.window_s),
                      .scale = plot::AxisScale::log}};
  for (const Scheme s : {Scheme::none, a, b}) {
    const Windows& w = r.schemes.at(s).windows;
    p.lines.push_back({.x = w.centre,
                       .y = w.rms,
                       .color = color_of(s),
                       .width = 2.0,
                       .label = label_of(s, st.settings.order, r.spec.gear)});
  }
  return p;
}

/// Envelopes (none / following / modified) and RMS against time, physical on the left, the
/// paper's band on the right.
plot::Figure three_schemes_figure(const AbsorberStudy& st, const CaseResult& r, double ymax) {
  const Case& k = r.spec;
  const double order = st.settings.order;
  plot::Figure fig{.title = fmt::format("{}: gear {}, absorber at {} — {} (mean removed)", k.figure,
                                        k.gear, k.node, k.measured),
                   .columns = 2,
                   .share_x = true};
  fig.panels.push_back(trace_panel(st, r, Scheme::none, "no absorber", ymax));
  fig.panels.push_back(trace_panel(st, r, Scheme::none, "no absorber", ymax));
  for (const Scheme s : {Scheme::follow, Scheme::band, Scheme::modified, Scheme::band_modified})
    fig.panels.push_back(trace_panel(st, r, s, label_of(s, order, k.gear), ymax));
  fig.panels.push_back(rms_panel(st, r, Scheme::follow, Scheme::modified, "(a) physical: RMS"));
  fig.panels.push_back(
      rms_panel(st, r, Scheme::band, Scheme::band_modified, "(b) Table 4 band: RMS"));
  return fig;
}

/// Fig. 17: no absorber against 100 % following, overlaid.
plot::Figure fig17_figure(const AbsorberStudy& st, const CaseResult& r, double ymax) {
  const Case& k = r.spec;
  const auto overlay = [&](Scheme s, const std::string& title) {
    plot::Panel p{.title = title,
                  .x = {.label = "time (s)"},
                  .y = {.label = fmt::format("{} (rad)", k.measured), .min = -ymax, .max = ymax}};
    p.lines.push_back(envelope_polyline(r.schemes.at(Scheme::none).envelope, kGrey, "no absorber"));
    p.lines.push_back(envelope_polyline(r.schemes.at(s).envelope,
                                        plot::Color{0.835, 0.369, 0.0, 0.6},
                                        label_of(s, st.settings.order, k.gear)));
    return p;
  };
  plot::Figure fig{.title = "Fig. 17: θ2 − θ1, 2nd gear, absorber at J1: none vs 100 % following",
                   .share_x = true};
  fig.panels.push_back(overlay(Scheme::follow, "(a) physical: following order 2"));
  fig.panels.push_back(overlay(Scheme::band, "(b) following the Table 4 band"));
  return fig;
}

// ---- Fig. 18/19 ----

/// Natural frequencies against time of case A with scheme `s`, the absorber branch, the
/// excitation lines, the absorber's tuning and the coupling points.
plot::Panel transient_panel(const AbsorberStudy& st, Scheme s, bool band) {
  const Transients& trs = st.transients;
  const Transient& t = trs.of.at({"g2_J1", s});
  const double order = st.settings.order;
  plot::Panel p{.title = label_of(s, order, 2),
                .x = {.label = "time (s)"},
                .y = {.label = "frequency (Hz)", .min = 0.0, .max = 650.0}};
  for (Eigen::Index j = 0; j < t.tf.frequency.cols(); ++j)
    p.lines.push_back(
        {.x = trs.time,
         .y = std::vector<double>(t.tf.frequency.col(j).data(),
                                  t.tf.frequency.col(j).data() + t.tf.frequency.rows()),
         .color = plot::Color{0.2, 0.2, 0.2, 1.0},
         .width = 1.0,
         .label = j == 0 ? "natural frequencies" : ""});
  p.lines.push_back({.x = trs.time,
                     .y = t.branch_hz,
                     .color = kVermillion,
                     .width = 3.0,
                     .label = "absorber branch f_A (most absorber energy)"});
  for (const double o : st.settings.orders) {
    std::vector<double> f;
    for (const double r : trs.rpm) f.push_back(o * r / 60.0);
    p.lines.push_back({.x = trs.time,
                       .y = f,
                       .color = o == order ? kBlue : kGreen,
                       .width = 2.0,
                       .label = fmt::format("excitation order {:g}", o)});
  }
  if (band) {
    p.lines.push_back({.x = {0.0, st.settings.duration},
                       .y = {band_lo(2), band_hi(2)},
                       .color = kOrange,
                       .width = 2.0,
                       .dashed = true,
                       .label = "Table 4 band (paper's excitation)"});
  }
  p.lines.push_back({.x = trs.time,
                     .y = t.tuning_hz,
                     .color = kPurple,
                     .width = 2.0,
                     .dashed = true,
                     .label = "absorber tuning f = sqrt(k_A/J_A)/2π"});
  plot::Markers m{
      .color = plot::Color{0.8, 0.0, 0.0, 1.0}, .size = 11.0, .label = "coupling points"};
  for (std::size_t i = 0; i < t.couplings.size(); ++i) {
    m.x.push_back(t.couplings[i].time);
    m.y.push_back(t.couplings[i].frequency);
    m.texts.push_back(fmt::format("{:.1f} s", t.couplings[i].time));
  }
  if (!m.x.empty()) p.markers.push_back(std::move(m));
  return p;
}

plot::Figure transient_figure(const AbsorberStudy& st, Scheme phys, Scheme band,
                              const std::string& title) {
  plot::Figure fig{.title = title, .columns = 2, .share_y = true};
  fig.panels.push_back(transient_panel(st, phys, false));
  fig.panels.push_back(transient_panel(st, band, true));
  return fig;
}

}  // namespace

void write_case_figures(Context& c, const AbsorberStudy& st, const CaseResult& r) {
  const double ymax = envelope_range(r);
  c.png(three_schemes_file(r.spec), three_schemes_figure(st, r, ymax), 1500, 1300);
  if (is_case_a(r.spec)) c.png(kFig17FollowingFile, fig17_figure(st, r, ymax), 1400, 900);
}

void write_literal_figure(Context& c, const AbsorberStudy& st) {
  plot::Panel p{.title = "θ2 − θ1, RMS per window, Eq. 13 as printed (paper-literal phase)",
                .x = {.label = "time (s)"},
                .y = {.label = fmt::format("RMS over {:g} s (rad)", st.settings.window_s),
                      .scale = plot::AxisScale::log}};
  for (const Scheme s : {Scheme::none, Scheme::band, Scheme::band_modified}) {
    const Windows& w = st.literal.schemes.at(s).windows;
    p.lines.push_back({.x = w.centre,
                       .y = w.rms,
                       .color = color_of(s),
                       .width = 2.0,
                       .label = label_of(s, st.settings.order, kCases[0].gear)});
  }
  c.png(kFig17LiteralFile, plot::Figure{.panels = {std::move(p)}}, 1200, 600);
}

void write_transient_figures(Context& c, const AbsorberStudy& st) {
  c.png(kFig18File,
        transient_figure(
            st, Scheme::follow, Scheme::band,
            "Fig. 18: natural frequencies with the absorber at J1, 2nd gear, 100 % following"),
        1500, 800);
  c.png(kFig19File,
        transient_figure(
            st, Scheme::modified, Scheme::band_modified,
            "Fig. 19: natural frequencies with the absorber at J1, 2nd gear, modified scheme"),
        1500, 800);
}

}  // namespace sift::cli::study::absorber
