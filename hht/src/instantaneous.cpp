// SPDX-License-Identifier: GPL-2.0-or-later
// Instantaneous attributes by the analytic signal, the normalised Hilbert transform and direct
// quadrature (Huang et al. 2009, "On instantaneous frequency", sections 3-4); the generalised
// zero crossing is in instantaneous_gzc.cpp. The common tail (frequency from the phase,
// smoothing, reliability flags) is here.
#include "sift/hht/instantaneous.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>

#include "check.hpp"
#include "instantaneous_detail.hpp"
#include "instantaneous_gzc.hpp"
#include "sift/fft/hilbert.hpp"

namespace sift::hht {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Throws "<fn>: x[i] = <value> is not finite" for the first sample that is not.
void check_finite(std::span<const double> x, const char* fn) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      detail::fail(fn, "x[" + detail::format_value(i) + "]", x[i], "is not finite");
    }
  }
}

constexpr std::array kMethodNames{
    detail::Named<FrequencyMethod>{"analytic", FrequencyMethod::analytic},
    detail::Named<FrequencyMethod>{"nht", FrequencyMethod::nht},
    detail::Named<FrequencyMethod>{"dq", FrequencyMethod::dq},
    detail::Named<FrequencyMethod>{"gzc", FrequencyMethod::gzc},
};
constexpr std::array kDerivativeNames{
    detail::Named<PhaseDerivative>{"central", PhaseDerivative::central},
    detail::Named<PhaseDerivative>{"robust", PhaseDerivative::robust},
};
constexpr std::array kEndTreatmentNames{
    detail::Named<EndTreatment>{"none", EndTreatment::none},
    detail::Named<EndTreatment>{"mirror", EndTreatment::mirror},
};

// x at the fractional position s in [0, n - 1], by the cubic (4-point Lagrange) interpolant
// through the samples around it (clamped to the signal at the ends).
double sample_at(std::span<const double> x, double s) {
  const std::size_t n = x.size();
  const auto k = std::min(static_cast<std::size_t>(s), n - 1);
  const double u = s - static_cast<double>(k);
  if (u == 0.0) return x[k];
  auto at = [&](std::ptrdiff_t j) {
    return x[static_cast<std::size_t>(
        std::clamp<std::ptrdiff_t>(j, 0, static_cast<std::ptrdiff_t>(n) - 1))];
  };
  const auto i = static_cast<std::ptrdiff_t>(k);
  const double ym = at(i - 1), y0 = at(i), y1 = at(i + 1), y2 = at(i + 2);
  return -u * (u - 1.0) * (u - 2.0) / 6.0 * ym + (u + 1.0) * (u - 1.0) * (u - 2.0) / 2.0 * y0 -
         (u + 1.0) * u * (u - 2.0) / 2.0 * y1 + (u + 1.0) * u * (u - 1.0) / 6.0 * y2;
}

// Weight of the extension sample d (1-based distance from the signal) of an extension of
// length len: 1 over the inner half, then a half-cosine down to 0, so that the wrap-around
// of the FFT joins two zeros.
double taper(std::size_t d, std::size_t len) {
  const double half = 0.5 * static_cast<double>(len);
  const double u = static_cast<double>(d) - half;
  return u <= 0.0 ? 1.0 : 0.5 * (1.0 + std::cos(std::numbers::pi * u / half));
}

// The analytic signal of x with the end treatment of docs/conventions-hht.md ("Ends"): x is
// extended by even reflection about its first and last extremum (at their refined, fractional
// positions: the extension is interpolated), tapered to zero over the outer half of each
// extension, transformed, and cut back.
std::vector<std::complex<double>> analytic_with_ends(std::span<const double> x,
                                                     const InstantaneousOptions& opts) {
  const std::size_t n = x.size();
  if (opts.end_treatment == EndTreatment::none || n < 8) return fft::analytic_signal(x);
  const auto extrema = detail::refined_extrema(x);
  const double last = static_cast<double>(n - 1);
  // Reflection axes: the first and last extremum (the end samples when there is none).
  double p0 = 0.0, p1 = last;
  if (!extrema.empty()) {
    p0 = std::clamp(extrema.front().pos, 0.0, last);
    p1 = std::clamp(extrema.back().pos, 0.0, last);
  }
  // Virtual sample -j (j >= 1) is x(2 p0 + j) and n - 1 + j is x(2 p1 - (n - 1) - j): both
  // must stay inside [0, n - 1].
  const std::size_t want = opts.end_extension > 0 ? opts.end_extension : n / 2;
  const double room_left = last - 2.0 * p0, room_right = 2.0 * p1 - last;
  const std::size_t left =
      room_left >= 1.0 ? std::min(want, static_cast<std::size_t>(room_left)) : 0;
  const std::size_t right =
      room_right >= 1.0 ? std::min(want, static_cast<std::size_t>(room_right)) : 0;
  std::vector<double> ext(n + left + right);
  for (std::size_t j = 1; j <= left; ++j) {
    ext[left - j] = taper(j, left) * sample_at(x, 2.0 * p0 + static_cast<double>(j));
  }
  std::copy(x.begin(), x.end(), ext.begin() + static_cast<std::ptrdiff_t>(left));
  for (std::size_t j = 1; j <= right; ++j) {
    ext[left + n - 1 + j] =
        taper(j, right) * sample_at(x, 2.0 * p1 - last - static_cast<double>(j));
  }
  const auto z = fft::analytic_signal(ext);
  return {z.begin() + static_cast<std::ptrdiff_t>(left),
          z.begin() + static_cast<std::ptrdiff_t>(left + n)};
}

void unwrap_into(const std::vector<std::complex<double>>& z, std::vector<double>& phase) {
  phase.resize(z.size());
  for (std::size_t i = 0; i < z.size(); ++i) {
    const double a = std::arg(z[i]);
    phase[i] = i == 0 ? a : phase[i - 1] + detail::wrap_angle(a - phase[i - 1]);
  }
}

// Direct quadrature: F = cos(phi), q = sin(phi) = +-sqrt(1 - F^2), positive after a maximum
// (F falling), negative after a minimum. Where |F| > limit the phase is interpolated linearly
// between the nearest samples that are not, and flagged kInterpolated.
void dq_phase(std::span<const double> fm, double limit, std::vector<double>& phase,
              std::vector<std::uint8_t>& flags) {
  const std::size_t n = fm.size();
  const auto ext = detail::refined_extrema(fm);
  std::vector<double> wrapped(n);
  std::vector<std::size_t> good;
  good.reserve(n);
  std::size_t next = 0;  // first extremum after sample i
  for (std::size_t i = 0; i < n; ++i) {
    while (next < ext.size() && ext[next].pos <= static_cast<double>(i)) ++next;
    // After a maximum (or before a first minimum) F falls: phi in [0, pi], q >= 0.
    const bool falling =
        next > 0 ? ext[next - 1].quarter == 0 : (next < ext.size() && ext[next].quarter == 2);
    const double f = std::clamp(fm[i], -1.0, 1.0);
    const double q = std::sqrt(std::max(0.0, 1.0 - f * f));
    wrapped[i] = std::atan2(falling ? q : -q, f);
    if (std::abs(f) <= limit) good.push_back(i);
  }
  phase.assign(n, 0.0);
  if (good.size() < 2) {  // nothing to anchor an interpolation: take the arcsine phase as is
    good.resize(n);
    for (std::size_t i = 0; i < n; ++i) good[i] = i;
  }
  // Unwrap along the well-conditioned samples, then fill the gaps between them.
  phase[good[0]] = wrapped[good[0]];
  for (std::size_t j = 1; j < good.size(); ++j) {
    const double prev = phase[good[j - 1]];
    phase[good[j]] = prev + detail::wrap_angle(wrapped[good[j]] - prev);
  }
  auto fill = [&](std::size_t i, std::size_t a, std::size_t b) {  // a < b good samples
    const double s = (phase[b] - phase[a]) / static_cast<double>(b - a);
    phase[i] = phase[a] + s * (static_cast<double>(i) - static_cast<double>(a));
    flags[i] |= kInterpolated;
  };
  for (std::size_t i = 0; i < good[0]; ++i) fill(i, good[0], good[1]);
  for (std::size_t j = 1; j < good.size(); ++j) {
    for (std::size_t i = good[j - 1] + 1; i < good[j]; ++i) fill(i, good[j - 1], good[j]);
  }
  const std::size_t g = good.size();
  for (std::size_t i = good[g - 1] + 1; i < n; ++i) fill(i, good[g - 2], good[g - 1]);
}

void frequency_from_phase(const std::vector<double>& phase, PhaseDerivative how, double fs,
                          std::vector<double>& f) {
  const std::size_t n = phase.size();
  f.assign(n, 0.0);
  if (n < 2) return;
  const double one = fs / kTwoPi;  // rad/sample -> Hz
  auto step = [&](std::size_t a, std::size_t b) {
    const double d = phase[b] - phase[a];
    return how == PhaseDerivative::robust ? detail::wrap_angle(d) : d;
  };
  f[0] = one * step(0, 1);
  f[n - 1] = one * step(n - 2, n - 1);
  for (std::size_t i = 1; i + 1 < n; ++i) f[i] = 0.5 * one * step(i - 1, i + 1);
}

void moving_average(std::vector<double>& f, std::size_t width) {
  const std::size_t n = f.size();
  if (width <= 1 || n < 3) return;
  std::vector<double> prefix(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + f[i];
  const std::size_t h = width / 2;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t r = std::min({h, i, n - 1 - i});
    f[i] = (prefix[i + r + 1] - prefix[i - r]) / static_cast<double>(2 * r + 1);
  }
}

std::size_t end_guard_of(std::span<const double> x, const InstantaneousOptions& opts) {
  const std::size_t n = x.size();
  if (opts.end_guard != InstantaneousOptions::kAutoEndGuard) return std::min(opts.end_guard, n);
  const std::size_t zc = detail::zero_crossings(x).size();
  const std::size_t period = zc > 0 ? (2 * n + zc - 1) / zc : n;
  return std::min(period, n / 4);
}

void set_flags(std::span<const double> x, const InstantaneousOptions& opts, InstantaneousTrack& t) {
  const std::size_t n = x.size();
  double peak = 0.0;
  for (double a : t.amplitude) peak = std::max(peak, a);
  const double floor = opts.amplitude_floor * peak;
  const double nyquist = 0.5 * opts.sample_rate;
  const std::size_t guard = end_guard_of(x, opts);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t& fl = t.flags[i];
    if (t.frequency[i] < 0.0) fl |= kNegativeFrequency;
    if (t.frequency[i] > nyquist) fl |= kAboveNyquist;
    if (t.amplitude[i] <= floor) fl |= kLowAmplitude;
    if (i < guard || i + guard >= n) fl |= kEnd;
  }
}

}  // namespace

void InstantaneousOptions::validate() const {
  using detail::fail;
  constexpr const char* kType = "hht::InstantaneousOptions";
  if (!(sample_rate > 0.0) || !std::isfinite(sample_rate)) {
    fail(kType, "sample_rate", sample_rate, "not in (0, inf)");
  }
  if (!(amplitude_floor >= 0.0 && amplitude_floor < 1.0)) {
    fail(kType, "amplitude_floor", amplitude_floor, "not in [0, 1)");
  }
  if (smoothing < 1 || smoothing % 2 == 0)
    fail(kType, "smoothing", smoothing, "not in odd [1, inf)");
  if (!(normalisation_tolerance > 0.0 && normalisation_tolerance < 1.0)) {
    fail(kType, "normalisation_tolerance", normalisation_tolerance, "not in (0, 1)");
  }
  if (normalisation_iterations < 1 || normalisation_iterations > 100) {
    fail(kType, "normalisation_iterations", normalisation_iterations, "not in [1, 100]");
  }
  if (!(dq_limit > 0.0 && dq_limit <= 1.0)) fail(kType, "dq_limit", dq_limit, "not in (0, 1]");
  switch (method) {
    case FrequencyMethod::analytic:
    case FrequencyMethod::nht:
    case FrequencyMethod::dq:
    case FrequencyMethod::gzc:
      break;
    default:
      fail(kType, "method", static_cast<int>(method),
           "not in {" + detail::names_of(kMethodNames) + "}");
  }
  if (derivative != PhaseDerivative::central && derivative != PhaseDerivative::robust) {
    fail(kType, "derivative", static_cast<int>(derivative),
         "not in {" + detail::names_of(kDerivativeNames) + "}");
  }
  if (end_treatment != EndTreatment::none && end_treatment != EndTreatment::mirror) {
    fail(kType, "end_treatment", static_cast<int>(end_treatment),
         "not in {" + detail::names_of(kEndTreatmentNames) + "}");
  }
}

Normalised normalise(std::span<const double> imf, const InstantaneousOptions& opts) {
  opts.validate();
  check_finite(imf, "hht::normalise");
  const std::size_t n = imf.size();
  Normalised r;
  r.amplitude.assign(n, 1.0);
  r.fm.assign(imf.begin(), imf.end());
  double peak = 0.0;
  for (double v : imf) peak = std::max(peak, std::abs(v));
  if (n == 0 || peak == 0.0) {
    std::fill(r.amplitude.begin(), r.amplitude.end(), 0.0);
    return r;
  }
  // The envelope never drops below 1e-6 of the scale of the pass (the peak, then 1): parts of
  // the IMF a million times weaker than its peak are left unnormalised rather than blown up
  // (they are flagged kLowAmplitude anyway).
  double floor = 1e-6 * peak;
  std::vector<double> env;
  for (unsigned it = 0; it < opts.normalisation_iterations; ++it) {
    const auto ext = detail::refined_extrema(r.fm);
    detail::abs_envelope(r.fm, ext, opts.envelope_spline, floor, env);
    // Where the spline undershoots |fm| (few extrema, sharp amplitude changes) the envelope
    // is raised to |fm| itself: the quotient never exceeds 1 and the product never blows up.
    for (std::size_t i = 0; i < n; ++i) env[i] = std::max(env[i], std::abs(r.fm[i]));
    double dev = 0.0;
    for (double e : env) dev = std::max(dev, std::abs(e - 1.0));
    if (dev <= opts.normalisation_tolerance) break;
    for (std::size_t i = 0; i < n; ++i) {
      r.fm[i] /= env[i];
      r.amplitude[i] *= env[i];
    }
    ++r.iterations;
    floor = 1e-6;
  }
  for (double& v : r.fm) v = std::clamp(v, -1.0, 1.0);
  return r;
}

InstantaneousTrack instantaneous(std::span<const double> imf, const InstantaneousOptions& opts) {
  opts.validate();
  check_finite(imf, "hht::instantaneous");
  const std::size_t n = imf.size();
  InstantaneousTrack t;
  t.flags.assign(n, 0);
  if (n <= 2) {
    t.amplitude.resize(n);
    std::transform(imf.begin(), imf.end(), t.amplitude.begin(),
                   [](double v) { return std::abs(v); });
    t.phase.assign(n, 0.0);
    t.frequency.assign(n, 0.0);
    std::fill(t.flags.begin(), t.flags.end(), std::uint8_t{kEnd});
    return t;
  }
  switch (opts.method) {
    case FrequencyMethod::analytic: {
      const auto z = analytic_with_ends(imf, opts);
      t.amplitude.resize(n);
      for (std::size_t i = 0; i < n; ++i) t.amplitude[i] = std::abs(z[i]);
      unwrap_into(z, t.phase);
      break;
    }
    case FrequencyMethod::nht: {
      Normalised nm = normalise(imf, opts);
      unwrap_into(analytic_with_ends(nm.fm, opts), t.phase);
      t.amplitude = std::move(nm.amplitude);
      break;
    }
    case FrequencyMethod::dq: {
      Normalised nm = normalise(imf, opts);
      dq_phase(nm.fm, opts.dq_limit, t.phase, t.flags);
      t.amplitude = std::move(nm.amplitude);
      break;
    }
    case FrequencyMethod::gzc:
      detail::gzc(imf, opts, t);
      break;
  }
  if (opts.method != FrequencyMethod::gzc) {
    frequency_from_phase(t.phase, opts.derivative, opts.sample_rate, t.frequency);
  }
  moving_average(t.frequency, opts.smoothing);
  set_flags(imf, opts, t);
  return t;
}

Instantaneous instantaneous(const Eigen::Ref<const Eigen::MatrixXd>& imfs,
                            const InstantaneousOptions& opts) {
  opts.validate();
  const Eigen::Index n = imfs.rows(), k = imfs.cols();
  Instantaneous r;
  r.sample_rate = opts.sample_rate;
  r.amplitude.resize(n, k);
  r.phase.resize(n, k);
  r.frequency.resize(n, k);
  r.flags.resize(n, k);
  std::vector<double> col(static_cast<std::size_t>(n));
  for (Eigen::Index c = 0; c < k; ++c) {
    Eigen::Map<Eigen::VectorXd>(col.data(), n) = imfs.col(c);
    const InstantaneousTrack t = instantaneous(col, opts);
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto s = static_cast<std::size_t>(i);
      r.amplitude(i, c) = t.amplitude[s];
      r.phase(i, c) = t.phase[s];
      r.frequency(i, c) = t.frequency[s];
      r.flags(i, c) = t.flags[s];
    }
  }
  return r;
}

Instantaneous instantaneous(const Decomposition& d, const InstantaneousOptions& opts) {
  return instantaneous(Eigen::Ref<const Eigen::MatrixXd>(d.imfs), opts);
}

std::string to_string(FrequencyMethod m) { return detail::name_of(kMethodNames, m); }
FrequencyMethod parse_frequency_method(std::string_view name) {
  return detail::value_of(kMethodNames, name, "hht::parse_frequency_method");
}
std::string to_string(PhaseDerivative d) { return detail::name_of(kDerivativeNames, d); }
PhaseDerivative parse_phase_derivative(std::string_view name) {
  return detail::value_of(kDerivativeNames, name, "hht::parse_phase_derivative");
}
std::string to_string(EndTreatment e) { return detail::name_of(kEndTreatmentNames, e); }
EndTreatment parse_end_treatment(std::string_view name) {
  return detail::value_of(kEndTreatmentNames, name, "hht::parse_end_treatment");
}

}  // namespace sift::hht
