// SPDX-License-Identifier: GPL-2.0-or-later
// Study stage `modes`: Table 2 (natural frequencies and damping ratios) for both inertia
// variants and every gear, the mode shapes of Fig. 2 and the eigenvalue sensitivities of
// Fig. 3-8, each beside what the paper prints or says.
#include <fmt/core.h>
#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "sift/sim/modes.hpp"
#include "study/study.hpp"

namespace sift::cli::study {

namespace {

namespace dual_clutch = sim::dual_clutch;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Table 2 as printed (3rd gear): frequency (Hz) and damping ratio (%) per mode; the damping
/// column is read as belonging to modes 2..6 (mode 1 is the rigid rotation; the print shifts
/// the column by one row, see docs/reproduction.md).
constexpr double kPaperFrequency[6] = {0.00, 1.60, 33.21, 84.20, 356.81, 522.57};
constexpr double kPaperDamping[6] = {kNaN, 12.50, 22.03, 3.12, 0.12, 0.00};
/// Section 2.2: the inertias each mode is "mainly affected" by (paper numbering J1..J6).
const char* const kPaperSensitive[6] = {"J5", "J1, J2", "J1", "J4, J3", "J3", "J4"};

/// The six DOFs of Eq. 1 as the paper numbers them, and the network node that is each DOF's
/// master (factor 1), whose inertia sensitivity is therefore dλ/dM_nn of the reduced model.
constexpr const char* kPaperDof[6] = {"J1", "J2", "J3", "J4", "J5", "J6"};

struct GearModes {
  int gear = 0;
  sim::InertiaVariant variant{};
  sim::Network net;
  sim::LinearModel lin;
  std::vector<sim::Mode> modes;
};

GearModes gear_modes(const dual_clutch::Parameters& p, int gear, sim::InertiaVariant v) {
  GearModes g{.gear = gear,
              .variant = v,
              .net = dual_clutch::gear_network(p, gear),
              .lin = {},
              .modes = {}};
  g.lin = sim::assemble(g.net, {.variant = v});
  g.modes = sim::modes(g.lin);
  return g;
}

/// Column of each of the six DOFs' master node in Network::nodes (factor 1 onto that DOF).
std::vector<std::size_t> master_nodes(const GearModes& g) {
  std::vector<std::size_t> cols;
  for (std::size_t d = 0; d < g.lin.dofs.size(); ++d) {
    for (std::size_t n = 0; n < g.net.nodes.size(); ++n) {
      if (g.lin.nodes[n].dof == d && std::abs(g.lin.nodes[n].factor - 1.0) < 1e-12 &&
          g.net.nodes[n].name == g.lin.dofs[d]) {
        cols.push_back(n);
        break;
      }
    }
  }
  return cols;
}

plot::Figure mode_shape_figure(const GearModes& g) {
  std::vector<plot::Panel> panels;
  std::vector<double> x;
  for (std::size_t d = 0; d < g.lin.dofs.size(); ++d) x.push_back(static_cast<double>(d + 1));
  for (std::size_t k = 0; k < g.modes.size(); ++k) {
    const auto& m = g.modes[k];
    std::vector<double> re, im;
    for (Eigen::Index d = 0; d < m.shape.size(); ++d) {
      re.push_back(m.shape(d).real());
      im.push_back(m.shape(d).imag());
    }
    plot::Panel p{.title = fmt::format("mode {}: {:.2f} Hz", k + 1, m.frequency),
                  .x = {.label = "DOF (1 = J1 engine ... 6 = J6 vehicle)", .min = 0.5, .max = 6.5},
                  .y = {.label = "shape", .min = -1.1, .max = 1.1}};
    p.lines.push_back({.x = x, .y = re, .width = 2.0, .label = "real"});
    p.lines.push_back({.x = x, .y = im, .width = 1.0, .dashed = true, .label = "imaginary"});
    p.markers.push_back({.x = x, .y = re, .size = 6.0});
    p.legend = k == 0;
    panels.push_back(std::move(p));
  }
  plot::Figure fig{.title = fmt::format("Fig. 2: mode shapes, gear {} ({} variant)", g.gear,
                                        sim::to_string(g.variant)),
                   .panels = std::move(panels),
                   .columns = 3};
  return fig;
}

/// Fig. 3-8: per mode, d f_r / d J_n (Hz per kg m^2) for the six DOF inertias, drawn as stems.
plot::Figure sensitivity_figure(const GearModes& g, const Eigen::MatrixXcd& d,
                                const std::vector<std::size_t>& cols) {
  std::vector<plot::Panel> panels;
  for (std::size_t k = 0; k < g.modes.size(); ++k) {
    plot::Panel p{
        .title = fmt::format("Fig. {}: mode {} ({:.1f} Hz)", k + 3, k + 1, g.modes[k].frequency),
        .x = {.label = "inertia J_n", .min = 0.5, .max = 6.5},
        .y = {.label = "df/dJ (Hz per kg m^2)"}};
    plot::Markers heads{.size = 7.0};
    for (std::size_t n = 0; n < cols.size(); ++n) {
      const double v = d(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(cols[n])).imag() /
                       (2.0 * std::numbers::pi);
      const double xn = static_cast<double>(n + 1);
      p.lines.push_back(
          {.x = {xn, xn}, .y = {0.0, v}, .color = plot::Color{0.2, 0.3, 0.7}, .width = 4.0});
      heads.x.push_back(xn);
      heads.y.push_back(v);
      heads.texts.push_back(kPaperDof[n]);
    }
    heads.color = plot::Color{0.2, 0.3, 0.7};
    p.markers.push_back(std::move(heads));
    p.lines.push_back(
        {.x = {0.5, 6.5}, .y = {0.0, 0.0}, .color = plot::Color{0.4, 0.4, 0.4}, .width = 1.0});
    p.legend = false;
    panels.push_back(std::move(p));
  }
  return {.title = fmt::format("Fig. 3-8: eigenvalue sensitivities, gear {} ({} variant)", g.gear,
                               sim::to_string(g.variant)),
          .panels = std::move(panels),
          .columns = 3};
}

/// The three DOF inertias with the largest |dλ/dJ_n| (or normalised |J_n dλ/dJ_n|), each with
/// its size relative to the largest: "J1 (1.00), J2 (0.68), J3 (0.52)".
std::string dominant_inertias(const GearModes& g, const Eigen::MatrixXcd& d,
                              const std::vector<std::size_t>& cols, std::size_t mode,
                              bool normalised) {
  std::vector<std::pair<double, std::size_t>> s;
  for (std::size_t n = 0; n < cols.size(); ++n) {
    const auto i = static_cast<Eigen::Index>(n);
    const double j = normalised ? g.lin.M(i, i) : 1.0;
    s.emplace_back(
        j * std::abs(d(static_cast<Eigen::Index>(mode), static_cast<Eigen::Index>(cols[n]))), n);
  }
  std::sort(s.begin(), s.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  if (s.empty() || !(s.front().first > 0.0)) return "none (rigid: dλ/dJ = 0)";
  std::string out;
  for (std::size_t k = 0; k < std::min<std::size_t>(3, s.size()); ++k) {
    out += fmt::format("{}{} ({:.2f})", out.empty() ? "" : ", ", kPaperDof[s[k].second],
                       s[k].first / s.front().first);
  }
  return out;
}

/// What the stage computes: Table 2 for both variants and every gear, and the 3rd-gear
/// sensitivities of both variants.
struct ModesResult {
  io::Table table2;                 ///< table2_modes.csv
  nlohmann::json table2_json;       ///< results()["table2"]: per variant, per gear
  std::vector<GearModes> third;     ///< 3rd gear: paper variant, then consistent
  std::vector<std::size_t> cols;    ///< the six DOFs' master nodes
  std::vector<Eigen::MatrixXcd> d;  ///< dλ/dJ for third[0] and third[1]
  io::Table sensitivities;          ///< sensitivities.csv
};

ModesResult compute_modes(const dual_clutch::Parameters& p) {
  const int gears = static_cast<int>(p.gears.size());
  ModesResult out;
  io::Table& t = out.table2;
  t = {.names = {"variant", "gear", "mode", "frequency_hz", "damping_paper_pct", "damping_pct",
                 "re_lambda", "im_lambda"},
       .columns = std::vector<std::vector<double>>(8)};
  out.table2_json = nlohmann::json::object();
  for (const auto v : {sim::InertiaVariant::paper, sim::InertiaVariant::consistent}) {
    nlohmann::json jv = nlohmann::json::array();
    for (int gear = 1; gear <= gears; ++gear) {
      GearModes g = gear_modes(p, gear, v);
      nlohmann::json jg = {{"gear", gear},
                           {"frequency_hz", nlohmann::json::array()},
                           {"damping_paper_pct", nlohmann::json::array()}};
      for (std::size_t k = 0; k < g.modes.size(); ++k) {
        const auto& m = g.modes[k];
        const double zp = m.rigid ? kNaN : 100.0 * m.damping_paper;
        const std::vector<double> row{v == sim::InertiaVariant::paper ? 1.0 : 0.0,
                                      static_cast<double>(gear),
                                      static_cast<double>(k + 1),
                                      m.frequency,
                                      zp,
                                      100.0 * m.damping,
                                      m.eigenvalue.real(),
                                      m.eigenvalue.imag()};
        for (std::size_t i = 0; i < row.size(); ++i) t.columns[i].push_back(row[i]);
        jg["frequency_hz"].push_back(m.frequency);
        jg["damping_paper_pct"].push_back(std::isfinite(zp) ? nlohmann::json(zp)
                                                            : nlohmann::json());
      }
      jv.push_back(std::move(jg));
      if (gear == 3) out.third.push_back(std::move(g));
    }
    out.table2_json[sim::to_string(v)] = std::move(jv);
  }

  out.cols = master_nodes(out.third[0]);
  if (out.cols.size() != 6)
    throw std::logic_error("modes stage: expected six master nodes (J1 J2 J3B J4 J5B J6)");
  io::Table& s = out.sensitivities;
  s = {.names = {"variant", "mode", "frequency_hz"}, .columns = {}};
  for (const char* n : kPaperDof) {
    s.names.push_back(fmt::format("df_dJ_{}_hz_per_kgm2", n));
    s.names.push_back(fmt::format("dzeta_paper_dJ_{}", n));
  }
  s.columns.resize(s.names.size());
  for (const GearModes& gm : out.third) {
    out.d.push_back(sim::inertia_sensitivities(gm.net, gm.lin, gm.modes, gm.variant));
    const Eigen::MatrixXcd& d = out.d.back();
    for (std::size_t k = 0; k < gm.modes.size(); ++k) {
      std::size_t i = 0;
      s.columns[i++].push_back(gm.variant == sim::InertiaVariant::paper ? 1.0 : 0.0);
      s.columns[i++].push_back(static_cast<double>(k + 1));
      s.columns[i++].push_back(gm.modes[k].frequency);
      const std::complex<double> lam = gm.modes[k].eigenvalue;
      for (const std::size_t col : out.cols) {
        const std::complex<double> dl =
            d(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(col));
        s.columns[i++].push_back(dl.imag() / (2.0 * std::numbers::pi));
        // ζ = −Re λ / Im λ  ⇒  dζ = (−Re dλ · Im λ + Re λ · Im dλ) / (Im λ)²
        s.columns[i++].push_back(lam.imag() > 0.0
                                     ? (-dl.real() * lam.imag() + lam.real() * dl.imag()) /
                                           (lam.imag() * lam.imag())
                                     : 0.0);
      }
    }
  }
  return out;
}

/// Table 2 beside the print, and the per-gear frequencies.
void report_table2(Context& c, const ModesResult& m, int gears) {
  auto& r = c.report();
  r.paragraph(
      "Table 2 of the paper is the 3rd gear. Sift's `paper` variant uses the printed "
      "J5eff = J5B + i2·J5A + i3²·J5C; the `consistent` variant (Sift's default) uses i2² as the "
      "kinematics require (docs/model.md). Damping is the paper's −Re(λ)/Im(λ); the usual "
      "−Re(λ)/|λ| is in table2_modes.csv.");
  std::vector<std::vector<std::string>> rows;
  double worst_f = 0.0, worst_z = 0.0;
  const auto& third = m.third;
  for (std::size_t k = 0; k < 6 && k < third[0].modes.size(); ++k) {
    const auto& mp = third[0].modes[k];
    const auto& mc = third[1].modes[k];
    const double zp = mp.rigid ? kNaN : 100.0 * mp.damping_paper;
    const double zc = mc.rigid ? kNaN : 100.0 * mc.damping_paper;
    if (k >= 2) worst_f = std::max(worst_f, std::abs(mp.frequency / kPaperFrequency[k] - 1.0));
    if (k >= 1 && k <= 4) worst_z = std::max(worst_z, std::abs(zp - kPaperDamping[k]));
    rows.push_back({fmt::format("{}", k + 1), num(kPaperFrequency[k], 2), num(mp.frequency, 3),
                    num(mc.frequency, 3), num(kPaperDamping[k], 2), num(zp, 3), num(zc, 3)});
  }
  r.table({"mode", "paper f (Hz)", "Sift paper-variant f", "Sift consistent f", "paper ζ (%)",
           "Sift paper-variant ζ", "Sift consistent ζ"},
          rows);
  r.paragraph(fmt::format(
      "Paper variant against the print: modes 3-6 within {:.3f} % (worst), damping ratios of modes "
      "2-5 within {:.3f} points (worst). Mode 2 comes out {:.3f} Hz against the printed 1.60, and "
      "mode 6's damping {:.3f} % against the printed 0.00 (a two-decimal rounding of a small "
      "number is 0.00 only below 0.005 %, so the print is not a rounding of this model).",
      100.0 * worst_f, worst_z, third[0].modes[1].frequency,
      100.0 * third[0].modes[5].damping_paper));
  c.results()["table2_paper_variant_worst_frequency_error_pct"] = 100.0 * worst_f;
  c.results()["table2_paper_variant_worst_damping_error_points"] = worst_z;

  std::vector<std::vector<std::string>> pg;
  for (int gear = 1; gear <= gears; ++gear) {
    for (const auto v : {sim::InertiaVariant::paper, sim::InertiaVariant::consistent}) {
      std::vector<std::string> row{fmt::format("{}", gear), sim::to_string(v)};
      const auto& f =
          m.table2_json[sim::to_string(v)][static_cast<std::size_t>(gear - 1)]["frequency_hz"];
      for (std::size_t k = 1; k < f.size(); ++k) row.push_back(num(f[k].get<double>(), 2));
      pg.push_back(std::move(row));
    }
  }
  r.paragraph("Natural frequencies (Hz) of modes 2-6 in every gear, both variants:");
  r.table({"gear", "variant", "f2", "f3", "f4", "f5", "f6"}, pg);
}

/// The sensitivity ranking beside the paper's "mainly affected by".
void report_sensitivities(Context& c, const ModesResult& m) {
  const GearModes& g = m.third[0];
  std::vector<std::vector<std::string>> srows;
  for (std::size_t k = 0; k < g.modes.size(); ++k) {
    srows.push_back({fmt::format("{}", k + 1), num(g.modes[k].frequency, 2), kPaperSensitive[k],
                     dominant_inertias(g, m.d[0], m.cols, k, false),
                     dominant_inertias(g, m.d[0], m.cols, k, true)});
  }
  auto& r = c.report();
  r.paragraph(
      "Eigenvalue sensitivities dλ_r/dJ_n (3rd gear, paper variant) from the eigenvectors, "
      "checked against finite differences in the tests. J_n are the six DOF inertias of Eq. 1 "
      "(for J3 and J5 the equivalent inertia of the reduced model). The table ranks the three "
      "strongest, each relative to the first, by |dλ/dJ| and by the normalised |J dλ/dJ| that "
      "compares inertias of different size:");
  r.table({"mode", "f (Hz)", "paper: mainly affected by", "Sift, by size of dλ/dJ",
           "Sift, by size of J·dλ/dJ"},
          srows);
  r.paragraph(
      "By |dλ/dJ| the strongest inertia of modes 2-6 is the one the paper names first. Mode 1 is "
      "the rigid rotation (λ = 0): its "
      "sensitivity to every inertia is exactly zero, so the paper's \"1st order mainly affected "
      "by J5\" cannot come from this model (a rigid-body mode has no frequency to shift).");
  r.figure("fig03-08_sensitivities.png", "Fig. 3-8: df/dJ per mode, 3rd gear, paper variant");
  nlohmann::json js = nlohmann::json::array();
  for (const auto& row : srows)
    js.push_back({{"mode", row[0]}, {"paper", row[2]}, {"sift", row[3]}});
  c.results()["sensitivity_dominant_inertias"] = js;
}

}  // namespace

void modes_stage(Context& c) {
  const int gears = static_cast<int>(c.params().gears.size());
  const ModesResult m = compute_modes(c.params());
  c.csv("table2_modes.csv", m.table2, {{"variant", "1 = paper, 0 = consistent"}});
  c.results()["table2"] = m.table2_json;
  c.progress(0.3);
  report_table2(c, m, gears);

  // Fig. 2 and Fig. 3-8, paper variant in 3rd gear (the gear of Table 2).
  c.png("fig02_mode_shapes.png", mode_shape_figure(m.third[0]), 1400, 800);
  c.report().figure("fig02_mode_shapes.png", "Fig. 2: mode shapes, 3rd gear, paper variant");
  c.progress(0.6);
  c.png("fig03-08_sensitivities.png", sensitivity_figure(m.third[0], m.d[0], m.cols), 1400, 800);
  c.csv("sensitivities.csv", m.sensitivities,
        {{"gear", "3"}, {"variant", "1 = paper, 0 = consistent"}});
  report_sensitivities(c, m);
  c.progress(1.0);
}

}  // namespace sift::cli::study
