// SPDX-License-Identifier: GPL-2.0-or-later
// Validation of the options: one message per field, "hht::<Type>: <field> = <value> not in
// <range>" (Essentia's range grammar).
#include "sift/hht/options.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace sift::hht {
namespace {

template <class T>
[[noreturn]] void fail(const char* type, const char* field, T value, const char* range) {
  std::ostringstream os;
  os.precision(17);
  os << "hht::" << type << ": " << field << " = " << value << " not in " << range;
  throw std::invalid_argument(os.str());
}

}  // namespace

void SiftingOptions::validate() const {
  constexpr const char* kType = "SiftingOptions";
  if (fixed_siftings < 1) fail(kType, "sifting.fixed_siftings", fixed_siftings, "[1, inf)");
  if (s_number < 1) fail(kType, "sifting.s_number", s_number, "[1, inf)");
  if (!(sd_threshold > 0.0) || !std::isfinite(sd_threshold)) {
    fail(kType, "sifting.sd_threshold", sd_threshold, "(0, inf)");
  }
  if (!(theta1 > 0.0) || !std::isfinite(theta1)) fail(kType, "sifting.theta1", theta1, "(0, inf)");
  if (!(theta2 >= theta1) || !std::isfinite(theta2)) {
    fail(kType, "sifting.theta2", theta2, "[theta1, inf)");
  }
  if (!(alpha >= 0.0 && alpha <= 1.0)) fail(kType, "sifting.alpha", alpha, "[0, 1]");
  if (!(svar_threshold > 0.0) || !std::isfinite(svar_threshold)) {
    fail(kType, "sifting.svar_threshold", svar_threshold, "(0, inf)");
  }
  if (!(energy_ratio_threshold > 0.0) || !std::isfinite(energy_ratio_threshold)) {
    fail(kType, "sifting.energy_ratio_threshold", energy_ratio_threshold, "(0, inf)");
  }
  if (max_siftings < 1) fail(kType, "sifting.max_siftings", max_siftings, "[1, inf)");
  switch (rule) {
    case StopRule::fixed:
    case StopRule::s_number:
    case StopRule::fix_h:
    case StopRule::cauchy_sd:
    case StopRule::rilling:
    case StopRule::pyemd:
      return;
  }
  fail(kType, "sifting.rule", static_cast<int>(rule),
       "{fixed, s_number, fix_h, cauchy_sd, rilling, pyemd}");
}

void EmdOptions::validate() const {
  constexpr const char* kType = "EmdOptions";
  sifting.validate();
  if (mirror_extrema < 1 || mirror_extrema > 64) {
    fail(kType, "mirror_extrema", mirror_extrema, "[1, 64]");
  }
  if (!(max_energy_ratio_db >= 0.0) || !std::isfinite(max_energy_ratio_db)) {
    fail(kType, "max_energy_ratio_db", max_energy_ratio_db, "[0, inf)");
  }
  if (!(amplitude_floor >= 0.0 && amplitude_floor < 1.0)) {
    fail(kType, "amplitude_floor", amplitude_floor, "[0, 1)");
  }
  if (!(range_threshold >= 0.0) || !std::isfinite(range_threshold)) {
    fail(kType, "range_threshold", range_threshold, "[0, inf)");
  }
  if (!(total_power_threshold >= 0.0) || !std::isfinite(total_power_threshold)) {
    fail(kType, "total_power_threshold", total_power_threshold, "[0, inf)");
  }
  switch (convention) {
    case Convention::sift:
    case Convention::emdm:
    case Convention::pyemd:
    case Convention::libeemd:
    case Convention::emd_package:
      break;
    default:
      fail(kType, "convention", static_cast<int>(convention),
           "{sift, emdm, pyemd, libeemd, emd_package}");
  }
  switch (spline) {
    case Spline::not_a_knot:
    case Spline::natural:
    case Spline::pchip:
    case Spline::akima:
      break;
    default:
      fail(kType, "spline", static_cast<int>(spline), "{not_a_knot, natural, pchip, akima}");
  }
  switch (boundary) {
    case Boundary::mirror:
    case Boundary::linear_extrapolation:
    case Boundary::none:
    case Boundary::antisymmetric:
    case Boundary::reflect_extrema:
      break;
    default:
      fail(kType, "boundary", static_cast<int>(boundary),
           "{mirror, linear_extrapolation, none, antisymmetric, reflect_extrema}");
  }
}

void EnsembleOptions::validate() const {
  constexpr const char* kType = "EnsembleOptions";
  emd.validate();
  if (ensemble_size < 1) fail(kType, "ensemble_size", ensemble_size, "[1, inf)");
  if (!(noise_strength >= 0.0) || !std::isfinite(noise_strength)) {
    fail(kType, "noise_strength", noise_strength, "[0, inf)");
  }
  if (threads > 4096) fail(kType, "threads", threads, "[0, 4096]");
  if (mask) mask->validate();
}

}  // namespace sift::hht
