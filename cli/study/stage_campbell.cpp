// SPDX-License-Identifier: GPL-2.0-or-later
// Study stage `campbell`: Fig. 15, the engine orders against the natural frequencies of every
// gear over 1500-4500 rpm with the crossings marked, and the paper's five resonance points
// (natural frequencies inside a gear's Table 4 band) beside the crossings of the physical
// orders.
#include <fmt/format.h>

#include "pipeline/campbell_diagram.hpp"
#include "study/study.hpp"

namespace sift::cli::study {

namespace {

constexpr double kTable4[6][2] = {{64, 320},  {180, 420}, {320, 560},
                                  {420, 680}, {560, 800}, {680, 960}};

/// Section 4.1's resonance points: (gear, mode, frequency as printed).
struct PaperPoint {
  int point, gear, mode;
  double frequency;
};
constexpr PaperPoint kPaperPoints[] = {
    {1, 1, 4, 84.2}, {2, 2, 5, 356.8}, {3, 3, 5, 356.8}, {4, 3, 6, 522.6}, {5, 4, 6, 522.6}};

/// The crossings of the physical orders with the modes, as a table and in summary.json.
void report_crossings(Context& c, const Campbell& cb, const std::vector<double>& orders) {
  std::vector<std::vector<std::string>> rows;
  nlohmann::json jc = nlohmann::json::array();
  for (const auto& x : cb.crossings) {
    rows.push_back({fmt::format("{}", x.point), fmt::format("{}", x.gear),
                    fmt::format("{:g}", x.order), fmt::format("{}", x.mode), num(x.rpm, 0),
                    num(x.frequency, 1)});
    jc.push_back({{"gear", x.gear},
                  {"order", x.order},
                  {"mode", x.mode},
                  {"rpm", x.rpm},
                  {"frequency_hz", x.frequency}});
  }
  c.results()["crossings"] = jc;
  c.report().paragraph(fmt::format(
      "The engine orders {} at n × rpm/60 against every gear's natural frequencies (paper "
      "variant, no absorber) over 1500-4500 rpm. Where a physical order crosses a mode:",
      fmt::join(orders, " and ")));
  c.report().table({"crossing", "gear", "order", "mode", "rpm", "f (Hz)"}, rows);
}

/// The paper's reading of its five resonance points (a mode inside the gear's Table 4 band)
/// beside Sift's frequencies and crossings.
void report_paper_points(Context& c, const Campbell& cb) {
  std::vector<std::vector<std::string>> prow;
  nlohmann::json jp = nlohmann::json::array();
  for (const auto& pp : kPaperPoints) {
    const auto& f = cb.natural[static_cast<std::size_t>(pp.gear - 1)];
    const int col = pp.mode - cb.first_mode[static_cast<std::size_t>(pp.gear - 1)];
    const double fs = f(0, col);  // without an absorber the frequencies do not depend on rpm
    const bool inside = fs >= kTable4[pp.gear - 1][0] && fs <= kTable4[pp.gear - 1][1];
    bool physical = false;
    for (const auto& x : cb.crossings)
      physical = physical || (x.gear == pp.gear && x.mode == pp.mode);
    prow.push_back({fmt::format("{}", pp.point), fmt::format("{}", pp.gear),
                    fmt::format("{}", pp.mode), num(pp.frequency, 1), num(fs, 1),
                    fmt::format("{:g}–{:g}", kTable4[pp.gear - 1][0], kTable4[pp.gear - 1][1]),
                    inside ? "yes" : "no", physical ? "yes" : "no"});
    jp.push_back({{"point", pp.point},
                  {"gear", pp.gear},
                  {"mode", pp.mode},
                  {"sift_frequency_hz", fs},
                  {"inside_table4_band", inside},
                  {"crossed_by_physical_order", physical}});
  }
  c.results()["paper_points"] = jp;
  auto& rep = c.report();
  rep.paragraph(
      "The paper's five resonance points are natural frequencies inside a gear's Table 4 band "
      "(it quotes the 3rd-gear values for every gear). Sift's frequency of that mode in that "
      "gear, whether it lies inside the band, and whether a physical engine order crosses it:");
  rep.table({"point", "gear", "mode", "paper f (Hz)", "Sift f in that gear", "Table 4 band",
             "inside the band", "crossed by order 2 or 4"},
            prow);
  rep.paragraph(
      "Modes do vary with the gear (the reflected inertias change with i1²): see the per-gear "
      "table of the modes stage. With the physical orders, only the crossings listed in the "
      "first table excite resonances; points built on Table 4's bands inherit that table's "
      "paper-literal excitation (see the sweep stage).");
  rep.figure("fig15_campbell.png", "Fig. 15: Campbell diagram, crossings numbered");
}

}  // namespace

void campbell_stage(Context& c) {
  const sim::dual_clutch::Parameters& p = c.params();
  std::vector<int> gears;
  for (int g = 1; g <= static_cast<int>(p.gears.size()); ++g) gears.push_back(g);
  std::vector<double> orders;
  for (const auto& h : p.engine.harmonics) orders.push_back(h.order);
  sim::dual_clutch::Parameters bare = p;
  bare.absorber.node.clear();
  const Campbell cb =
      campbell(bare, gears, orders, 1500.0, 4500.0, 301, sim::InertiaVariant::paper);
  c.csv("fig15_campbell.csv", campbell_table(cb), {{"variant", "paper"}});
  c.png("fig15_campbell.png",
        campbell_figure(cb, "Fig. 15: engine orders against natural frequencies (paper variant)"),
        1200, 800);
  c.progress(0.7);
  report_crossings(c, cb, orders);
  report_paper_points(c, cb);
  c.progress(1.0);
}

}  // namespace sift::cli::study
