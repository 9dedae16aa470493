// SPDX-License-Identifier: GPL-2.0-or-later
// The absorber study (paper section 4.2-5, Fig. 16-23): engine sweeps 1500 -> 4500 rpm with
// no absorber, with an absorber whose natural frequency follows the excitation 100 %, and
// with the modified scheme (lowest frequency -30 %, highest +30 %), in three cases:
//   A  2nd gear, absorber at J1, theta2 - theta1     (Fig. 16, 17, 18, 19, 20)
//   B  2nd gear, absorber at J2, theta3 - theta2     (Fig. 21, 22; the paper's 25 %)
//   C  4th gear, absorber at J1, theta2 - theta1     (Fig. 23; the paper's 20 %)
// The paper's "following" frequency is ambiguous (its Table 4 band is not engine order x
// rpm/60), so every case is run with two followed frequencies:
//   physical   the dominant engine order (TuningScheme::follow / modified)
//   band       the gear's Table 4 band, linear in rpm (TuningScheme::table, and its -30/+30 %)
// Beside the sweeps: the transient natural frequencies with the absorber (Fig. 18/19) and
// their coupling points, and a steady-speed check of the antiresonance of a fixed-tuned
// absorber against the frequency response of the linear model.
//
// The stage computes (absorber_compute.cpp), then draws (absorber_figures.cpp), then reports
// (absorber_report.cpp); absorber_study.hpp is what they share. This file holds the schemes'
// and cases' names and the entry.
#include <fmt/core.h>
#include <fmt/format.h>

#include <stdexcept>
#include <string>

#include "study/absorber_study.hpp"
#include "study/study.hpp"

namespace sift::cli::study {

namespace absorber {

double band_lo(int gear) {
  for (const auto& b : kTable4)
    if (b.gear == gear) return b.lo;
  throw std::logic_error("absorber study: no Table 4 band for this gear");
}
double band_hi(int gear) {
  for (const auto& b : kTable4)
    if (b.gear == gear) return b.hi;
  throw std::logic_error("absorber study: no Table 4 band for this gear");
}

const char* key_of(Scheme s) {
  switch (s) {
    case Scheme::none:
      return "none";
    case Scheme::follow:
      return "follow";
    case Scheme::modified:
      return "modified";
    case Scheme::band:
      return "band_follow";
    case Scheme::band_modified:
      return "band_modified";
  }
  return "";
}

std::string label_of(Scheme s, double order, int gear) {
  switch (s) {
    case Scheme::none:
      return "no absorber";
    case Scheme::follow:
      return fmt::format("(a) 100 % following, order {:g}", order);
    case Scheme::modified:
      return fmt::format("(a) modified, order {:g}", order);
    case Scheme::band:
      return fmt::format("(b) 100 % following, Table 4 band {:g}->{:g} Hz", band_lo(gear),
                         band_hi(gear));
    case Scheme::band_modified:
      return fmt::format("(b) modified, {:g}->{:g} Hz", kModifiedLow * band_lo(gear),
                         kModifiedHigh * band_hi(gear));
  }
  return "";
}

bool is_case_a(const Case& k) { return std::string(k.key) == "g2_J1"; }

std::string three_schemes_file(const Case& k) {
  return fmt::format("{}_three_schemes.png", k.fig_prefix);
}

}  // namespace absorber

void absorber_stage(Context& c) {
  namespace a = absorber;
  const a::AbsorberStudy st = a::compute(c);
  // The figures and CSV tables, in the order summary.json lists the stage's files: each
  // case's tables and figures, then Fig. 17 (paper-literal), the reductions, Fig. 18/19 and
  // their table.
  for (const a::CaseResult& r : st.cases) {
    a::write_case_tables(c, st, r);
    a::write_case_figures(c, st, r);
  }
  a::write_literal_figure(c, st);
  a::write_reductions_table(c, st);
  a::write_transient_figures(c, st);
  a::write_transient_table(c, st);
  // The numbers in summary.json and the report section.
  a::write_results(c, st);
  a::write_report(c, st);
}

}  // namespace sift::cli::study
