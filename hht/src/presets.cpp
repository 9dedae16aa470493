// SPDX-License-Identifier: GPL-2.0-or-later
// Presets reproducing the documented defaults of other EMD implementations. Each setting's
// source is in docs/conventions-emd.md.
#include "sift/hht/presets.hpp"

#include <array>
#include <stdexcept>
#include <string>

namespace sift::hht {
namespace {

constexpr std::array<std::string_view, 5> kNames = {"default", "rilling", "pyemd", "libeemd",
                                                    "matlab"};

}  // namespace

std::span<const std::string_view> preset_names() noexcept { return kNames; }

EmdOptions preset(std::string_view name) {
  EmdOptions o;
  if (name == "default") return o;
  if (name == "rilling") {
    // emd.m (Rilling, Flandrin & Goncalves 2003): stop [0.05, 0.5, 0.05], MAXITERATIONS 2000,
    // MAXMODES Inf, NBSYM 2, INTERP 'spline' (not-a-knot).
    o.max_imfs = kUnlimitedImfs;
    o.sifting = {.rule = StopRule::rilling,
                 .theta1 = 0.05,
                 .theta2 = 0.5,
                 .alpha = 0.05,
                 .max_siftings = 2000};
    o.spline = Spline::not_a_knot;
    o.boundary = Boundary::mirror;
    o.mirror_extrema = 2;
    return o;
  }
  if (name == "pyemd") {
    // PyEMD EMD(): spline_kind 'cubic' (scipy interp1d cubic, not-a-knot), nbsym 2 with the
    // emd.m mirror rule, 'simple' extrema, MAX_ITERATION 1000, Cauchy-type test std_thr 0.2,
    // max_imf -1 (no cap).
    o.max_imfs = kUnlimitedImfs;
    o.sifting = {.rule = StopRule::cauchy_sd, .sd_threshold = 0.2, .max_siftings = 1000};
    o.spline = Spline::not_a_knot;
    o.boundary = Boundary::mirror;
    o.mirror_extrema = 2;
    return o;
  }
  if (name == "libeemd") {
    // libeemd: S-number 4, num_siftings 50, own not-a-knot spline, end points by linear
    // extrapolation clipped by the end sample, emd_num_imfs = floor(log2 n) components.
    o.max_imfs = 0;
    o.sifting = {.rule = StopRule::s_number, .s_number = 4, .max_siftings = 50};
    o.spline = Spline::not_a_knot;
    o.boundary = Boundary::linear_extrapolation;
    return o;
  }
  if (name == "matlab") {
    // MATLAB emd (R2018a+): SiftRelativeTolerance 0.2 (Cauchy), SiftMaxIterations 100,
    // MaxNumIMF 10, MaxEnergyRatio 20, Interpolation 'spline'.
    o.max_imfs = 10;
    o.sifting = {.rule = StopRule::cauchy_sd, .sd_threshold = 0.2, .max_siftings = 100};
    o.spline = Spline::not_a_knot;
    o.boundary = Boundary::mirror;
    o.max_energy_ratio_db = 20.0;
    return o;
  }
  std::string known;
  for (auto k : kNames) known += (known.empty() ? "" : ", ") + std::string(k);
  throw std::invalid_argument("hht::preset: name = \"" + std::string(name) + "\" not in {" + known +
                              "}");
}

}  // namespace sift::hht
