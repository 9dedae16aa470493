// SPDX-License-Identifier: GPL-2.0-or-later
// Masked sifting (Deering & Kaiser 2005) with several mask phases, as the emd package 0.4's
// mask_sift does it: for IMF k a mask m_p = a_k cos(2 pi f_k i + phi_p) is added at phases
// phi_p = 2 pi p / P, the sum is sifted into one IMF, the mask taken off again, and the IMF is
// the mean over the phases. The arithmetic follows numpy where the package uses it (np.std,
// np.mean and np.sum along rows, np.linspace for the phases), so that with preset("emd") the
// result is the package's.
#include "mask.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "check.hpp"
#include "common.hpp"
#include "numpy_sum.hpp"
#include "sift.hpp"
#include "sift/fft/peaks.hpp"
#include "sift/fft/plan.hpp"
#include "sift/fft/window.hpp"
#include "sift/hht/angle_domain.hpp"
#include "sift/hht/emd.hpp"
#include "sift/hht/interpolation.hpp"

namespace sift::hht {
namespace {

// One IMF of `in` as the emd package's get_next_imf gives it: sifted under opts, or `in`
// itself when it has no envelopes. Returns whether the sift may go on (continue_flag).
bool next_imf(const double* in, double* out, detail::Workspace& ws, const EmdOptions& opts) {
  const detail::SiftResult s = detail::sift_imf(in, out, ws, opts);
  if (!s.extracted) {
    std::copy(in, in + ws.n, out);
    return false;
  }
  return s.stats.stop != SiftStop::few_extrema;
}

// np.diff(np.sign(x)) != 0, counted: every change of sign, zeros included as a sign of their own.
std::size_t sign_changes(const double* x, std::size_t n) noexcept {
  const auto sign = [](double v) { return (v > 0.0) - (v < 0.0); };
  std::size_t c = 0;
  for (std::size_t i = 1; i < n; ++i) c += static_cast<std::size_t>(sign(x[i]) != sign(x[i - 1]));
  return c;
}

// The amplitude of order mask k along the signal: mask.amplitude times sqrt(2) times the local
// RMS of the residue being sifted, over two periods of the order centred on each sample (at
// least 8 samples; the whole signal where the shaft stands still). A sweep's responses swell and
// fade through resonances: a mask that follows them keeps the same ratio to the signal
// everywhere, where one constant amplitude is too weak at a resonance and too strong between.
// `freq` is a fixed mask's frequency in cycles per sample (unused by order masks).
void local_amplitude(const double* r, std::size_t n, const MaskOptions& mask, double order,
                     double freq, std::vector<double>& out) {
  std::vector<double> cum(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) cum[i + 1] = cum[i] + r[i] * r[i];
  out.resize(n);
  const bool tracked = !mask.orders.empty();
  const double* phi = mask.shaft_angle.data();
  for (std::size_t i = 0; i < n; ++i) {
    // The mask's phase step at sample i, radians per sample.
    double step = 2.0 * std::numbers::pi * freq;
    if (tracked) {
      const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 < n ? i + 1 : i;
      step = b > a ? order * std::abs(phi[b] - phi[a]) / static_cast<double>(b - a) : 0.0;
    }
    double len = step > 0.0 ? 2.0 * 2.0 * std::numbers::pi / step : static_cast<double>(n);
    len = std::clamp(len, 8.0, static_cast<double>(n));
    const auto half = static_cast<std::size_t>(len / 2.0);
    const std::size_t lo = i > half ? i - half : 0, hi = std::min(n, i + half + 1);
    const double ms = (cum[hi] - cum[lo]) / static_cast<double>(hi - lo);
    out[i] = mask.amplitude * std::sqrt(2.0 * std::max(ms, 0.0));
  }
}

// The first IMF's ceiling mask sits an octave above its component (masked_imf): masks
// separate octave pairs, and on the shift a ceiling at 3 orders left order 12 (191 Hz) in the
// order-4 IMF, its marginal peak at 62.2 Hz (63.7 Hz with the octave).
constexpr double kCeiling = 2.0;

// Whether a mask of this order (or frequency, cycles per sample) stays below Nyquist on every
// sample.
bool ceiling_fits(const MaskOptions& mask, double order, double freq, std::size_t n) noexcept {
  if (mask.orders.empty()) return freq < 0.5;
  const double* phi = mask.shaft_angle.data();
  for (std::size_t i = 1; i < n; ++i) {
    if (order * std::abs(phi[i] - phi[i - 1]) >= std::numbers::pi) return false;
  }
  return true;
}

}  // namespace

void MaskOptions::validate() const {
  using detail::fail;
  using detail::format_value;
  constexpr const char* kType = "hht::MaskOptions";
  for (double f : frequencies) {
    if (!(f > 0.0 && f < 0.5))
      fail(kType, "frequencies[i]", f, "not in (0, 0.5) cycles per sample");
  }
  if (!(amplitude > 0.0) || !std::isfinite(amplitude)) {
    fail(kType, "amplitude", amplitude, "not in (0, inf)");
  }
  if (phases < 1 || phases > 64) fail(kType, "phases", phases, "not in [1, 64]");
  if (refinements > 16) fail(kType, "refinements", refinements, "not in [0, 16]");
  if (!(step > 1.0) || !std::isfinite(step)) fail(kType, "step", step, "not in (1, inf)");
  if (max_imfs < 1) fail(kType, "max_imfs", max_imfs, "not in [1, inf)");
  if (!(sift_threshold >= 0.0) || !std::isfinite(sift_threshold)) {
    fail(kType, "sift_threshold", sift_threshold, "not in [0, inf)");
  }
  for (double o : orders) {
    if (!(o > 0.0) || !std::isfinite(o)) fail(kType, "orders[i]", o, "not in (0, inf)");
  }
  if (!orders.empty()) {
    for (std::size_t i = 0; i < shaft_angle.size(); ++i) {
      if (!std::isfinite(shaft_angle[i])) {
        throw std::invalid_argument(std::string(kType) + ": shaft_angle[" + format_value(i) +
                                    "] is not finite");
      }
    }
    for (double o : orders) {
      for (std::size_t i = 1; i < shaft_angle.size(); ++i) {
        if (o * std::abs(shaft_angle[i] - shaft_angle[i - 1]) >= std::numbers::pi) {
          const double cycles =
              o * std::abs(shaft_angle[i] - shaft_angle[i - 1]) / std::numbers::pi / 2.0;
          throw std::invalid_argument(std::string(kType) + ": the mask of order " +
                                      format_value(o) + " reaches Nyquist at sample " +
                                      format_value(i) + " (" + format_value(cycles) +
                                      " cycles per sample; at most 0.5)");
        }
      }
    }
  }
}

namespace detail {

MaskScratch::MaskScratch(std::size_t n, std::size_t phases)
    : work(n), acc(n), sifted(n), phase_imfs(n * phases), source(n), ceiling(n), cols(phases) {}

MaskedImf masked_imf(const double* in, double* out, Workspace& ws, const EmdOptions& opts,
                     const MaskOptions& mask, std::size_t k, double freq, double amp,
                     MaskScratch& s) {
  const std::size_t n = ws.n;
  const bool tracked = !mask.orders.empty();
  const bool adaptive = tracked || mask.adaptive;
  // np.linspace(0, 2 pi, P + 1)[:P]: i * step + 0.
  const double phase_step = 2.0 * std::numbers::pi / static_cast<double>(mask.phases);
  const double order = tracked ? mask.orders[k] : 0.0;
  // The adaptive rule tightens Rilling's thresholds five times: the envelopes' amplitude
  // includes the mask's (about the signal's own size), so |mean| / amplitude falls below the
  // plain thresholds long before the mean of what is under the mask is small (measured on two
  // tones at ratios 0.7 and 0.8: correlations 0.90-0.98 with the plain thresholds, >= 0.99
  // with these; docs/conventions-emd.md).
  EmdOptions tight = opts;
  if (adaptive && opts.sifting.rule == StopRule::rilling) {
    tight.sifting.theta1 /= 5.0;
    tight.sifting.theta2 /= 5.0;
    tight.sifting.alpha /= 5.0;
  }
  const EmdOptions& so = adaptive ? tight : opts;
  MaskedImf res;
  res.stats.converged = true;
  // One extraction from `src` into dst with the mask of order `ord` (fixed masks: of
  // frequency `f`, cycles per sample); order masks repeat it on their own IMF, each time
  // giving back to the residue what the mask rejects.
  const auto extract = [&](const double* src, double* dst, double ord, double f) {
    if (adaptive) local_amplitude(src, n, mask, ord, f, s.amp_track);
    const double w = f * 2.0 * std::numbers::pi;
    for (std::size_t p = 0; p < mask.phases; ++p) {
      const double phi = static_cast<double>(p) * phase_step;
      double* m = s.work.data();
      if (tracked) {
        const double* angle = mask.shaft_angle.data();
        const double* a = s.amp_track.data();
        for (std::size_t i = 0; i < n; ++i) m[i] = a[i] * std::cos(ord * angle[i] + phi);
      } else if (adaptive) {
        const double* a = s.amp_track.data();
        for (std::size_t i = 0; i < n; ++i) {
          m[i] = a[i] * std::cos(w * static_cast<double>(i) + phi);
        }
      } else {
        for (std::size_t i = 0; i < n; ++i) {
          m[i] = amp * std::cos(w * static_cast<double>(i) + phi);
        }
      }
      for (std::size_t i = 0; i < n; ++i) s.acc[i] = src[i] + m[i];
      const SiftResult r = sift_imf(s.acc.data(), s.sifted.data(), ws, so);
      if (!r.extracted) std::copy(s.acc.begin(), s.acc.end(), s.sifted.begin());
      res.go_on |= r.extracted && r.stats.stop != SiftStop::few_extrema;
      double* col = s.phase_imfs.data() + p * n;
      for (std::size_t i = 0; i < n; ++i) col[i] = s.sifted[i] - m[i];
      s.cols[p] = col;
      res.stats.siftings += r.stats.siftings;
      res.stats.converged =
          res.stats.converged && (!r.extracted || r.stats.stop != SiftStop::max_siftings);
      res.stats.stop = r.stats.stop;
    }
    // np.mean(axis=1): the row sums, numpy's order, over P.
    for (std::size_t i = 0; i < n; ++i) {
      dst[i] = numpy_row_sum(s.cols.data(), mask.phases, i) / static_cast<double>(mask.phases);
    }
  };
  extract(in, out, order, freq);
  for (std::size_t r = 0; adaptive && r < mask.refinements; ++r) {
    std::copy(out, out + n, s.source.begin());
    extract(s.source.data(), out, order, freq);
  }
  // The ceiling (adaptive rule, first IMF): a masked sifting takes everything above its mask,
  // so the first IMF also holds what lies far above the component: other orders, modes rung by
  // clutch events. A small tone far above moves the instantaneous frequency a lot (by its
  // amplitude ratio times the frequency gap: the shift's modes at 345-367 Hz swing the order-4
  // IMF's by +-1.3 Hz at 281-303 Hz, and the marginal's order-4 peak sits on the swing's top,
  // 64.5 Hz), so one more masked extraction an octave above takes it out of the IMF. The caller
  // keeps it out of the later IMFs' sifting (they would take it up again) and in the residue.
  // Skipped where the octave reaches Nyquist. Later IMFs need none: the first took all above.
  if (adaptive && k == 0 && ceiling_fits(mask, kCeiling * order, kCeiling * freq, n)) {
    std::copy(out, out + n, s.source.begin());
    double* above = s.ceiling.data();
    // Its siftings count; what stopped the IMF and whether it may go on stay the IMF's own.
    const bool go_on = res.go_on;
    const SiftStop stop = res.stats.stop;
    extract(s.source.data(), above, kCeiling * order, kCeiling * freq);
    res.go_on = go_on;
    res.stats.stop = stop;
    res.above = above;
    for (std::size_t i = 0; i < n; ++i) out[i] = s.source[i] - above[i];
  }
  return res;
}

namespace {

// The automatic rule's starting masks: the strongest peaks of x's Hann-windowed periodogram
// (interpolated), those at least 1/10 of the largest in amplitude (-20 dB) and as prominent,
// highest frequency first, at most max_masks.
std::vector<double> spectral_peaks(const double* x, std::size_t n, std::size_t max_masks) {
  const std::vector<double> w = fft::make_window({}, n);
  std::vector<double> xw(n);
  for (std::size_t i = 0; i < n; ++i) xw[i] = x[i] * w[i];
  const fft::RealPlan plan(n);
  std::vector<std::complex<double>> spec(plan.spectrum_size());
  plan.forward(xw, spec);
  std::vector<double> mag(spec.size()), freqs(spec.size());
  double top = 0.0;
  for (std::size_t b = 0; b < spec.size(); ++b) {
    mag[b] = std::abs(spec[b]);
    freqs[b] = static_cast<double>(b) / static_cast<double>(n);
    if (b > 0) top = std::max(top, mag[b]);
  }
  fft::PeakOptions po;
  po.band.fmin = 1.5 / static_cast<double>(n);  // above the DC bin
  po.max_peaks = max_masks;
  po.min_prominence = 0.1 * top;
  std::vector<double> out;
  for (const fft::Peak& p : fft::find_peaks(mag, freqs, po)) {
    if (p.amplitude >= 0.1 * top && p.frequency > 0.0 && p.frequency < 0.5) {
      out.push_back(p.frequency);
    }
  }
  std::sort(out.rbegin(), out.rend());
  return out;
}

// The mean frequency of an IMF, cycles per sample: its zero crossings over 2 n.
double mean_frequency(const double* c, std::size_t n) noexcept {
  std::size_t z = 0;
  for (std::size_t i = 1; i < n; ++i)
    z += static_cast<std::size_t>((c[i - 1] < 0.0) != (c[i] < 0.0));
  return static_cast<double>(z) / (2.0 * static_cast<double>(n));
}

}  // namespace

std::vector<double> auto_mask_frequencies(const double* x, std::size_t n, const EmdOptions& opts,
                                          const MaskOptions& mask) {
  std::vector<double> f = spectral_peaks(x, n, mask.max_imfs);
  if (f.empty()) return f;
  // Iterated masking (after Fosso & Molinas 2018): decompose with the masks, move each mask to
  // its IMF's own mean frequency, until no mask moves by more than 0.1 % (or 10 rounds).
  MaskOptions m = mask;
  m.automatic = false;
  for (int round = 0; round < 10; ++round) {
    m.frequencies = f;
    m.max_imfs = f.size();
    const Decomposition d = mask_emd(std::span<const double>(x, n), opts, m);
    double moved = 0.0;
    std::vector<double> g = f;
    for (std::size_t k = 0; k < d.size() && k < f.size(); ++k) {
      const double fk = mean_frequency(d.imfs.col(static_cast<Eigen::Index>(k)).data(), n);
      if (fk > 0.0 && fk < 0.5) {
        moved = std::max(moved, std::abs(fk - f[k]) / f[k]);
        g[k] = fk;
      }
    }
    f = g;
    if (moved < 1e-3) break;
  }
  return f;
}

std::vector<double> mask_frequencies(const double* x, Workspace& ws, const EmdOptions& opts,
                                     const MaskOptions& mask) {
  if (!mask.orders.empty()) return {};
  if (mask.automatic) return auto_mask_frequencies(x, ws.n, opts, mask);
  if (!mask.frequencies.empty()) return mask.frequencies;
  const std::size_t n = ws.n;
  std::vector<double> first(n), freqs;
  (void)next_imf(x, first.data(), ws, opts);
  const double z =
      static_cast<double>(sign_changes(first.data(), n)) / static_cast<double>(n) / 4.0;
  for (std::size_t k = 0; k < mask.max_imfs; ++k) {
    freqs.push_back(z / std::pow(mask.step, static_cast<double>(k)));
  }
  return freqs;
}

std::size_t mask_count(const MaskOptions& mask, const std::vector<double>& freqs) noexcept {
  const std::size_t listed = mask.orders.empty() ? freqs.size() : mask.orders.size();
  return std::min(mask.max_imfs, listed);
}

void check_mask_length(const MaskOptions& mask, std::size_t n, const char* fn) {
  if (!mask.orders.empty() && mask.shaft_angle.size() != n) {
    throw std::invalid_argument(std::string(fn) + ": shaft_angle has " +
                                format_value(mask.shaft_angle.size()) + " values for a signal of " +
                                format_value(n) + " samples");
  }
}

}  // namespace detail

Decomposition mask_emd(std::span<const double> x, const EmdOptions& opts, const MaskOptions& mask) {
  opts.validate();
  mask.validate();
  detail::check_finite(x, "hht::mask_emd");
  const std::size_t n = x.size();
  std::vector<double> imfs, residual(x.begin(), x.end());
  std::vector<ImfStats> stats;
  if (n <= 3) return detail::assemble(x, imfs, 0, residual, {}, DecompositionStop::too_few_samples);
  detail::check_mask_length(mask, n, "hht::mask_emd");
  detail::Workspace ws(n, opts);
  const std::vector<double> freqs = detail::mask_frequencies(x.data(), ws, opts, mask);
  const std::size_t kmax = detail::mask_count(mask, freqs);
  detail::MaskScratch scratch(n, mask.phases);
  std::vector<double> aside;  // the ceilings' parts: in the residue, not sifted again
  std::vector<double> sifted_from;
  double sd = detail::numpy_std(x.data(), n);
  DecompositionStop stop = DecompositionStop::max_imfs;
  for (std::size_t k = 0; k < kmax; ++k) {
    if (k > 0) sd = detail::numpy_std(imfs.data() + (k - 1) * n, n);
    imfs.resize((k + 1) * n);
    double* imf = imfs.data() + k * n;
    const detail::MaskedImf m =
        detail::masked_imf(aside.empty() ? residual.data() : sifted_from.data(), imf, ws, opts,
                           mask, k, freqs.empty() ? 0.0 : freqs[k], mask.amplitude * sd, scratch);
    ImfStats st = m.stats;
    const detail::ExtremaCounts c = detail::count_extrema(imf, n, ws.rule);
    st.maxima = c.maxima;
    st.minima = c.minima;
    st.zero_crossings = c.zero_crossings;
    stats.push_back(st);
    // The residue: x - imf.sum(axis=1), in numpy's order.
    std::vector<const double*> cols(k + 1);
    for (std::size_t j = 0; j <= k; ++j) cols[j] = imfs.data() + j * n;
    for (std::size_t i = 0; i < n; ++i)
      residual[i] = x[i] - detail::numpy_row_sum(cols.data(), k + 1, i);
    if (m.above != nullptr) {
      aside.resize(n, 0.0);
      for (std::size_t i = 0; i < n; ++i) aside[i] += m.above[i];
    }
    if (k + 1 == kmax) break;
    if (!aside.empty()) {
      // What the next IMF is sifted from; the residue returned keeps the ceilings' parts.
      sifted_from.resize(n);
      for (std::size_t i = 0; i < n; ++i) sifted_from[i] = residual[i] - aside[i];
    }
    double l1 = 0.0;
    for (std::size_t i = 0; i < n; ++i) l1 += std::abs(imf[i]);
    if (l1 < mask.sift_threshold) {
      stop = DecompositionStop::small_residue;
      break;
    }
    if (!m.go_on) {
      stop = DecompositionStop::few_extrema;
      break;
    }
  }
  const std::size_t k = stats.size();  // before stats is moved from
  return detail::assemble(x, imfs, k, residual, std::move(stats), stop);
}

Decomposition in_angle_domain(std::span<const double> x, const MaskOptions& mask,
                              const FixedMaskRun& run) {
  const char* fn = "hht::in_angle_domain";
  mask.validate();
  detail::check_finite(x, fn);
  if (mask.orders.empty()) {
    throw std::invalid_argument(std::string(fn) + ": needs order masks (orders is empty)");
  }
  const std::size_t n = x.size();
  detail::check_mask_length(mask, n, fn);
  if (n <= 3) return run(x, mask);
  const std::vector<double>& phi = mask.shaft_angle;
  // The angle must increase strictly (or decrease strictly: a shaft turning backwards is the
  // same problem mirrored); the finest uniform step is the slowest sample's.
  const double sense = phi[n - 1] >= phi[0] ? 1.0 : -1.0;
  std::vector<double> u(n);  // the angle, increasing
  double slowest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    u[i] = sense * phi[i];
    if (i > 0) {
      if (!(u[i] > u[i - 1])) {
        throw std::invalid_argument(std::string(fn) +
                                    ": the angle domain needs a shaft turning one way; the "
                                    "shaft angle stands still or turns back at sample " +
                                    detail::format_value(i));
      }
      slowest = std::min(slowest, u[i] - u[i - 1]);
    }
  }
  const double span = u[n - 1] - u[0];
  // At most 16 n samples (a shaft 16 times slower somewhere than on average): beyond that the
  // resampled signal would cost more than the decomposition is worth.
  const double steps = std::ceil(span / slowest);
  if (!(steps <= 16.0 * static_cast<double>(n))) {
    throw std::invalid_argument(std::string(fn) + ": the angle domain would need " +
                                detail::format_value(steps) + " samples for " +
                                detail::format_value(n) +
                                " (the shaft is nearly at rest somewhere); use the time domain");
  }
  const auto m = static_cast<std::size_t>(steps) + 1;
  const double step = span / static_cast<double>(m - 1);
  std::vector<double> theta(m);
  for (std::size_t j = 0; j < m; ++j) theta[j] = u[0] + step * static_cast<double>(j);
  theta[m - 1] = u[n - 1];
  const std::vector<double> y = interpolate(Spline::not_a_knot, u, x, theta);
  // Every order is a constant frequency there: orders[k] step / (2 pi) cycles per sample.
  MaskOptions fixed = mask;
  fixed.frequencies.clear();
  for (const double o : mask.orders)
    fixed.frequencies.push_back(o * step / (2.0 * std::numbers::pi));
  fixed.orders.clear();
  fixed.shaft_angle.clear();
  fixed.automatic = false;
  fixed.adaptive = true;
  fixed.max_imfs = std::min(mask.max_imfs, mask.orders.size());
  const Decomposition d = run(y, fixed);
  Eigen::MatrixXd imfs(static_cast<Eigen::Index>(n), d.imfs.cols());
  Eigen::VectorXd residual =
      Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(n));
  for (Eigen::Index k = 0; k < d.imfs.cols(); ++k) {
    const std::vector<double> back =
        interpolate(Spline::not_a_knot, theta, std::span<const double>(d.imfs.col(k).data(), m), u);
    for (std::size_t i = 0; i < n; ++i) {
      imfs(static_cast<Eigen::Index>(i), k) = back[i];
      residual[static_cast<Eigen::Index>(i)] -= back[i];
    }
  }
  return detail::assemble(x, std::move(imfs), std::move(residual), d.stats, d.stop);
}

}  // namespace sift::hht
