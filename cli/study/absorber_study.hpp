// SPDX-License-Identifier: GPL-2.0-or-later
// The absorber study (stage_absorber.cpp) in three parts that share this private header:
//   absorber_compute.cpp  runs every simulation and analysis and returns an AbsorberStudy,
//                         plain data (the only part that simulates or reports progress);
//   absorber_figures.cpp  draws the figures from it;
//   absorber_report.cpp   writes its CSV tables, its results in summary.json and its section
//                         of the report from it.
// What the study is about (the paper's inputs, the tuning schemes, the three cases) is
// declared here and defined in stage_absorber.cpp, beside the stage's entry.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sift/sim/modes.hpp"
#include "study/analysis.hpp"
#include "study/study.hpp"

namespace sift::cli::study::absorber {

// ---- The paper's inputs (section 4.2-5) ----

constexpr double kRpmFrom = 1500.0;  // the sweep of section 4.2/5
constexpr double kRpmTo = 4500.0;
constexpr double kSweepSeconds = 30.0;
constexpr double kModifiedLow = 0.7;   // "the minimum following frequency is reduced by 30 %"
constexpr double kModifiedHigh = 1.3;  // "and the maximum frequency is increased by 30 %"

/// Table 4: the dominant-excitation band of a gear, Hz (the paper's claim, used as an input
/// for the "band" reading of the following scheme).
struct GearBand {
  int gear;
  double lo, hi;
};
constexpr std::array<GearBand, 2> kTable4{{{2, 180.0, 420.0}, {4, 420.0, 680.0}}};

[[nodiscard]] double band_lo(int gear);
[[nodiscard]] double band_hi(int gear);

// ---- Numerical settings ----

/// Output rate: the relative displacements carry the excitation up to order 4 at 4500 rpm
/// (300 Hz) and the lightly damped modes up to ~520 Hz; 5 kHz gives 16.7 samples per period of
/// the highest excitation line (peak read within 1 - cos(pi/16.7) = 1.8 %), ~10 per period of
/// the 518 Hz mode, Nyquist 2.5 kHz. CVODE's step count is set by the dynamics, not by this.
constexpr double kOutputRate = 5000.0;
/// The mean (static) twist is removed by subtracting a triangular moving average (two passes
/// of a boxcar) whose boxcar spans this many periods of the slowest excitation line.
constexpr double kFilterPeriods = 5.0;
constexpr std::size_t kEnvelopeColumns = 1000;
/// Engine speeds of the transient natural frequencies (Fig. 18/19) and of the quasi-static
/// estimate, full study (5 rpm and 1 rpm apart) and quick.
constexpr std::size_t kFrequencyPointsFull = 601, kFrequencyPointsQuick = 151;
constexpr std::size_t kEstimatePointsFull = 3001, kEstimatePointsQuick = 301;
/// Steady check: engine speed and how long (transients of the lightly damped modes decay).
constexpr double kSteadyRpm = 2400.0;
constexpr double kSteadySeconds = 2.0;
constexpr double kSteadyFitSeconds = 1.0;

constexpr sim::InertiaVariant kVariant = sim::InertiaVariant::consistent;

// ---- Schemes and cases ----

enum class Scheme { none, follow, modified, band, band_modified };
constexpr std::array<Scheme, 5> kSchemes{Scheme::none, Scheme::follow, Scheme::modified,
                                         Scheme::band, Scheme::band_modified};
constexpr std::array<Scheme, 4> kAbsorberSchemes{Scheme::follow, Scheme::modified, Scheme::band,
                                                 Scheme::band_modified};

/// The scheme's key in summary.json and in CSV column names.
[[nodiscard]] const char* key_of(Scheme s);
/// The scheme's label in figures and the report (`order` followed, `gear` for its band).
[[nodiscard]] std::string label_of(Scheme s, double order, int gear);

struct Case {
  const char* key;
  const char* figures;  // the paper's figures
  int gear;
  const char* node;   // absorber position
  const char* shaft;  // measured relative displacement = twist of this shaft
  const char* measured;
  const char* paper;       // what the paper reports
  double paper_reduction;  // %, NaN if the paper gives no number
  const char* fig_prefix;
  const char* figure;  // the paper's figure the three-scheme plot corresponds to
};

inline const std::array<Case, 3> kCases{{
    {"g2_J1", "Fig. 16, 17, 18, 19, 20", 2, "J1", "K1", "θ2 − θ1",
     "100 % following: generally improved but deteriorates from 10 s to 16 s (Fig. 17); "
     "modified: no deterioration at any time, optimal reduction over the whole range (Fig. 20); "
     "no number given",
     std::nan(""), "fig20_g2_J1", "Fig. 20"},
    {"g2_J2", "Fig. 21, 22", 2, "J2", "K2", "θ3 − θ2",
     "100 % following: coupling degrades the response over a period; modified: vibration "
     "magnitude reduced by 25.0 %",
     25.0, "fig22_g2_J2", "Fig. 22"},
    {"g4_J1", "Fig. 16, 23", 4, "J1", "K1", "θ2 − θ1",
     "reduced by 20 % by installing the absorber near the source; no deterioration with "
     "100 % following; both schemes similar",
     20.0, "fig23_g4_J1", "Fig. 23"},
}};

/// Whether a case is case A (2nd gear, absorber at J1), the one with Fig. 17, the
/// paper-literal sweeps and Fig. 18/19.
[[nodiscard]] bool is_case_a(const Case& k);

// ---- The figures' files (named by the figures, linked by the report) ----

/// "<fig_prefix>_three_schemes.png": envelopes and RMS against time of every scheme.
[[nodiscard]] std::string three_schemes_file(const Case& k);
inline constexpr const char* kFig17FollowingFile = "fig17_g2_J1_following.png";
inline constexpr const char* kFig17LiteralFile = "fig17_g2_J1_paper_literal.png";
inline constexpr const char* kFig18File = "fig18_transient_following.png";
inline constexpr const char* kFig19File = "fig19_transient_modified.png";

/// Signed change from `before` to `after` in % (negative = reduction); NaN if undefined.
[[nodiscard]] double change(double before, double after);

// ---- What the computation gives ----

/// A measured twist (mean removed) over the sweep's measured range.
struct Level {
  double estimate = std::nan("");  // quasi-stationary RMS from the frequency response
  double rms = std::nan("");
  double peak = std::nan("");
  double peak_time = std::nan("");
};

/// RMS in consecutive windows of the RMS-against-time curves.
struct Windows {
  std::vector<double> centre, rms;
};

/// The natural frequency nearest to an excitation line, and how far from it.
struct NearestMode {
  double hz = std::nan("");
  double distance_pct = std::nan("");  // |natural - excitation| / excitation
};

/// The window in which a scheme is worst against no absorber, and what is near the dominant
/// excitation line there.
struct WorstWindow {
  double time = 0.0;           // window centre, s
  double rpm = 0.0;            // engine speed the excitation line is taken at
  double excitation_hz = 0.0;  // the line's frequency
  NearestMode with_absorber, without_absorber;
};

/// One scheme of one case.
struct SchemeResult {
  Level level;
  Windows windows;
  Envelope envelope;  // min/max of the measured twist (the physical sweeps only)
  // Absorber schemes: per window, whether the RMS is above no absorber's; the largest ratio
  // to no absorber; and, when that is above 1, the worst window explained.
  std::vector<bool> worse;
  double worst_ratio = 0.0;
  std::optional<WorstWindow> worst;
  long solver_steps = 0;
};

/// One case (kCases) with every scheme.
struct CaseResult {
  Case spec;
  std::map<Scheme, SchemeResult> schemes;  // every Scheme
  // No absorber, J_A fixed rigidly to the node: the quasi-static RMS and its change against
  // the no-absorber estimate (%).
  double rigid_estimate = std::nan("");
  double rigid_change = std::nan("");
};

/// Case A again with Eq. 13 as printed (paper-literal excitation phase), without absorber and
/// with the two band tunings.
struct LiteralResult {
  std::map<Scheme, SchemeResult> schemes;  // none, band, band_modified (no estimate or envelope)
  double top_order = 0.0;                  // the highest engine order
  double f_from = 0.0, f_to = 0.0;         // Hz, its instantaneous frequency over the printed sweep
  std::vector<double> crossed_hz;          // the gear's natural frequencies (no absorber) inside it
};

struct Coupling {
  double time = 0.0, rpm = 0.0, frequency = 0.0, gap = 0.0;
  int near_mode = 0;           // the no-absorber mode it couples with (numbered as `sift modes`)
  double near_mode_hz = 0.0;   // that mode's frequency without the absorber
  double excitation_hz = 0.0;  // nearest engine-order line at that time
  double excitation_order = 0.0;
  double distance_pct = 0.0;  // |f - excitation| / excitation
};

struct Transient {
  sim::TransientFrequencies tf;
  std::vector<double> tuning_hz;        // the absorber's own tuning f_A(rpm)
  std::vector<double> branch_hz;        // the mode holding most of the absorber's energy
  std::vector<double> branch_fraction;  // its share of the absorber's kinetic energy
  std::vector<Coupling> couplings;
};

/// The transient natural frequencies of every case and absorber scheme (Fig. 18/19).
struct Transients {
  std::vector<double> time, rpm;                           // the sweep, sampled
  std::map<std::pair<std::string, Scheme>, Transient> of;  // by case key and scheme
  std::map<int, std::vector<double>> bare_modes;           // Hz, oscillating, per gear
};

/// 2nd gear at a steady speed, a fixed absorber at J1 tuned to the followed order.
struct Antiresonance {
  double frequency_hz = 0.0;
  double harmonic = 0.0;  // the followed order's amplitude, relative to the mean torque
  double sim_none = 0.0, frf_none = 0.0;  // rad, order amplitude of θ2 − θ1, no absorber
  double sim_absorber = 0.0, frf_absorber = 0.0;
};

struct Settings {
  double order = 0.0;          // the followed (dominant) engine order
  std::vector<double> orders;  // every harmonic's order
  double min_order = 0.0;
  double duration = 0.0;   // s, each sweep
  double f_slowest = 0.0;  // Hz, the slowest excitation line
  std::size_t box = 0;     // samples of the mean filter's boxcar (odd)
  double leak = 0.0;       // bound of the filter's gain at and above the slowest line
  double window_s = 0.0;   // s, the RMS-against-time windows
  std::size_t sweeps = 0;  // of the physical phase (bare and absorber)
  long solver_steps = 0;   // their CVODE steps
  double simulate_wall_s = 0.0;
};

struct AbsorberStudy {
  Settings settings;
  std::vector<CaseResult> cases;  // in kCases order
  LiteralResult literal;
  Transients transients;
  Antiresonance antiresonance;
};

// ---- The three parts ----

/// Every simulation and analysis of the stage (drives c.progress).
[[nodiscard]] AbsorberStudy compute(Context& c);

/// Fig. 20/22/23 (three schemes) of a case, and Fig. 17 for case A.
void write_case_figures(Context& c, const AbsorberStudy& st, const CaseResult& r);
/// Fig. 17 with the paper-literal phase.
void write_literal_figure(Context& c, const AbsorberStudy& st);
/// Fig. 18 and Fig. 19.
void write_transient_figures(Context& c, const AbsorberStudy& st);

/// The envelope and windowed-RMS CSVs of a case.
void write_case_tables(Context& c, const AbsorberStudy& st, const CaseResult& r);
/// absorber_reductions.csv.
void write_reductions_table(Context& c, const AbsorberStudy& st);
/// absorber_g2_J1_transient_frequencies.csv.
void write_transient_table(Context& c, const AbsorberStudy& st);
/// The stage's numbers in summary.json.
void write_results(Context& c, const AbsorberStudy& st);
/// The stage's section of the report.
void write_report(Context& c, const AbsorberStudy& st);

}  // namespace sift::cli::study::absorber
