// SPDX-License-Identifier: GPL-2.0-or-later
// Window definitions after scipy.signal.windows (general_cosine, kaiser, tukey) and the
// correction factors of Heinzel, Rüdiger & Schilling, "Spectrum and spectral density estimation
// by the DFT" (2002), section 9.
#include "sift/fft/window.hpp"

#include <array>
#include <cmath>
#include <numbers>

#include "check.hpp"

namespace sift::fft {
namespace {

/// sum_k (-1)^k a_k cos(2 pi k j / m), j in [0, count): a symmetric cosine-sum window of
/// length m + 1, truncated to `count` samples.
template <std::size_t K>
void cosine_sum(const std::array<double, K>& a, std::size_t m, std::span<double> w) {
  const double step = 2.0 * std::numbers::pi / static_cast<double>(m);
  for (std::size_t j = 0; j < w.size(); ++j) {
    double v = 0.0;
    double sign = 1.0;
    for (std::size_t k = 0; k < K; ++k, sign = -sign)
      v += sign * a[k] * std::cos(step * static_cast<double>(k * j));
    w[j] = v;
  }
}

void kaiser(double beta, std::size_t m, std::span<double> w) {
  const double half = static_cast<double>(m) / 2.0;
  const double norm = std::cyl_bessel_i(0.0, beta);
  for (std::size_t j = 0; j < w.size(); ++j) {
    const double r = (static_cast<double>(j) - half) / half;
    w[j] = std::cyl_bessel_i(0.0, beta * std::sqrt(std::max(0.0, 1.0 - r * r))) / norm;
  }
}

void tukey(double alpha, std::size_t m, std::span<double> w) {
  const double pi = std::numbers::pi;
  for (std::size_t j = 0; j < w.size(); ++j) {
    const double x = static_cast<double>(j) / static_cast<double>(m);  // [0, 1]
    if (x < alpha / 2.0)
      w[j] = 0.5 * (1.0 + std::cos(pi * (2.0 * x / alpha - 1.0)));
    else if (x > 1.0 - alpha / 2.0)
      w[j] = 0.5 * (1.0 + std::cos(pi * (2.0 * x / alpha - 2.0 / alpha + 1.0)));
    else
      w[j] = 1.0;
  }
}

}  // namespace

void WindowSpec::validate() const {
  detail::require(std::isfinite(beta) && beta >= 0.0 && beta <= 100.0, "fft::WindowSpec", "beta",
                  beta, "not in [0, 100]");
  detail::require(std::isfinite(alpha) && alpha >= 0.0 && alpha <= 1.0, "fft::WindowSpec", "alpha",
                  alpha, "not in [0, 1]");
}

std::vector<double> make_window(const WindowSpec& spec, std::size_t n) {
  spec.validate();
  detail::require(n >= 1, "fft::make_window", "n", n, "not in [1, inf)");
  std::vector<double> w(n, 1.0);
  if (n == 1) return w;
  // A periodic window of n samples is the symmetric window of n + 1 samples minus its last.
  const std::size_t m = spec.symmetry == Symmetry::periodic ? n : n - 1;
  switch (spec.kind) {
    case Window::rectangular:
      break;
    case Window::hann:
      cosine_sum(std::array{0.5, 0.5}, m, w);
      break;
    case Window::hamming:
      cosine_sum(std::array{0.54, 0.46}, m, w);
      break;
    case Window::blackman:
      cosine_sum(std::array{0.42, 0.50, 0.08}, m, w);
      break;
    case Window::blackman_harris:
      cosine_sum(std::array{0.35875, 0.48829, 0.14128, 0.01168}, m, w);
      break;
    case Window::flat_top:
      cosine_sum(std::array{0.21557895, 0.41663158, 0.277263158, 0.083578947, 0.006947368}, m, w);
      break;
    case Window::kaiser:
      kaiser(spec.beta, m, w);
      break;
    case Window::tukey:
      if (spec.alpha >= 1.0)
        cosine_sum(std::array{0.5, 0.5}, m, w);
      else if (spec.alpha > 0.0)
        tukey(spec.alpha, m, w);
      break;
  }
  return w;
}

WindowFactors window_factors(std::span<const double> w) {
  detail::require(!w.empty(), "fft::window_factors", "w.size()", w.size(), "not in [1, inf)");
  WindowFactors f;
  for (double v : w) {
    f.sum += v;
    f.sum_squares += v * v;
  }
  detail::require(f.sum != 0.0 && std::isfinite(f.sum), "fft::window_factors", "sum(w)", f.sum,
                  "must be finite and non-zero");
  const auto n = static_cast<double>(w.size());
  f.coherent_gain = f.sum / n;
  f.amplitude_correction = n / f.sum;
  f.energy_correction = std::sqrt(n / f.sum_squares);
  f.enbw_bins = n * f.sum_squares / (f.sum * f.sum);
  return f;
}

namespace {
using WindowName = detail::Named<Window>;
constexpr std::array kWindowNames{
    WindowName{"rectangular", Window::rectangular},
    WindowName{"hann", Window::hann},
    WindowName{"hamming", Window::hamming},
    WindowName{"blackman", Window::blackman},
    WindowName{"blackman_harris", Window::blackman_harris},
    WindowName{"flat_top", Window::flat_top},
    WindowName{"kaiser", Window::kaiser},
    WindowName{"tukey", Window::tukey},
    // aliases (scipy / numpy spellings); never returned by to_string()
    WindowName{"boxcar", Window::rectangular},
    WindowName{"rect", Window::rectangular},
    WindowName{"hanning", Window::hann},
    WindowName{"blackmanharris", Window::blackman_harris},
    WindowName{"flattop", Window::flat_top},
};

constexpr std::array kSymmetryNames{detail::Named<Symmetry>{"periodic", Symmetry::periodic},
                                    detail::Named<Symmetry>{"symmetric", Symmetry::symmetric}};
}  // namespace

std::string to_string(Window w) { return detail::name_of(kWindowNames, w); }
Window parse_window(std::string_view name) {
  return detail::value_of(kWindowNames, name, "fft::parse_window");
}
std::string to_string(Symmetry s) { return detail::name_of(kSymmetryNames, s); }
Symmetry parse_symmetry(std::string_view name) {
  return detail::value_of(kSymmetryNames, name, "fft::parse_symmetry");
}

}  // namespace sift::fft
