// SPDX-License-Identifier: GPL-2.0-or-later
// Presets reproducing the documented defaults of other EMD implementations. Each setting's
// source is in docs/conventions-emd.md.
#include "sift/hht/presets.hpp"

#include <array>
#include <string>

#include "check.hpp"

namespace sift::hht {
namespace {

constexpr std::array<std::string_view, 6> kNames = {"default", "rilling", "pyemd",
                                                    "libeemd", "emd",     "matlab"};

}  // namespace

std::span<const std::string_view> preset_names() noexcept { return kNames; }

EmdOptions preset(std::string_view name) {
  EmdOptions o;
  if (name == "default") return o;
  if (name == "rilling") {
    // emd.m (G. Rilling, 3.2007) with its defaults: stop [0.05, 0.5, 0.05] with
    // |zeros - extrema| <= 1, MAXITERATIONS 2000, MAXMODES 0 (none), NBSYM 2, INTERP 'spline',
    // "too small amplitude" below 1e-10 max|x|.
    o.max_imfs = kUnlimitedImfs;
    o.sifting = {.rule = StopRule::rilling,
                 .theta1 = 0.05,
                 .theta2 = 0.5,
                 .alpha = 0.05,
                 .max_siftings = 2000};
    o.spline = Spline::not_a_knot;
    o.boundary = Boundary::mirror;
    o.mirror_extrema = 2;
    o.amplitude_floor = 1e-10;
    o.convention = Convention::emdm;
    return o;
  }
  if (name == "pyemd") {
    // PyEMD 1.10.2 EMD() with every default: spline_kind 'cubic' (scipy CubicSpline, three
    // knots natural), nbsym 2, extrema 'simple', check_imf with svar_thr 0.001, std_thr 0.2,
    // energy_ratio_thr 0.2 and |extrema - zero crossings| < 2, MAX_ITERATION 1000 (at most 999
    // siftings), end_condition range_thr 0.001 and total_power_thr 0.005, max_imf -1.
    o.amplitude_floor = 0.0;
    o.max_imfs = kUnlimitedImfs;
    o.sifting = {.rule = StopRule::pyemd,
                 .sd_threshold = 0.2,
                 .svar_threshold = 0.001,
                 .energy_ratio_threshold = 0.2,
                 .max_siftings = 999};
    o.spline = Spline::not_a_knot;
    o.boundary = Boundary::mirror;
    o.mirror_extrema = 2;
    o.range_threshold = 0.001;
    o.total_power_threshold = 0.005;
    o.convention = Convention::pyemd;
    return o;
  }
  if (name == "libeemd") {
    // libeemd 1.4.1 emd() with pyeemd's defaults: S-number 4 (stable counts, then an IMF),
    // num_siftings 50, end samples as knots with linear extrapolation, floor(log2 n) rows.
    o.amplitude_floor = 0.0;
    o.max_imfs = 0;
    o.sifting = {.rule = StopRule::s_number, .s_number = 4, .max_siftings = 50};
    o.spline = Spline::not_a_knot;
    o.boundary = Boundary::linear_extrapolation;
    o.convention = Convention::libeemd;
    return o;
  }
  if (name == "emd") {
    // The emd package 0.4 (A. J. Quinn), emd.sift.sift with every default: sd stop 0.1,
    // max_iters 1000, splrep envelopes (not-a-knot) over get_padded_extrema (pad_width 2,
    // reflected positions, repeated values), strict extrema, sift_thresh 1e-8, the trend as
    // the last IMF.
    o.amplitude_floor = 0.0;
    o.max_imfs = kUnlimitedImfs;
    o.sifting = {.rule = StopRule::cauchy_sd, .sd_threshold = 0.1, .max_siftings = 1000};
    o.spline = Spline::not_a_knot;
    o.boundary = Boundary::reflect_extrema;
    o.total_power_threshold = 1e-8;
    o.convention = Convention::emd_package;
    return o;
  }
  if (name == "matlab") {
    // MATLAB emd (R2018a+): SiftRelativeTolerance 0.2 (Cauchy), SiftMaxIterations 100,
    // MaxNumIMF 10, MaxEnergyRatio 20, Interpolation 'spline'.
    o.amplitude_floor = 0.0;
    o.max_imfs = 10;
    o.sifting = {.rule = StopRule::cauchy_sd, .sd_threshold = 0.2, .max_siftings = 100};
    o.spline = Spline::not_a_knot;
    o.boundary = Boundary::mirror;
    o.max_energy_ratio_db = 20.0;
    return o;
  }
  std::string known;
  for (auto k : kNames) known += (known.empty() ? "" : ", ") + std::string(k);
  detail::fail("hht::preset", "name", "\"" + std::string(name) + "\"", "not in {" + known + "}");
}

}  // namespace sift::hht
