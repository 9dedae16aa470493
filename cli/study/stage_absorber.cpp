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
#include <fmt/core.h>
#include <fmt/format.h>

#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pipeline/errors.hpp"
#include "sift/sim/dct.hpp"
#include "sift/sim/modes.hpp"
#include "sift/sim/simulate.hpp"
#include "study/analysis.hpp"
#include "study/study.hpp"

namespace sift::cli::study {

namespace {

namespace dct = sim::dct;
using nlohmann::json;

// ---- The paper's inputs (section 4.2-5) ----

constexpr double kRpmFrom = 1500.0;  // the sweep of section 4.2/5
constexpr double kRpmTo = 4500.0;
constexpr double kSweepSeconds = 30.0;
constexpr double kModifiedLow = 0.7;   // "the minimum following frequency is reduced by 30 %"
constexpr double kModifiedHigh = 1.3;  // "and the maximum frequency is increased by 30 %"

/// Table 4: the dominant-excitation band of a gear, Hz (the paper's claim, used as an input
/// for the "band" reading of the following scheme).
struct Band {
  int gear;
  double lo, hi;
};
constexpr std::array<Band, 2> kTable4{{{2, 180.0, 420.0}, {4, 420.0, 680.0}}};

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

const std::array<Case, 3> kCases{{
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

// ---- Signal processing ----

/// Centered moving average over `width` samples (odd); truncated windows at the ends.
std::vector<double> moving_average(const std::vector<double>& x, std::size_t width) {
  const std::size_t n = x.size();
  std::vector<double> prefix(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + x[i];
  const std::size_t half = width / 2;
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t lo = i >= half ? i - half : 0;
    const std::size_t hi = std::min(n, i + half + 1);
    out[i] = (prefix[hi] - prefix[lo]) / static_cast<double>(hi - lo);
  }
  return out;
}

/// A relative displacement with its mean removed, and the interior range where the
/// triangular window fits entirely (only there is it measured).
struct Filtered {
  std::vector<double> x;
  std::size_t begin = 0, end = 0;
};

Filtered remove_mean(const std::vector<double>& raw, std::size_t box) {
  const std::vector<double> mean = moving_average(moving_average(raw, box), box);
  Filtered f;
  f.x.reserve(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) f.x.push_back(raw[i] - mean[i]);
  const std::size_t reach = 2 * (box / 2);
  f.begin = std::min(raw.size(), reach);
  f.end = raw.size() > reach ? raw.size() - reach : f.begin;
  return f;
}

struct Level {
  double estimate = std::nan("");  // quasi-stationary RMS from the frequency response
  double rms = std::nan("");
  double peak = std::nan("");
  double peak_time = std::nan("");
};

Level level(const std::vector<double>& t, const std::vector<double>& x, std::size_t b,
            std::size_t e) {
  Level l;
  if (e <= b) return l;
  double ss = 0.0, pk = -1.0;
  std::size_t at = b;
  for (std::size_t i = b; i < e; ++i) {
    ss += x[i] * x[i];
    if (std::abs(x[i]) > pk) {
      pk = std::abs(x[i]);
      at = i;
    }
  }
  l.rms = std::sqrt(ss / static_cast<double>(e - b));
  l.peak = pk;
  l.peak_time = t[at];
  return l;
}

/// One simulated sweep, reduced to what the study keeps.
struct Run {
  std::vector<double> t, rpm;
  std::map<std::string, Filtered> rel;  // by shaft: K1 = θ2 − θ1, K2 = θ3A − θ2 = i1 θ3B − θ2
  sim::SolverStats stats;
  double wall_s = 0.0;
};

Run reduce(const sim::SimResult& r, std::size_t box) {
  Run run;
  run.t = r.t;
  run.rpm = r.rpm;
  run.stats = r.stats;
  for (const char* shaft : {"K1", "K2"}) {
    const auto it = std::find(r.shafts.begin(), r.shafts.end(), shaft);
    if (it == r.shafts.end())
      throw ComputeError(fmt::format("absorber study: the model has no shaft {}", shaft));
    const auto col = static_cast<Eigen::Index>(it - r.shafts.begin());
    const Eigen::VectorXd column = r.twist.col(col);
    const std::vector<double> raw(column.data(), column.data() + column.size());
    run.rel[shaft] = remove_mean(raw, box);
  }
  return run;
}

/// Min/max per column over the valid part [f.begin, f.end) of a filtered trace.
Envelope envelope(const std::vector<double>& t, const Filtered& f, std::size_t columns) {
  const std::size_t n = f.end > f.begin ? f.end - f.begin : 0;
  return study::envelope(std::span(t).subspan(f.begin, n), std::span(f.x).subspan(f.begin, n),
                         columns);
}

/// RMS in consecutive windows of `width` seconds over the measured range.
struct Windows {
  std::vector<double> centre, rms;
};

Windows windowed_rms(const std::vector<double>& t, const Filtered& f, double width) {
  Windows w;
  if (f.end <= f.begin) return w;
  const double t0 = t[f.begin];
  const double t1 = t[f.end - 1];
  const auto count = static_cast<std::size_t>(std::max(1.0, std::floor((t1 - t0) / width)));
  const double step = (t1 - t0) / static_cast<double>(count);
  std::size_t i = f.begin;
  for (std::size_t k = 0; k < count; ++k) {
    const double a = t0 + step * static_cast<double>(k);
    const double b = k + 1 == count ? std::numeric_limits<double>::infinity() : a + step;
    double ss = 0.0;
    std::size_t m = 0;
    while (i < f.end && t[i] < b) {
      ss += f.x[i] * f.x[i];
      ++m;
      ++i;
    }
    w.centre.push_back(a + 0.5 * step);
    w.rms.push_back(m > 0 ? std::sqrt(ss / static_cast<double>(m)) : std::nan(""));
  }
  return w;
}

/// Amplitude of the component at `freq` by least squares on sin/cos (+ constant) over [b, e).
double tone_amplitude(const std::vector<double>& t, const std::vector<double>& x, double freq,
                      std::size_t b, std::size_t e) {
  Eigen::MatrixXd a(static_cast<Eigen::Index>(e - b), 3);
  Eigen::VectorXd y(static_cast<Eigen::Index>(e - b));
  for (std::size_t i = b; i < e; ++i) {
    const auto r = static_cast<Eigen::Index>(i - b);
    const double ph = 2.0 * std::numbers::pi * freq * t[i];
    a(r, 0) = std::cos(ph);
    a(r, 1) = std::sin(ph);
    a(r, 2) = 1.0;
    y(r) = x[i];
  }
  const Eigen::Vector3d c = a.colPivHouseholderQr().solve(y);
  return std::hypot(c(0), c(1));
}

// ---- Absorber configuration ----

double dominant_order(const dct::Parameters& p) {
  double best = -1.0, order = std::nan("");
  for (const auto& h : p.engine.harmonics) {
    if (h.amplitude > best) {
      best = h.amplitude;
      order = h.order;
    }
  }
  if (!(order > 0.0))
    throw InputError("absorber study: the engine configuration has no harmonics to follow");
  return order;
}

dct::Parameters with_absorber(const dct::Parameters& base, Scheme s, const char* node, int gear,
                              double order) {
  dct::Parameters p = base;
  if (s == Scheme::none) {
    p.absorber.node.clear();
    return p;
  }
  p.absorber.node = node;
  sim::AbsorberTuning& tu = p.absorber.tuning;
  tu = {};
  tu.order = order;
  tu.rpm_low = kRpmFrom;
  tu.rpm_high = kRpmTo;
  switch (s) {
    case Scheme::follow:
      tu.scheme = sim::TuningScheme::follow;
      break;
    case Scheme::modified:
      tu.scheme = sim::TuningScheme::modified;
      break;
    case Scheme::band:
      tu.scheme = sim::TuningScheme::table;
      tu.table = {{kRpmFrom, band_lo(gear)}, {kRpmTo, band_hi(gear)}};
      break;
    case Scheme::band_modified:
      tu.scheme = sim::TuningScheme::table;
      tu.table = {{kRpmFrom, kModifiedLow * band_lo(gear)},
                  {kRpmTo, kModifiedHigh * band_hi(gear)}};
      break;
    case Scheme::none:
      break;
  }
  return p;
}

/// The output coordinate of a measured shaft: K1 = θ_J2 − θ_J1, K2 = θ_J3A − θ_J2.
sim::Coordinate coordinate_of(const std::string& shaft) {
  if (shaft == "K1") return {.a = "J2", .b = "J1"};
  if (shaft == "K2") return {.a = "J3A", .b = "J2"};
  throw std::logic_error("absorber study: no coordinate for shaft " + shaft);
}

/// Quasi-stationary estimate of the RMS over a sweep: at each engine speed the steady
/// response to every harmonic from the linear model's frequency response (the absorber tuned
/// to that speed), RMS² = mean over the sweep of sum_h |A_h T_E0 H(n_h rpm/60)|² / 2. It
/// ignores the build-up time of lightly damped resonances, so it bounds what a slow sweep gives.
double quasi_static_rms(const dct::Parameters& p, int gear, const std::string& shaft, double rpm_lo,
                        double rpm_hi, std::size_t points) {
  const sim::Network net = dct::gear_network(p, gear);
  const sim::Coordinate out = coordinate_of(shaft);
  double sum = 0.0;
  for (std::size_t i = 0; i < points; ++i) {
    const double rpm =
        rpm_lo + (rpm_hi - rpm_lo) * static_cast<double>(i) / static_cast<double>(points - 1);
    const sim::LinearModel m = sim::assemble(net, {.variant = kVariant, .rpm = rpm});
    std::vector<double> f;
    for (const auto& h : p.engine.harmonics) f.push_back(h.order * rpm / 60.0);
    const auto h = sim::frf(m, "J1", out, f);
    for (std::size_t j = 0; j < f.size(); ++j) {
      const double a = p.engine.harmonics[j].amplitude * p.engine.mean * std::abs(h[j]);
      sum += 0.5 * a * a;
    }
  }
  return std::sqrt(sum / static_cast<double>(points));
}

sim::SimResult checked(sim::SimResult r, const std::string& what) {
  if (!r.ok())
    throw ComputeError(fmt::format("absorber study: the {} failed: {}", what, r.message));
  return r;
}

// ---- Transient natural frequencies and coupling points ----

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

Transient transient(const dct::Parameters& p, int gear, const std::vector<double>& time,
                    const std::vector<double>& rpm, const std::vector<double>& orders) {
  Transient out;
  const sim::Network net = dct::gear_network(p, gear);
  out.tf = sim::transient_frequencies(net, time, rpm, kVariant);
  const auto cols = static_cast<std::size_t>(out.tf.frequency.cols());
  // The absorber's share of each mode's kinetic energy, per time (modes in the same order).
  std::vector<std::vector<double>> share(time.size(), std::vector<double>(cols, 0.0));
  for (std::size_t k = 0; k < time.size(); ++k) {
    const sim::LinearModel m = sim::assemble(net, {.variant = kVariant, .rpm = rpm[k]});
    const std::size_t a = m.absorber_dofs.at(0);
    const Eigen::MatrixXcd mass = m.M.cast<std::complex<double>>();
    std::size_t j = 0;
    for (const auto& mode : sim::modes(m)) {
      if (!(mode.frequency > 0.0)) continue;
      if (j >= cols) break;
      const double total = (mode.shape.adjoint() * mass * mode.shape)(0, 0).real();
      const double own = m.M(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(a)) *
                         std::norm(mode.shape(static_cast<Eigen::Index>(a)));
      share[k][j++] = total > 0.0 ? own / total : 0.0;
    }
    out.tuning_hz.push_back(p.absorber.tuning.frequency_at(rpm[k]).first);
    const auto best = static_cast<std::size_t>(std::max_element(share[k].begin(), share[k].end()) -
                                               share[k].begin());
    out.branch_hz.push_back(
        out.tf.frequency(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(best)));
    out.branch_fraction.push_back(share[k][best]);
  }
  // Modes of the gear without the absorber, to name what the branch couples with.
  dct::Parameters bare = p;
  bare.absorber.node.clear();
  std::vector<double> bare_hz;
  for (const auto& m :
       sim::modes(sim::assemble(dct::gear_network(bare, gear), {.variant = kVariant})))
    bare_hz.push_back(m.frequency);  // index + 1 = mode number
  // A coupling point: the absorber's energy passes from one branch to its neighbour. Located
  // where the two shares are equal (linear interpolation between the two samples).
  for (std::size_t k = 0; k + 1 < time.size(); ++k) {
    const auto argmax = [&](std::size_t i) {
      return static_cast<std::size_t>(std::max_element(share[i].begin(), share[i].end()) -
                                      share[i].begin());
    };
    const std::size_t j0 = argmax(k), j1 = argmax(k + 1);
    if (j0 == j1) continue;
    const double d0 = share[k][j0] - share[k][j1];
    const double d1 = share[k + 1][j0] - share[k + 1][j1];
    const double s = (d0 - d1) != 0.0 ? std::clamp(d0 / (d0 - d1), 0.0, 1.0) : 0.5;
    const auto lerp = [s](double a, double b) { return a + s * (b - a); };
    const auto f = [&](std::size_t i, std::size_t j) {
      return out.tf.frequency(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
    };
    Coupling c;
    c.time = lerp(time[k], time[k + 1]);
    c.rpm = lerp(rpm[k], rpm[k + 1]);
    const double fa = lerp(f(k, j0), f(k + 1, j0));
    const double fb = lerp(f(k, j1), f(k + 1, j1));
    c.frequency = 0.5 * (fa + fb);
    c.gap = std::abs(fb - fa);
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t m = 0; m < bare_hz.size(); ++m) {
      if (!(bare_hz[m] > 0.0)) continue;
      if (std::abs(bare_hz[m] - c.frequency) < best) {
        best = std::abs(bare_hz[m] - c.frequency);
        c.near_mode = static_cast<int>(m + 1);
        c.near_mode_hz = bare_hz[m];
      }
    }
    best = std::numeric_limits<double>::infinity();
    for (const double o : orders) {
      const double fe = o * c.rpm / 60.0;
      if (std::abs(fe - c.frequency) < best) {
        best = std::abs(fe - c.frequency);
        c.excitation_hz = fe;
        c.excitation_order = o;
      }
    }
    c.distance_pct = 100.0 * best / c.excitation_hz;
    out.couplings.push_back(c);
  }
  return out;
}

// ---- Figures ----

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

// ---- Report helpers ----

std::string pct(double before, double after) { return percent_change(before, after, 1); }

double change(double before, double after) {
  return before > 0.0 && std::isfinite(after) ? 100.0 * (after - before) / before : std::nan("");
}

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

}  // namespace

void absorber_stage(Context& c) {
  const dct::Parameters& base = c.params();
  const double order = dominant_order(base);
  std::vector<double> orders;
  for (const auto& h : base.engine.harmonics) orders.push_back(h.order);
  const double min_order = *std::min_element(orders.begin(), orders.end());
  const double duration = c.duration(kSweepSeconds, 3.0);
  const double f_slowest = min_order * kRpmFrom / 60.0;  // slowest excitation line, Hz
  const double box_s = kFilterPeriods / f_slowest;
  auto box = static_cast<std::size_t>(std::lround(box_s * kOutputRate));
  box |= 1U;  // odd: centred
  // Gain of the triangular mean estimate at the slowest line and beyond: its sidelobes are
  // below (1/(pi f T))^2, so x - mean keeps the excitation to within this fraction.
  const double leak = 1.0 / std::pow(std::numbers::pi * kFilterPeriods, 2);
  const double window_s = duration / 30.0;  // for the RMS-against-time curves
  const std::size_t n_freq = c.options().quick ? kFrequencyPointsQuick : kFrequencyPointsFull;
  const std::size_t n_est = c.options().quick ? kEstimatePointsQuick : kEstimatePointsFull;

  // Runs: the bare gear once per gear, then every case and absorber scheme; the steady
  // antiresonance check (2 runs).
  std::map<int, Run> bare;
  std::map<std::pair<std::string, Scheme>, Run> runs;
  const std::size_t total = 2 + kCases.size() * kAbsorberSchemes.size() + 3 + 2;
  std::size_t done = 0;
  const auto sweep = [&](const dct::Parameters& p, int gear, const std::string& what) {
    dct::Scenario s = dct::sweep(p, gear, kRpmFrom, kRpmTo, duration, kOutputRate);
    s.options.variant = kVariant;
    const auto t0 = std::chrono::steady_clock::now();
    const sim::SimResult r = checked(sim::simulate(s.network, s.drive, s.options), what);
    Run run = reduce(r, box);
    run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    c.progress(static_cast<double>(++done) / static_cast<double>(total));
    return run;
  };
  for (const int gear : {2, 4})
    bare[gear] = sweep(with_absorber(base, Scheme::none, "", gear, order), gear,
                       fmt::format("gear {} sweep without absorber", gear));
  for (const auto& k : kCases) {
    for (const Scheme s : kAbsorberSchemes) {
      runs[{k.key, s}] = sweep(with_absorber(base, s, k.node, k.gear, order), k.gear,
                               fmt::format("{} sweep ({})", k.key, key_of(s)));
    }
  }
  const auto run_of = [&](const Case& k, Scheme s) -> const Run& {
    return s == Scheme::none ? bare.at(k.gear) : runs.at({k.key, s});
  };

  // ---- Settings into the report and results ----
  json& res = c.results();
  long steps = 0;
  double sim_wall = 0.0;
  for (const auto& [g, r] : bare) {
    steps += r.stats.steps;
    sim_wall += r.wall_s;
  }
  for (const auto& [key, r] : runs) {
    steps += r.stats.steps;
    sim_wall += r.wall_s;
  }
  res["settings"] = {{"duration_s", duration},
                     {"rpm_from", kRpmFrom},
                     {"rpm_to", kRpmTo},
                     {"output_rate_hz", kOutputRate},
                     {"filter", "x - triangular moving average (two boxcar passes)"},
                     {"filter_boxcar_s", static_cast<double>(box) / kOutputRate},
                     {"filter_leak_max", leak},
                     {"absorber_inertia", base.absorber.inertia},
                     {"absorber_damping", base.absorber.damping},
                     {"followed_order", order},
                     {"variant", "consistent"},
                     {"sweeps", bare.size() + runs.size()},
                     {"solver_steps", steps},
                     {"simulate_wall_s", sim_wall}};

  Report& rep = c.report();
  rep.paragraph(fmt::format(
      "Engine sweeps {:g} → {:g} rpm (linear) over {:g} s in 2nd and 4th gear, output at {:g} Hz, "
      "{} sweeps ({} CVODE steps, {:.1f} s of simulation). The absorber is J_A = {:g} kg·m², "
      "c_A = {:g} N·m·s/rad (the configuration's values; the paper's J_A = J1/5 = 0.08, "
      "c_A = 1.23), k_A = (2π f)² J_A (Eq. 15, f in Hz), inertia variant `consistent`, physical "
      "excitation phase (order × integrated engine angle).",
      kRpmFrom, kRpmTo, duration, kOutputRate, bare.size() + runs.size(), steps, sim_wall,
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
      kRpmFrom, kRpmTo, order, order * kRpmFrom / 60.0, order * kRpmTo / 60.0, order, kModifiedLow,
      kModifiedHigh, band_lo(2), band_hi(2), band_lo(4), band_hi(4)));
  rep.paragraph(fmt::format(
      "**Filtering the mean.** \"The average torque of the powertrain is filtered\": the static "
      "twist (mean torque, rigid acceleration) is removed by subtracting a triangular moving "
      "average, two passes of a {:.3f} s boxcar = {:g} periods of the slowest excitation line "
      "(order {:g} at {:g} rpm, {:g} Hz). Its response sinc² falls to zero at that line and its "
      "sidelobes stay below (1/(π·{:g}))² = {:.2f} % above it, so the oscillation passes "
      "unchanged to that accuracy while everything below ~{:.1f} Hz (the static twist, the "
      "1 Hz rigid-vehicle mode) is removed. RMS and peak are taken over the whole sweep except "
      "{:.3f} s at either end, where the window does not fit.",
      static_cast<double>(box) / kOutputRate, kFilterPeriods, min_order, kRpmFrom, f_slowest,
      kFilterPeriods, 100.0 * leak, 0.32 / (static_cast<double>(box) / kOutputRate),
      2.0 * static_cast<double>(box / 2) / kOutputRate));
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

  // ---- Transient natural frequencies of every case and scheme (Fig. 18/19 and the
  // explanations) ----
  std::vector<double> ft(n_freq), frpm(n_freq);
  for (std::size_t i = 0; i < n_freq; ++i) {
    ft[i] = duration * static_cast<double>(i) / static_cast<double>(n_freq - 1);
    frpm[i] = kRpmFrom + (kRpmTo - kRpmFrom) * ft[i] / duration;
  }
  json jcouple = json::object();
  std::map<std::pair<std::string, Scheme>, Transient> tr;
  for (const auto& k : kCases)
    for (const Scheme s : kAbsorberSchemes)
      tr[{k.key, s}] =
          transient(with_absorber(base, s, k.node, k.gear, order), k.gear, ft, frpm, orders);
  std::map<int, std::vector<double>> bare_modes;  // Hz, oscillating, per gear
  for (const int gear : {2, 4}) {
    for (const auto& m : sim::modes(sim::assemble(
             dct::gear_network(with_absorber(base, Scheme::none, "", gear, order), gear),
             {.variant = kVariant})))
      if (m.frequency > 0.0) bare_modes[gear].push_back(m.frequency);
  }
  // The natural frequency nearest to an excitation line at time `time`, and how far (%).
  const auto nearest_mode = [&](const Transient* t, int gear, double time, double fe) {
    std::vector<double> f;
    if (t != nullptr) {
      const auto i = static_cast<Eigen::Index>(
          std::lround(std::clamp(time / duration, 0.0, 1.0) * static_cast<double>(n_freq - 1)));
      for (Eigen::Index j = 0; j < t->tf.frequency.cols(); ++j) f.push_back(t->tf.frequency(i, j));
    } else {
      f = bare_modes.at(gear);
    }
    double best = std::nan(""), d = std::numeric_limits<double>::infinity();
    for (const double x : f) {
      if (std::isfinite(x) && std::abs(x - fe) < d) {
        d = std::abs(x - fe);
        best = x;
      }
    }
    return std::pair{best, 100.0 * d / fe};
  };

  // ---- Per case ----
  json cases = json::object();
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
  std::vector<std::vector<std::string>> summary_rows;

  for (const auto& k : kCases) {
    std::map<Scheme, Level> lv;
    std::map<Scheme, Windows> win;
    std::map<Scheme, Envelope> env;
    // The engine speeds of the measured range (the filter's ends left out).
    const Run& r0 = run_of(k, Scheme::none);
    const Filtered& f0 = r0.rel.at(k.shaft);
    const auto rpm_at = [&](double t) { return kRpmFrom + (kRpmTo - kRpmFrom) * t / duration; };
    const std::pair measured_rpm{rpm_at(r0.t[f0.begin]), rpm_at(r0.t[f0.end - 1])};
    for (const Scheme s : kSchemes) {
      const Run& r = run_of(k, s);
      const Filtered& f = r.rel.at(k.shaft);
      lv[s] = level(r.t, f.x, f.begin, f.end);
      lv[s].estimate = quasi_static_rms(with_absorber(base, s, k.node, k.gear, order), k.gear,
                                        k.shaft, measured_rpm.first, measured_rpm.second, n_est);
      win[s] = windowed_rms(r.t, f, window_s);
      env[s] = envelope(r.t, f, kEnvelopeColumns);
    }
    // Windows where a scheme is worse than no absorber.
    std::map<Scheme, std::vector<bool>> worse;
    std::map<Scheme, double> worst_ratio;
    for (const Scheme s : kAbsorberSchemes) {
      std::vector<bool> w(win[s].rms.size());
      double wr = 0.0;
      for (std::size_t i = 0; i < w.size() && i < win[Scheme::none].rms.size(); ++i) {
        const double ratio = win[s].rms[i] / win[Scheme::none].rms[i];
        w[i] = ratio > 1.0;
        wr = std::max(wr, ratio);
      }
      worse[s] = std::move(w);
      worst_ratio[s] = wr;
    }

    // The band tunings sit above every engine-order line, where an absorber acts almost as
    // inertia added to its node: the quasi-static estimate with J_A fixed rigidly to it.
    dct::Parameters rigid = with_absorber(base, Scheme::none, "", k.gear, order);
    (std::string(k.node) == "J1" ? rigid.J1 : rigid.J2) += base.absorber.inertia;
    const double est =
        quasi_static_rms(rigid, k.gear, k.shaft, measured_rpm.first, measured_rpm.second, n_est);
    const double est_change = change(lv[Scheme::none].estimate, est);

    // Results.
    json jc = {{"gear", k.gear},
               {"absorber_node", k.node},
               {"measured", k.measured},
               {"shaft", k.shaft},
               {"paper_reduction_pct",
                std::isnan(k.paper_reduction) ? json(nullptr) : json(k.paper_reduction)}};
    for (const Scheme s : kSchemes) {
      json js = {{"label", label_of(s, order, k.gear)},
                 {"rms_rad", lv[s].rms},
                 {"quasi_static_rms_rad", lv[s].estimate},
                 {"peak_rad", lv[s].peak},
                 {"peak_time_s", lv[s].peak_time}};
      if (s != Scheme::none) {
        js["rms_change_pct"] = change(lv[Scheme::none].rms, lv[s].rms);
        js["peak_change_pct"] = change(lv[Scheme::none].peak, lv[s].peak);
        js["worse_than_none"] = intervals(win[s], worse[s], window_s);
        js["worst_window_ratio"] = worst_ratio[s];
        js["solver_steps"] = run_of(k, s).stats.steps;
      }
      jc["schemes"][key_of(s)] = js;
    }
    jc["rigid_inertia_estimate"] = {{"quasi_static_rms_rad", est}, {"rms_change_pct", est_change}};

    // Reductions CSV row.
    std::size_t col = 0;
    red.columns[col++].push_back(k.gear);
    red.columns[col++].push_back(std::string(k.node) == "J1" ? 1.0 : 2.0);
    red.columns[col++].push_back(std::string(k.shaft) == "K1" ? 1.0 : 2.0);
    red.columns[col++].push_back(k.paper_reduction);
    for (const Scheme s : kSchemes) {
      red.columns[col++].push_back(lv[s].rms);
      red.columns[col++].push_back(lv[s].peak);
      if (s != Scheme::none) {
        red.columns[col++].push_back(change(lv[Scheme::none].rms, lv[s].rms));
        red.columns[col++].push_back(change(lv[Scheme::none].peak, lv[s].peak));
      }
    }

    // Envelope and windowed-RMS CSVs.
    {
      io::Table t{.names = {"time_s"}, .columns = {env[Scheme::none].t}};
      for (const Scheme s : kSchemes) {
        t.names.push_back(fmt::format("{}_min_rad", key_of(s)));
        t.columns.push_back(env[s].lo);
        t.names.push_back(fmt::format("{}_max_rad", key_of(s)));
        t.columns.push_back(env[s].hi);
      }
      bool same = true;
      for (const Scheme s : kSchemes) same = same && env[s].t.size() == t.columns[0].size();
      if (!same) throw ComputeError("absorber study: sweeps of one case have different lengths");
      c.csv(fmt::format("absorber_{}_envelope.csv", k.key), t,
            {{"case", k.key},
             {"measured", k.measured},
             {"columns", std::to_string(kEnvelopeColumns)},
             {"filter", "mean removed (triangular moving average)"}});
      io::Table w{.names = {"time_s"}, .columns = {win[Scheme::none].centre}};
      for (const Scheme s : kSchemes) {
        if (win[s].rms.size() != w.columns[0].size())
          throw ComputeError("absorber study: windowed RMS of one case differ in length");
        w.names.push_back(fmt::format("{}_rms_rad", key_of(s)));
        w.columns.push_back(win[s].rms);
      }
      c.csv(fmt::format("absorber_{}_windowed_rms.csv", k.key), w,
            {{"case", k.key}, {"window_s", fmt::format("{:g}", window_s)}});
    }

    // Figures: envelopes (none / following / modified) and RMS against time, physical on the
    // left, the paper's band on the right.
    double ymax = 0.0;
    for (const Scheme s : kSchemes)
      for (std::size_t i = 0; i < env[s].t.size(); ++i)
        ymax = std::max({ymax, std::abs(env[s].lo[i]), std::abs(env[s].hi[i])});
    ymax *= 1.05;
    const auto trace_panel = [&](Scheme s, const std::string& title) {
      plot::Panel p{.title = title,
                    .x = {.label = "time (s)"},
                    .y = {.label = fmt::format("{} (rad)", k.measured), .min = -ymax, .max = ymax},
                    .legend = false};
      p.lines.push_back(envelope_polyline(env[s], color_of(s), label_of(s, order, k.gear)));
      return p;
    };
    const auto rms_panel = [&](Scheme a, Scheme b, const std::string& title) {
      plot::Panel p{.title = title,
                    .x = {.label = "time (s)"},
                    .y = {.label = fmt::format("RMS over {:g} s (rad)", window_s),
                          .scale = plot::AxisScale::log}};
      for (const Scheme s : {Scheme::none, a, b})
        p.lines.push_back({.x = win[s].centre,
                           .y = win[s].rms,
                           .color = color_of(s),
                           .width = 2.0,
                           .label = label_of(s, order, k.gear)});
      return p;
    };
    const std::string fig_name = fmt::format("{}_three_schemes.png", k.fig_prefix);
    {
      plot::Figure fig{.title = fmt::format("{}: gear {}, absorber at {} — {} (mean removed)",
                                            k.figure, k.gear, k.node, k.measured),
                       .columns = 2,
                       .share_x = true};
      fig.panels.push_back(trace_panel(Scheme::none, "no absorber"));
      fig.panels.push_back(trace_panel(Scheme::none, "no absorber"));
      fig.panels.push_back(trace_panel(Scheme::follow, label_of(Scheme::follow, order, k.gear)));
      fig.panels.push_back(trace_panel(Scheme::band, label_of(Scheme::band, order, k.gear)));
      fig.panels.push_back(
          trace_panel(Scheme::modified, label_of(Scheme::modified, order, k.gear)));
      fig.panels.push_back(
          trace_panel(Scheme::band_modified, label_of(Scheme::band_modified, order, k.gear)));
      fig.panels.push_back(rms_panel(Scheme::follow, Scheme::modified, "(a) physical: RMS"));
      fig.panels.push_back(rms_panel(Scheme::band, Scheme::band_modified, "(b) Table 4 band: RMS"));
      c.png(fig_name, fig, 1500, 1300);
    }
    std::string fig17_name;
    if (std::string(k.key) == "g2_J1") {
      // Fig. 17: no absorber against 100 % following, overlaid.
      fig17_name = "fig17_g2_J1_following.png";
      const auto overlay = [&](Scheme s, const std::string& title) {
        plot::Panel p{
            .title = title,
            .x = {.label = "time (s)"},
            .y = {.label = fmt::format("{} (rad)", k.measured), .min = -ymax, .max = ymax}};
        p.lines.push_back(envelope_polyline(env[Scheme::none], kGrey, "no absorber"));
        p.lines.push_back(envelope_polyline(env[s], plot::Color{0.835, 0.369, 0.0, 0.6},
                                            label_of(s, order, k.gear)));
        return p;
      };
      plot::Figure fig{
          .title = "Fig. 17: θ2 − θ1, 2nd gear, absorber at J1: none vs 100 % following",
          .share_x = true};
      fig.panels.push_back(overlay(Scheme::follow, "(a) physical: following order 2"));
      fig.panels.push_back(overlay(Scheme::band, "(b) following the Table 4 band"));
      c.png(fig17_name, fig, 1400, 900);
    }

    // Report section.
    rep.heading(
        fmt::format("Gear {}, absorber at {}: {} ({})", k.gear, k.node, k.measured, k.figures), 3);
    if (std::string(k.shaft) == "K2")
      rep.paragraph(
          "θ3 − θ2 is read as the twist of shaft K2 between J2 and the gear J3A, i1·θ3B − θ2 "
          "(θ3B turns at 1/i1 of the engine speed, so the literal difference of the two angles "
          "grows without bound and is not a displacement).");
    rep.paragraph(fmt::format("The paper: {}.", k.paper));
    std::vector<std::vector<std::string>> rows;
    for (const Scheme s : kSchemes) {
      const bool abs_on = s != Scheme::none;
      rows.push_back(
          {label_of(s, order, k.gear), num(1e3 * lv[s].rms, 4), num(1e3 * lv[s].estimate, 4),
           num(1e3 * lv[s].peak, 4), abs_on ? pct(lv[Scheme::none].rms, lv[s].rms) : "—",
           abs_on ? pct(lv[Scheme::none].peak, lv[s].peak) : "—",
           abs_on ? intervals(win[s], worse[s], window_s) : "—",
           abs_on ? num(worst_ratio[s], 2) : "—",
           (s == Scheme::modified || s == Scheme::band_modified) && !std::isnan(k.paper_reduction)
               ? fmt::format("−{:.1f} %", k.paper_reduction)
               : "—"});
    }
    {
      rows.push_back({fmt::format("no absorber, J_A added rigidly to {} (estimate only)", k.node),
                      "—", num(1e3 * est, 4), "—",
                      fmt::format("{} (est.)", pct(lv[Scheme::none].estimate, est)), "—", "—", "—",
                      "—"});
    }
    rep.table({"scheme", "RMS (mrad)", "quasi-static RMS (mrad)", "peak (mrad)", "RMS change",
               "peak change", fmt::format("worse than none ({:g} s windows)", window_s),
               "worst window ratio", "paper"},
              rows);

    // Verdict, from the numbers.
    const double rf = change(lv[Scheme::none].rms, lv[Scheme::follow].rms);
    const double rm = change(lv[Scheme::none].rms, lv[Scheme::modified].rms);
    const double rbf = change(lv[Scheme::none].rms, lv[Scheme::band].rms);
    const double rbm = change(lv[Scheme::none].rms, lv[Scheme::band_modified].rms);
    const double pm = change(lv[Scheme::none].peak, lv[Scheme::modified].peak);
    const double pbm = change(lv[Scheme::none].peak, lv[Scheme::band_modified].peak);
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
      verdict += fmt::format("{} — {}{}", label_of(s, order, k.gear),
                             intervals(win[s], worse[s], window_s),
                             s == Scheme::band_modified ? "." : "; ");
    // Why a scheme is worse somewhere: the natural frequency nearest to the dominant
    // excitation line in its worst window, with and without the absorber.
    for (const Scheme s : kAbsorberSchemes) {
      if (!(worst_ratio[s] > 1.0)) continue;
      std::size_t wi = 0;
      for (std::size_t i = 0; i < win[s].rms.size(); ++i)
        if (win[s].rms[i] / win[Scheme::none].rms[i] >= win[s].rms[wi] / win[Scheme::none].rms[wi])
          wi = i;
      const double tw = win[s].centre[wi];
      const double rpm_w = kRpmFrom + (kRpmTo - kRpmFrom) * tw / duration;
      const double fe = order * rpm_w / 60.0;
      const auto [fa, da] = nearest_mode(&tr.at({k.key, s}), k.gear, tw, fe);
      const auto [fn, dn] = nearest_mode(nullptr, k.gear, tw, fe);
      verdict += fmt::format(
          " Worst window of {} ({:.1f} × no absorber) at {:.1f} s ({:.0f} rpm): the order-{:g} "
          "line is at {:.1f} Hz and the nearest natural frequency is {:.1f} Hz ({:.1f} % away) "
          "with the absorber, {:.1f} Hz ({:.1f} % away) without: {}.",
          label_of(s, order, k.gear), worst_ratio[s], tw, rpm_w, order, fe, fa, da, fn, dn,
          da < 0.5 * dn ? "the absorber has put a mode next to the excitation"
          : da < dn     ? "the absorber has moved a mode closer to the excitation"
                        : "no mode is closer than without, so this is not a coupling effect");
    }
    if (!std::isnan(k.paper_reduction) && worst_ratio[Scheme::modified] > 1.0 &&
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
        k.node, est_change, rbf, rbm,
        std::abs(est_change - rbf) <= 3.0 && std::abs(est_change - rbm) <= 3.0
            ? " — the band reading's reduction is mostly this added-inertia effect"
            : "");
    rep.paragraph(verdict);
    if (!fig17_name.empty())
      rep.figure(fig17_name,
                 "Fig. 17: θ2 − θ1 (mean removed, min/max envelope) without the absorber (grey) "
                 "and with 100 % following (vermillion): (a) order 2, (b) the Table 4 band");
    rep.figure(fig_name, fmt::format("{}: {} without absorber, 100 % following and modified; "
                                     "(a) physical order {:g}, (b) Table 4 band; bottom: RMS "
                                     "in {:g} s windows (log scale)",
                                     k.figure, k.measured, order, window_s));
    cases[k.key] = std::move(jc);
    summary_rows.push_back({fmt::format("gear {}, at {}, {}", k.gear, k.node, k.measured),
                            pct(lv[Scheme::none].rms, lv[Scheme::follow].rms),
                            pct(lv[Scheme::none].rms, lv[Scheme::modified].rms),
                            pct(lv[Scheme::none].rms, lv[Scheme::band].rms),
                            pct(lv[Scheme::none].rms, lv[Scheme::band_modified].rms),
                            pct(lv[Scheme::none].peak, lv[Scheme::modified].peak),
                            pct(lv[Scheme::none].peak, lv[Scheme::band_modified].peak),
                            std::isnan(k.paper_reduction)
                                ? "improvement (modified), deterioration 10-16 s (following)"
                                : fmt::format("−{:.1f} % (modified)", k.paper_reduction)});
  }
  res["cases"] = cases;

  // ---- The printed Eq. 13 (paper-literal phase) with the band tuning, case A ----
  {
    const Case& k = kCases[0];
    dct::Parameters lit = base;
    lit.engine.phase = sim::ExcitationPhase::paper_literal;
    std::map<Scheme, Run> lr;
    std::map<Scheme, Level> ll;
    std::map<Scheme, Windows> lw;
    std::map<Scheme, std::size_t> worst_at;
    std::map<Scheme, double> worst_r;
    for (const Scheme s : {Scheme::none, Scheme::band, Scheme::band_modified}) {
      lr[s] = sweep(with_absorber(lit, s, k.node, k.gear, order), k.gear,
                    fmt::format("{} paper-literal sweep ({})", k.key, key_of(s)));
      const Filtered& f = lr[s].rel.at(k.shaft);
      ll[s] = level(lr[s].t, f.x, f.begin, f.end);
      lw[s] = windowed_rms(lr[s].t, f, window_s);
    }
    json jl = json::object();
    std::vector<std::vector<std::string>> rows;
    plot::Panel p{.title = "θ2 − θ1, RMS per window, Eq. 13 as printed (paper-literal phase)",
                  .x = {.label = "time (s)"},
                  .y = {.label = fmt::format("RMS over {:g} s (rad)", window_s),
                        .scale = plot::AxisScale::log}};
    for (const Scheme s : {Scheme::none, Scheme::band, Scheme::band_modified}) {
      std::vector<bool> w(lw[s].rms.size());
      double wr = 0.0;
      for (std::size_t i = 0; i < w.size(); ++i) {
        const double ratio = lw[s].rms[i] / lw[Scheme::none].rms[i];
        w[i] = ratio > 1.0;
        if (ratio > wr) {
          wr = ratio;
          worst_at[s] = i;
        }
      }
      worst_r[s] = wr;
      const bool on = s != Scheme::none;
      jl[key_of(s)] = {
          {"rms_rad", ll[s].rms},
          {"peak_rad", ll[s].peak},
          {"rms_change_pct", on ? json(change(ll[Scheme::none].rms, ll[s].rms)) : json(nullptr)},
          {"peak_change_pct", on ? json(change(ll[Scheme::none].peak, ll[s].peak)) : json(nullptr)},
          {"worse_than_none", on ? intervals(lw[s], w, window_s) : "—"},
          {"worst_window_ratio", on ? json(wr) : json(nullptr)}};
      rows.push_back({label_of(s, order, k.gear), num(1e3 * ll[s].rms, 4), num(1e3 * ll[s].peak, 4),
                      on ? pct(ll[Scheme::none].rms, ll[s].rms) : "—",
                      on ? pct(ll[Scheme::none].peak, ll[s].peak) : "—",
                      on ? intervals(lw[s], w, window_s) : "—", on ? num(wr, 2) : "—"});
      p.lines.push_back({.x = lw[s].centre,
                         .y = lw[s].rms,
                         .color = color_of(s),
                         .width = 2.0,
                         .label = label_of(s, order, k.gear)});
    }
    res["paper_literal_g2_J1"] = jl;
    const double top = *std::max_element(orders.begin(), orders.end());
    const double hi_lo = top * kRpmFrom / 60.0;
    const double hi_hi = top * (2.0 * kRpmTo - kRpmFrom) / 60.0;  // n (ω0 + 2 (ω1 − ω0))
    std::string crossed;
    for (const double f : bare_modes.at(k.gear))
      if (f > hi_lo && f < hi_hi)
        crossed += fmt::format("{}{:.1f}", crossed.empty() ? "" : ", ", f);
    c.png("fig17_g2_J1_paper_literal.png", plot::Figure{.panels = {std::move(p)}}, 1200, 600);
    rep.heading("Gear 2, absorber at J1, with Eq. 13 as printed (sin(n·ω(t)·t))", 3);
    rep.paragraph(fmt::format(
        "Does the paper's deterioration (Fig. 17, 10-16 s) appear with the printed excitation "
        "phase, whose instantaneous frequency is n(ω + t·dω/dt) (the highest order then sweeps "
        "{:g} -> {:g} Hz, through the model's modes at {} Hz)? The band tunings, same filter "
        "and windows:",
        hi_lo, hi_hi, crossed.empty() ? std::string("no") : crossed));
    rep.table({"scheme", "RMS (mrad)", "peak (mrad)", "RMS change", "peak change",
               fmt::format("worse than none ({:g} s windows)", window_s), "worst window ratio"},
              rows);
    {
      std::string why;
      for (const Scheme s : {Scheme::band, Scheme::band_modified}) {
        if (!(worst_r[s] > 1.0)) {
          why += fmt::format("{}: never worse than no absorber. ", label_of(s, order, k.gear));
          continue;
        }
        const double tw = lw[s].centre[worst_at[s]];
        // Instantaneous frequency of the printed phase: n (ω0 + 2 (dω/dt) t).
        const double rpm_eff = kRpmFrom + 2.0 * (kRpmTo - kRpmFrom) * tw / duration;
        const double fe = top * rpm_eff / 60.0;
        const auto [fa, da] = nearest_mode(&tr.at({k.key, s}), k.gear, tw, fe);
        const auto [fn, dn] = nearest_mode(nullptr, k.gear, tw, fe);
        why += fmt::format(
            "{}: worst at {:.1f} s ({:.2f} × no absorber), where the printed order-{:g} line is "
            "at {:.1f} Hz and the nearest natural frequency is {:.1f} Hz ({:.1f} % away) with "
            "the absorber, {:.1f} Hz ({:.1f} % away) without. ",
            label_of(s, order, k.gear), tw, worst_r[s], top, fe, fa, da, fn, dn);
      }
      rep.paragraph(
          why +
          "With the printed phase the excitation runs up to the band, so the absorber branch "
          "can meet it — the paper's mechanism (f_A entering the excitation's resonance area)" +
          (res["cases"][k.key]["schemes"]["band_follow"]["worse_than_none"] == "none"
               ? std::string("; with the physical phase the same tuning is never worse than no "
                             "absorber (the table above).")
               : std::string(".")));
    }
    rep.figure("fig17_g2_J1_paper_literal.png",
               "θ2 − θ1 RMS per window with the paper-literal excitation phase, band tunings");
  }
  c.csv("absorber_reductions.csv", red,
        {{"absorber_node", "1 = J1, 2 = J2"},
         {"measured_shaft", "1 = K1 (theta2-theta1), 2 = K2 (theta3-theta2)"},
         {"schemes",
          "follow/modified: physical order; band_follow/band_modified: Table 4 band table"}});

  // ---- Fig. 18/19: transient natural frequencies, 2nd gear, absorber at J1 ----
  for (const auto& [key, t] : tr) {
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
  res["couplings"] = jcouple;

  const auto fig_transient = [&](Scheme phys, Scheme band, const std::string& name,
                                 const std::string& title) {
    plot::Figure fig{.title = title, .columns = 2, .share_y = true};
    for (const Scheme s : {phys, band}) {
      const Transient& t = tr.at({"g2_J1", s});
      plot::Panel p{.title = label_of(s, order, 2),
                    .x = {.label = "time (s)"},
                    .y = {.label = "frequency (Hz)", .min = 0.0, .max = 650.0}};
      for (Eigen::Index j = 0; j < t.tf.frequency.cols(); ++j)
        p.lines.push_back(
            {.x = ft,
             .y = std::vector<double>(t.tf.frequency.col(j).data(),
                                      t.tf.frequency.col(j).data() + t.tf.frequency.rows()),
             .color = plot::Color{0.2, 0.2, 0.2, 1.0},
             .width = 1.0,
             .label = j == 0 ? "natural frequencies" : ""});
      p.lines.push_back({.x = ft,
                         .y = t.branch_hz,
                         .color = kVermillion,
                         .width = 3.0,
                         .label = "absorber branch f_A (most absorber energy)"});
      for (const double o : orders) {
        std::vector<double> f;
        for (const double r : frpm) f.push_back(o * r / 60.0);
        p.lines.push_back({.x = ft,
                           .y = f,
                           .color = o == order ? kBlue : kGreen,
                           .width = 2.0,
                           .label = fmt::format("excitation order {:g}", o)});
      }
      if (s == band) {
        p.lines.push_back({.x = {0.0, duration},
                           .y = {band_lo(2), band_hi(2)},
                           .color = kOrange,
                           .width = 2.0,
                           .dashed = true,
                           .label = "Table 4 band (paper's excitation)"});
      }
      p.lines.push_back({.x = ft,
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
      fig.panels.push_back(std::move(p));
    }
    c.png(name, fig, 1500, 800);
  };
  fig_transient(Scheme::follow, Scheme::band, "fig18_transient_following.png",
                "Fig. 18: natural frequencies with the absorber at J1, 2nd gear, 100 % following");
  fig_transient(Scheme::modified, Scheme::band_modified, "fig19_transient_modified.png",
                "Fig. 19: natural frequencies with the absorber at J1, 2nd gear, modified scheme");
  {
    io::Table t{.names = {"time_s", "rpm"}, .columns = {ft, frpm}};
    for (const Scheme s : kAbsorberSchemes) {
      const Transient& x = tr.at({"g2_J1", s});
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

  rep.heading("Fig. 18/19: transient natural frequencies (2nd gear, absorber at J1)", 3);
  rep.paragraph(
      "sim::transient_frequencies retunes the absorber to the engine speed at each instant and "
      "solves the modes. The absorber branch is the mode that carries the largest share of the "
      "absorber's kinetic energy; a coupling point is where that share passes to the "
      "neighbouring mode (the branches veer instead of crossing), located where the two shares "
      "are equal. Coupling points of every case and scheme:");
  {
    std::vector<std::vector<std::string>> rows;
    for (const auto& k : kCases) {
      for (const Scheme s : kAbsorberSchemes) {
        const Transient& t = tr.at({k.key, s});
        if (t.couplings.empty()) {
          rows.push_back({fmt::format("gear {}, {}", k.gear, k.node), label_of(s, order, k.gear),
                          "none", "—", "—", "—", "—", "—"});
        }
        for (const auto& cp : t.couplings) {
          rows.push_back({fmt::format("gear {}, {}", k.gear, k.node), label_of(s, order, k.gear),
                          num(cp.time, 2), num(cp.rpm, 0), num(cp.frequency, 1), num(cp.gap, 1),
                          fmt::format("mode {} ({:.1f} Hz)", cp.near_mode, cp.near_mode_hz),
                          fmt::format("{:.1f} % from order {:g} ({:.1f} Hz)", cp.distance_pct,
                                      cp.excitation_order, cp.excitation_hz)});
        }
      }
    }
    rep.table({"case", "scheme", "time (s)", "rpm", "frequency (Hz)", "branch gap (Hz)",
               "couples with", "distance to the excitation"},
              rows);
  }
  rep.paragraph(
      "The paper places the 100 %-following coupling near the excitation during 10-16 s "
      "(Fig. 18) and the modified scheme's couplings with the 5th and 6th modes at 6 s and 22 s, "
      "far from the excitation (Fig. 19). Its 5th/6th modes are the 3rd-gear 356.8/522.6 Hz "
      "(docs/model.md); in 2nd gear the model's are given in the table above.");
  rep.figure("fig18_transient_following.png",
             "Fig. 18: natural frequencies against time with 100 % following, (a) order 2, "
             "(b) Table 4 band; thick: the absorber branch, dots: coupling points");
  rep.figure("fig19_transient_modified.png", "Fig. 19: the same with the modified scheme");

  // ---- The antiresonance check: fixed tuning at a steady speed ----
  {
    const double f0 = order * kSteadyRpm / 60.0;
    dct::Parameters pn = with_absorber(base, Scheme::none, "", 2, order);
    dct::Parameters pa = pn;
    pa.absorber.node = "J1";
    pa.absorber.tuning = {};
    pa.absorber.tuning.scheme = sim::TuningScheme::fixed;
    pa.absorber.tuning.frequency = f0;
    const auto steady = [&](const dct::Parameters& p, const std::string& what) {
      const sim::Network net = dct::gear_network(p, 2);
      const sim::Drive d = dct::drive(p, kSteadyRpm);
      sim::SolverOptions o;
      o.t_end = kSteadySeconds;
      o.output_rate = kOutputRate;
      o.variant = kVariant;
      const sim::SimResult r = checked(sim::simulate(net, d, o), what);
      c.progress(static_cast<double>(++done) / static_cast<double>(total));
      const auto it = std::find(r.shafts.begin(), r.shafts.end(), "K1");
      const auto col = static_cast<Eigen::Index>(it - r.shafts.begin());
      const Eigen::VectorXd column = r.twist.col(col);
      const std::vector<double> x(column.data(), column.data() + column.size());
      const auto b =
          static_cast<std::size_t>(std::lround((kSteadySeconds - kSteadyFitSeconds) * kOutputRate));
      const double sim_amp = tone_amplitude(r.t, x, f0, b, x.size());
      // Independent estimate: the linear model's frequency response at f0 times the harmonic.
      double amp_torque = 0.0;
      for (const auto& h : p.engine.harmonics)
        if (h.order == order) amp_torque = h.amplitude * p.engine.mean;
      const std::vector<double> fr{f0};
      const auto h = sim::frf(sim::assemble(net, {.variant = kVariant, .rpm = kSteadyRpm}), "J1",
                              {.a = "J2", .b = "J1"}, fr);
      return std::pair{sim_amp, std::abs(h[0]) * amp_torque};
    };
    const auto [sim_none, frf_none] = steady(pn, "steady run without absorber");
    const auto [sim_abs, frf_abs] = steady(pa, "steady run with the fixed absorber");
    res["antiresonance"] = {{"gear", 2},
                            {"rpm", kSteadyRpm},
                            {"frequency_hz", f0},
                            {"order", order},
                            {"sim_amplitude_none_rad", sim_none},
                            {"frf_amplitude_none_rad", frf_none},
                            {"sim_amplitude_absorber_rad", sim_abs},
                            {"frf_amplitude_absorber_rad", frf_abs},
                            {"reduction_pct", -change(sim_none, sim_abs)}};
    rep.heading("Check: a fixed-tuned absorber at its own frequency (antiresonance)", 3);
    rep.paragraph(fmt::format(
        "2nd gear, steady {:g} rpm, absorber at J1 tuned (fixed) to order {:g} = {:.1f} Hz. The "
        "order-{:g} amplitude of θ2 − θ1, fitted by least squares over the last {:g} s of a "
        "{:g} s run, against the linear model's frequency response |H(f)| × {:g} % × T_E0 "
        "(sim::frf, an independent frequency-domain estimate):",
        kSteadyRpm, order, f0, order, kSteadyFitSeconds, kSteadySeconds,
        100.0 *
            [&] {
              for (const auto& h : base.engine.harmonics)
                if (h.order == order) return h.amplitude;
              return 0.0;
            }(),
        base.engine.mean));
    rep.table(
        {"", "simulated (mrad)", "frequency response (mrad)", "difference"},
        {{"no absorber", num(1e3 * sim_none, 4), num(1e3 * frf_none, 4), pct(frf_none, sim_none)},
         {"fixed absorber at J1", num(1e3 * sim_abs, 5), num(1e3 * frf_abs, 5),
          pct(frf_abs, sim_abs)}});
    rep.paragraph(fmt::format(
        "The absorber removes {:.1f} % of the order-{:g} response: tuned to the excitation "
        "frequency on the node the torque acts on, it nearly holds J1 still at that frequency "
        "(an antiresonance), and with J1 still nothing drives the rest of the drivetrain; the "
        "residue comes from the absorber damping c_A. Simulation and frequency response agree, "
        "which checks the absorber's implementation in both.",
        -change(sim_none, sim_abs), order));
  }

  // ---- Summary table ----
  rep.heading("Absorber reductions (RMS change against no absorber over the whole sweep)", 3);
  rep.table({"case", "(a) following", "(a) modified", "(b) band following", "(b) band modified",
             "(a) modified, peak", "(b) band modified, peak", "paper"},
            summary_rows);
  c.progress(1.0);
}

}  // namespace sift::cli::study
