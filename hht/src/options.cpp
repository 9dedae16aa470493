// SPDX-License-Identifier: GPL-2.0-or-later
// Validation of the options: one message per field, "hht::<Type>: <field> = <value> not in
// <range>" (Essentia's range grammar); the names of the options' enums.
#include "sift/hht/options.hpp"

#include <array>
#include <cmath>
#include <string>

#include "check.hpp"

namespace sift::hht {
namespace {

using detail::fail;

constexpr std::array kSplineNames{
    detail::Named<Spline>{"not_a_knot", Spline::not_a_knot},
    detail::Named<Spline>{"natural", Spline::natural},
    detail::Named<Spline>{"pchip", Spline::pchip},
    detail::Named<Spline>{"akima", Spline::akima},
};
constexpr std::array kBoundaryNames{
    detail::Named<Boundary>{"mirror", Boundary::mirror},
    detail::Named<Boundary>{"linear_extrapolation", Boundary::linear_extrapolation},
    detail::Named<Boundary>{"none", Boundary::none},
    detail::Named<Boundary>{"antisymmetric", Boundary::antisymmetric},
    detail::Named<Boundary>{"reflect_extrema", Boundary::reflect_extrema},
};
constexpr std::array kStopRuleNames{
    detail::Named<StopRule>{"fixed", StopRule::fixed},
    detail::Named<StopRule>{"s_number", StopRule::s_number},
    detail::Named<StopRule>{"fix_h", StopRule::fix_h},
    detail::Named<StopRule>{"cauchy_sd", StopRule::cauchy_sd},
    detail::Named<StopRule>{"rilling", StopRule::rilling},
    detail::Named<StopRule>{"pyemd", StopRule::pyemd},
};
constexpr std::array kConventionNames{
    detail::Named<Convention>{"sift", Convention::sift},
    detail::Named<Convention>{"emdm", Convention::emdm},
    detail::Named<Convention>{"pyemd", Convention::pyemd},
    detail::Named<Convention>{"libeemd", Convention::libeemd},
    detail::Named<Convention>{"emd_package", Convention::emd_package},
};

}  // namespace

std::string to_string(Spline s) { return detail::name_of(kSplineNames, s); }
Spline parse_spline(std::string_view name) {
  return detail::value_of(kSplineNames, name, "hht::parse_spline");
}
std::string to_string(Boundary b) { return detail::name_of(kBoundaryNames, b); }
Boundary parse_boundary(std::string_view name) {
  return detail::value_of(kBoundaryNames, name, "hht::parse_boundary");
}
std::string to_string(StopRule r) { return detail::name_of(kStopRuleNames, r); }
StopRule parse_stop_rule(std::string_view name) {
  return detail::value_of(kStopRuleNames, name, "hht::parse_stop_rule");
}
std::string to_string(Convention c) { return detail::name_of(kConventionNames, c); }
Convention parse_convention(std::string_view name) {
  return detail::value_of(kConventionNames, name, "hht::parse_convention");
}

void SiftingOptions::validate() const {
  constexpr const char* kType = "hht::SiftingOptions";
  if (fixed_siftings < 1) fail(kType, "sifting.fixed_siftings", fixed_siftings, "not in [1, inf)");
  if (s_number < 1) fail(kType, "sifting.s_number", s_number, "not in [1, inf)");
  if (!(sd_threshold > 0.0) || !std::isfinite(sd_threshold)) {
    fail(kType, "sifting.sd_threshold", sd_threshold, "not in (0, inf)");
  }
  if (!(theta1 > 0.0) || !std::isfinite(theta1))
    fail(kType, "sifting.theta1", theta1, "not in (0, inf)");
  if (!(theta2 >= theta1) || !std::isfinite(theta2)) {
    fail(kType, "sifting.theta2", theta2, "not in [theta1, inf)");
  }
  if (!(alpha >= 0.0 && alpha <= 1.0)) fail(kType, "sifting.alpha", alpha, "not in [0, 1]");
  if (!(svar_threshold > 0.0) || !std::isfinite(svar_threshold)) {
    fail(kType, "sifting.svar_threshold", svar_threshold, "not in (0, inf)");
  }
  if (!(energy_ratio_threshold > 0.0) || !std::isfinite(energy_ratio_threshold)) {
    fail(kType, "sifting.energy_ratio_threshold", energy_ratio_threshold, "not in (0, inf)");
  }
  if (max_siftings < 1) fail(kType, "sifting.max_siftings", max_siftings, "not in [1, inf)");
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
       "not in {" + detail::names_of(kStopRuleNames) + "}");
}

void EmdOptions::validate() const {
  constexpr const char* kType = "hht::EmdOptions";
  sifting.validate();
  if (mirror_extrema < 1 || mirror_extrema > 64) {
    fail(kType, "mirror_extrema", mirror_extrema, "not in [1, 64]");
  }
  if (!(max_energy_ratio_db >= 0.0) || !std::isfinite(max_energy_ratio_db)) {
    fail(kType, "max_energy_ratio_db", max_energy_ratio_db, "not in [0, inf)");
  }
  if (!(amplitude_floor >= 0.0 && amplitude_floor < 1.0)) {
    fail(kType, "amplitude_floor", amplitude_floor, "not in [0, 1)");
  }
  if (!(range_threshold >= 0.0) || !std::isfinite(range_threshold)) {
    fail(kType, "range_threshold", range_threshold, "not in [0, inf)");
  }
  if (!(total_power_threshold >= 0.0) || !std::isfinite(total_power_threshold)) {
    fail(kType, "total_power_threshold", total_power_threshold, "not in [0, inf)");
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
           "not in {" + detail::names_of(kConventionNames) + "}");
  }
  switch (spline) {
    case Spline::not_a_knot:
    case Spline::natural:
    case Spline::pchip:
    case Spline::akima:
      break;
    default:
      fail(kType, "spline", static_cast<int>(spline),
           "not in {" + detail::names_of(kSplineNames) + "}");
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
           "not in {" + detail::names_of(kBoundaryNames) + "}");
  }
}

void EnsembleOptions::validate() const {
  constexpr const char* kType = "hht::EnsembleOptions";
  emd.validate();
  if (ensemble_size < 1) fail(kType, "ensemble_size", ensemble_size, "not in [1, inf)");
  if (!(noise_strength >= 0.0) || !std::isfinite(noise_strength)) {
    fail(kType, "noise_strength", noise_strength, "not in [0, inf)");
  }
  if (threads > 4096) fail(kType, "threads", threads, "not in [0, 4096]");
  if (mask) mask->validate();
}

}  // namespace sift::hht
