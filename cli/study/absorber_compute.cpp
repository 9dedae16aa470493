// SPDX-License-Identifier: GPL-2.0-or-later
// The absorber study's computation (absorber_study.hpp): the sweeps without and with the
// absorber, the mean filter and the levels of the measured twists, the quasi-static
// estimates from the frequency response, the transient natural frequencies and their coupling
// points, the paper-literal sweeps and the steady antiresonance check. Everything is returned
// as an AbsorberStudy; nothing here draws or writes.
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
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "pipeline/errors.hpp"
#include "sift/sim/dual_clutch.hpp"
#include "sift/sim/modes.hpp"
#include "sift/sim/simulate.hpp"
#include "study/absorber_study.hpp"
#include "study/analysis.hpp"
#include "study/study.hpp"

namespace sift::cli::study::absorber {

namespace {

namespace dual_clutch = sim::dual_clutch;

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

double dominant_order(const dual_clutch::Parameters& p) {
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

dual_clutch::Parameters with_absorber(const dual_clutch::Parameters& base, Scheme s,
                                      const char* node, int gear, double order) {
  dual_clutch::Parameters p = base;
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
double quasi_static_rms(const dual_clutch::Parameters& p, int gear, const std::string& shaft,
                        double rpm_lo, double rpm_hi, std::size_t points) {
  const sim::Network net = dual_clutch::gear_network(p, gear);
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

/// The natural frequencies of `gear` with the absorber of `p` retuned along the sweep
/// (time, rpm), the absorber's branch and where it couples with a neighbouring mode.
Transient transient_of(const dual_clutch::Parameters& p, int gear, const std::vector<double>& time,
                       const std::vector<double>& rpm, const std::vector<double>& orders) {
  Transient out;
  const sim::Network net = dual_clutch::gear_network(p, gear);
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
  dual_clutch::Parameters bare = p;
  bare.absorber.node.clear();
  std::vector<double> bare_hz;
  for (const auto& m :
       sim::modes(sim::assemble(dual_clutch::gear_network(bare, gear), {.variant = kVariant})))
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

// ---- The runs ----

/// Runs the simulations, each one step of the progress bar.
class Runner {
 public:
  Runner(Context& c, const Settings& st) : c_(c), st_(st) {}

  /// An engine sweep kRpmFrom -> kRpmTo in `gear`, reduced to the measured twists.
  Run sweep(const dual_clutch::Parameters& p, int gear, const std::string& what) {
    dual_clutch::Scenario s =
        dual_clutch::sweep(p, gear, kRpmFrom, kRpmTo, st_.duration, kOutputRate);
    s.options.variant = kVariant;
    const auto t0 = std::chrono::steady_clock::now();
    const sim::SimResult r = checked(sim::simulate(s.network, s.drive, s.options), what);
    Run run = reduce(r, st_.box);
    run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    count();
    return run;
  }

  /// One more simulation done.
  void count() { c_.progress(static_cast<double>(++done_) / static_cast<double>(total_)); }

 private:
  Context& c_;
  const Settings& st_;
  // The bare gear once per gear, every case and absorber scheme, the paper-literal sweeps of
  // case A, the steady antiresonance check.
  const std::size_t total_ = 2 + kCases.size() * kAbsorberSchemes.size() + 3 + 2;
  std::size_t done_ = 0;
};

/// The sweeps with the physical excitation phase.
struct Sweeps {
  std::map<int, Run> bare;                             // per gear, no absorber
  std::map<std::pair<std::string, Scheme>, Run> runs;  // by case key and absorber scheme

  [[nodiscard]] const Run& of(const Case& k, Scheme s) const {
    return s == Scheme::none ? bare.at(k.gear) : runs.at({k.key, s});
  }
};

Sweeps physical_sweeps(Runner& run, const dual_clutch::Parameters& base, double order) {
  Sweeps sw;
  for (const int gear : {2, 4})
    sw.bare[gear] = run.sweep(with_absorber(base, Scheme::none, "", gear, order), gear,
                              fmt::format("gear {} sweep without absorber", gear));
  for (const auto& k : kCases) {
    for (const Scheme s : kAbsorberSchemes) {
      sw.runs[{k.key, s}] = run.sweep(with_absorber(base, s, k.node, k.gear, order), k.gear,
                                      fmt::format("{} sweep ({})", k.key, key_of(s)));
    }
  }
  return sw;
}

Settings settings_of(const Context& c) {
  const dual_clutch::Parameters& base = c.params();
  Settings st;
  st.order = dominant_order(base);
  for (const auto& h : base.engine.harmonics) st.orders.push_back(h.order);
  st.min_order = *std::min_element(st.orders.begin(), st.orders.end());
  st.duration = c.duration(kSweepSeconds, 3.0);
  st.f_slowest = st.min_order * kRpmFrom / 60.0;  // slowest excitation line, Hz
  const double box_s = kFilterPeriods / st.f_slowest;
  st.box = static_cast<std::size_t>(std::lround(box_s * kOutputRate));
  st.box |= 1U;  // odd: centred
  // Gain of the triangular mean estimate at the slowest line and beyond: its sidelobes are
  // below (1/(pi f T))^2, so x - mean keeps the excitation to within this fraction.
  st.leak = 1.0 / std::pow(std::numbers::pi * kFilterPeriods, 2);
  st.window_s = st.duration / 30.0;  // for the RMS-against-time curves
  return st;
}

// ---- Transient natural frequencies of every case and scheme (Fig. 18/19 and the
// explanations) ----

Transients transient_study(const dual_clutch::Parameters& base, const Settings& st,
                           std::size_t n_freq) {
  Transients tr;
  tr.time.resize(n_freq);
  tr.rpm.resize(n_freq);
  for (std::size_t i = 0; i < n_freq; ++i) {
    tr.time[i] = st.duration * static_cast<double>(i) / static_cast<double>(n_freq - 1);
    tr.rpm[i] = kRpmFrom + (kRpmTo - kRpmFrom) * tr.time[i] / st.duration;
  }
  for (const auto& k : kCases)
    for (const Scheme s : kAbsorberSchemes)
      tr.of[{k.key, s}] = transient_of(with_absorber(base, s, k.node, k.gear, st.order), k.gear,
                                       tr.time, tr.rpm, st.orders);
  for (const int gear : {2, 4}) {
    for (const auto& m : sim::modes(sim::assemble(
             dual_clutch::gear_network(with_absorber(base, Scheme::none, "", gear, st.order), gear),
             {.variant = kVariant})))
      if (m.frequency > 0.0) tr.bare_modes[gear].push_back(m.frequency);
  }
  return tr;
}

/// The natural frequency nearest to an excitation line `fe` at time `time`: of the transient
/// `t` (with the absorber) or, if null, of the gear without the absorber.
NearestMode nearest_mode(const Transients& tr, const Transient* t, int gear, double time, double fe,
                         double duration) {
  std::vector<double> f;
  if (t != nullptr) {
    const auto i = static_cast<Eigen::Index>(std::lround(std::clamp(time / duration, 0.0, 1.0) *
                                                         static_cast<double>(tr.time.size() - 1)));
    for (Eigen::Index j = 0; j < t->tf.frequency.cols(); ++j) f.push_back(t->tf.frequency(i, j));
  } else {
    f = tr.bare_modes.at(gear);
  }
  double best = std::nan(""), d = std::numeric_limits<double>::infinity();
  for (const double x : f) {
    if (std::isfinite(x) && std::abs(x - fe) < d) {
      d = std::abs(x - fe);
      best = x;
    }
  }
  return {.hz = best, .distance_pct = 100.0 * d / fe};
}

// ---- Per case ----

/// Why scheme `s` of case `k` is worse than no absorber somewhere: the natural frequency
/// nearest to the dominant excitation line in its worst window, with and without the absorber.
WorstWindow worst_window(const Settings& st, const Transients& tr, const Case& k, Scheme s,
                         const Windows& win, const Windows& none) {
  std::size_t wi = 0;
  for (std::size_t i = 0; i < win.rms.size(); ++i)
    if (win.rms[i] / none.rms[i] >= win.rms[wi] / none.rms[wi]) wi = i;
  WorstWindow w;
  w.time = win.centre[wi];
  w.rpm = kRpmFrom + (kRpmTo - kRpmFrom) * w.time / st.duration;
  w.excitation_hz = st.order * w.rpm / 60.0;
  w.with_absorber =
      nearest_mode(tr, &tr.of.at({k.key, s}), k.gear, w.time, w.excitation_hz, st.duration);
  w.without_absorber = nearest_mode(tr, nullptr, k.gear, w.time, w.excitation_hz, st.duration);
  return w;
}

CaseResult analyse_case(const dual_clutch::Parameters& base, const Settings& st, const Sweeps& sw,
                        const Transients& tr, const Case& k, std::size_t n_est) {
  CaseResult out;
  out.spec = k;
  // The engine speeds of the measured range (the filter's ends left out).
  const Run& r0 = sw.of(k, Scheme::none);
  const Filtered& f0 = r0.rel.at(k.shaft);
  const auto rpm_at = [&](double t) { return kRpmFrom + (kRpmTo - kRpmFrom) * t / st.duration; };
  const std::pair measured_rpm{rpm_at(r0.t[f0.begin]), rpm_at(r0.t[f0.end - 1])};
  for (const Scheme s : kSchemes) {
    const Run& r = sw.of(k, s);
    const Filtered& f = r.rel.at(k.shaft);
    SchemeResult& x = out.schemes[s];
    x.level = level(r.t, f.x, f.begin, f.end);
    x.level.estimate = quasi_static_rms(with_absorber(base, s, k.node, k.gear, st.order), k.gear,
                                        k.shaft, measured_rpm.first, measured_rpm.second, n_est);
    x.windows = windowed_rms(r.t, f, st.window_s);
    x.envelope = envelope(r.t, f, kEnvelopeColumns);
    x.solver_steps = r.stats.steps;
  }
  // Windows where a scheme is worse than no absorber.
  const Windows& none = out.schemes.at(Scheme::none).windows;
  for (const Scheme s : kAbsorberSchemes) {
    SchemeResult& x = out.schemes.at(s);
    std::vector<bool> w(x.windows.rms.size());
    double wr = 0.0;
    for (std::size_t i = 0; i < w.size() && i < none.rms.size(); ++i) {
      const double ratio = x.windows.rms[i] / none.rms[i];
      w[i] = ratio > 1.0;
      wr = std::max(wr, ratio);
    }
    x.worse = std::move(w);
    x.worst_ratio = wr;
    if (wr > 1.0) x.worst = worst_window(st, tr, k, s, x.windows, none);
  }

  // The band tunings sit above every engine-order line, where an absorber acts almost as
  // inertia added to its node: the quasi-static estimate with J_A fixed rigidly to it.
  dual_clutch::Parameters rigid = with_absorber(base, Scheme::none, "", k.gear, st.order);
  (std::string(k.node) == "J1" ? rigid.J1 : rigid.J2) += base.absorber.inertia;
  out.rigid_estimate =
      quasi_static_rms(rigid, k.gear, k.shaft, measured_rpm.first, measured_rpm.second, n_est);
  out.rigid_change = change(out.schemes.at(Scheme::none).level.estimate, out.rigid_estimate);
  return out;
}

// ---- The printed Eq. 13 (paper-literal phase) with the band tuning, case A ----

LiteralResult paper_literal(Runner& run, const dual_clutch::Parameters& base, const Settings& st,
                            const Transients& tr) {
  const Case& k = kCases[0];
  constexpr std::array<Scheme, 3> kLiteralSchemes{Scheme::none, Scheme::band,
                                                  Scheme::band_modified};
  dual_clutch::Parameters lit = base;
  lit.engine.phase = sim::ExcitationPhase::paper_literal;
  LiteralResult out;
  for (const Scheme s : kLiteralSchemes) {
    const Run r = run.sweep(with_absorber(lit, s, k.node, k.gear, st.order), k.gear,
                            fmt::format("{} paper-literal sweep ({})", k.key, key_of(s)));
    const Filtered& f = r.rel.at(k.shaft);
    SchemeResult& x = out.schemes[s];
    x.level = level(r.t, f.x, f.begin, f.end);
    x.windows = windowed_rms(r.t, f, st.window_s);
    x.solver_steps = r.stats.steps;
  }
  out.top_order = *std::max_element(st.orders.begin(), st.orders.end());
  out.f_from = out.top_order * kRpmFrom / 60.0;
  out.f_to = out.top_order * (2.0 * kRpmTo - kRpmFrom) / 60.0;  // n (ω0 + 2 (ω1 − ω0))
  for (const double f : tr.bare_modes.at(k.gear))
    if (f > out.f_from && f < out.f_to) out.crossed_hz.push_back(f);

  const Windows& none = out.schemes.at(Scheme::none).windows;
  for (const Scheme s : kLiteralSchemes) {
    SchemeResult& x = out.schemes.at(s);
    std::vector<bool> w(x.windows.rms.size());
    double wr = 0.0;
    std::size_t at = 0;
    for (std::size_t i = 0; i < w.size(); ++i) {
      const double ratio = x.windows.rms[i] / none.rms[i];
      w[i] = ratio > 1.0;
      if (ratio > wr) {
        wr = ratio;
        at = i;
      }
    }
    x.worse = std::move(w);
    x.worst_ratio = wr;
    if (s == Scheme::none || !(wr > 1.0)) continue;
    WorstWindow ww;
    ww.time = x.windows.centre[at];
    // Instantaneous frequency of the printed phase: n (ω0 + 2 (dω/dt) t).
    ww.rpm = kRpmFrom + 2.0 * (kRpmTo - kRpmFrom) * ww.time / st.duration;
    ww.excitation_hz = out.top_order * ww.rpm / 60.0;
    ww.with_absorber =
        nearest_mode(tr, &tr.of.at({k.key, s}), k.gear, ww.time, ww.excitation_hz, st.duration);
    ww.without_absorber = nearest_mode(tr, nullptr, k.gear, ww.time, ww.excitation_hz, st.duration);
    x.worst = ww;
  }
  return out;
}

// ---- The antiresonance check: fixed tuning at a steady speed ----

/// The order amplitude of θ2 − θ1 in 2nd gear at kSteadyRpm, simulated (least squares over the
/// last kSteadyFitSeconds) and from the linear model's frequency response.
std::pair<double, double> steady_amplitudes(Runner& run, const dual_clutch::Parameters& p,
                                            double order, double f0, const std::string& what) {
  const sim::Network net = dual_clutch::gear_network(p, 2);
  const sim::Drive d = dual_clutch::drive(p, kSteadyRpm);
  sim::SolverOptions o;
  o.t_end = kSteadySeconds;
  o.output_rate = kOutputRate;
  o.variant = kVariant;
  const sim::SimResult r = checked(sim::simulate(net, d, o), what);
  run.count();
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
}

Antiresonance antiresonance(Runner& run, const dual_clutch::Parameters& base, double order) {
  Antiresonance a;
  a.frequency_hz = order * kSteadyRpm / 60.0;
  for (const auto& h : base.engine.harmonics) {
    if (h.order == order) {
      a.harmonic = h.amplitude;
      break;
    }
  }
  dual_clutch::Parameters pn = with_absorber(base, Scheme::none, "", 2, order);
  dual_clutch::Parameters pa = pn;
  pa.absorber.node = "J1";
  pa.absorber.tuning = {};
  pa.absorber.tuning.scheme = sim::TuningScheme::fixed;
  pa.absorber.tuning.frequency = a.frequency_hz;
  std::tie(a.sim_none, a.frf_none) =
      steady_amplitudes(run, pn, order, a.frequency_hz, "steady run without absorber");
  std::tie(a.sim_absorber, a.frf_absorber) =
      steady_amplitudes(run, pa, order, a.frequency_hz, "steady run with the fixed absorber");
  return a;
}

}  // namespace

double change(double before, double after) {
  return before > 0.0 && std::isfinite(after) ? 100.0 * (after - before) / before : std::nan("");
}

AbsorberStudy compute(Context& c) {
  const dual_clutch::Parameters& base = c.params();
  AbsorberStudy s;
  s.settings = settings_of(c);
  const Settings& st = s.settings;
  const std::size_t n_freq = c.options().quick ? kFrequencyPointsQuick : kFrequencyPointsFull;
  const std::size_t n_est = c.options().quick ? kEstimatePointsQuick : kEstimatePointsFull;

  Runner run(c, st);
  const Sweeps sw = physical_sweeps(run, base, st.order);
  s.settings.sweeps = sw.bare.size() + sw.runs.size();
  for (const auto& [g, r] : sw.bare) {
    s.settings.solver_steps += r.stats.steps;
    s.settings.simulate_wall_s += r.wall_s;
  }
  for (const auto& [key, r] : sw.runs) {
    s.settings.solver_steps += r.stats.steps;
    s.settings.simulate_wall_s += r.wall_s;
  }
  s.transients = transient_study(base, st, n_freq);
  for (const auto& k : kCases)
    s.cases.push_back(analyse_case(base, st, sw, s.transients, k, n_est));
  s.literal = paper_literal(run, base, st, s.transients);
  s.antiresonance = antiresonance(run, base, st.order);
  c.progress(1.0);
  return s;
}

}  // namespace sift::cli::study::absorber
