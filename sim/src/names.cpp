// SPDX-License-Identifier: GPL-2.0-or-later
// The names of sim's enums: to_string() and parse_*(), as fft and hht name theirs (one table per
// enum; a value's first row is its name, later rows are aliases that parse but never print).
#include <array>
#include <string>
#include <string_view>

#include "check.hpp"
#include "sift/sim/drive.hpp"
#include "sift/sim/modes.hpp"
#include "sift/sim/network.hpp"
#include "sift/sim/simulate.hpp"

namespace sift::sim {
namespace {

template <class E>
using N = detail::Named<E>;

constexpr std::array kResponseNames{N<Response>{"angle", Response::angle},
                                    N<Response>{"velocity", Response::velocity},
                                    N<Response>{"acceleration", Response::acceleration}};

constexpr std::array kExcitationPhaseNames{
    N<ExcitationPhase>{"physical", ExcitationPhase::physical},
    N<ExcitationPhase>{"paper_literal", ExcitationPhase::paper_literal},
    N<ExcitationPhase>{"paper-literal", ExcitationPhase::paper_literal}};  // the CLI's spelling

constexpr std::array kSpeedModeNames{
    N<SpeedMode>{"constant", SpeedMode::constant}, N<SpeedMode>{"ramp", SpeedMode::ramp},
    N<SpeedMode>{"table", SpeedMode::table}, N<SpeedMode>{"state", SpeedMode::state}};

constexpr std::array kRoadLoadModeNames{N<RoadLoadMode>{"none", RoadLoadMode::none},
                                        N<RoadLoadMode>{"eq14", RoadLoadMode::eq14},
                                        N<RoadLoadMode>{"balance", RoadLoadMode::balance}};

constexpr std::array kInertiaVariantNames{
    N<InertiaVariant>{"consistent", InertiaVariant::consistent},
    N<InertiaVariant>{"paper", InertiaVariant::paper}};

constexpr std::array kTuningSchemeNames{N<TuningScheme>{"fixed", TuningScheme::fixed},
                                        N<TuningScheme>{"follow", TuningScheme::follow},
                                        N<TuningScheme>{"modified", TuningScheme::modified},
                                        N<TuningScheme>{"table", TuningScheme::table}};

constexpr std::array kStatusNames{N<Status>{"success", Status::success},
                                  N<Status>{"too_much_work", Status::too_much_work},
                                  N<Status>{"too_much_accuracy", Status::too_much_accuracy},
                                  N<Status>{"error_test_failure", Status::error_test_failure},
                                  N<Status>{"convergence_failure", Status::convergence_failure},
                                  N<Status>{"rhs_failure", Status::rhs_failure},
                                  N<Status>{"other_failure", Status::other_failure}};

constexpr std::array kIntegratorNames{
    N<Integrator>{"auto", Integrator::automatic}, N<Integrator>{"bdf", Integrator::bdf},
    N<Integrator>{"erk", Integrator::erk}, N<Integrator>{"automatic", Integrator::automatic}};

}  // namespace

std::string to_string(Response v) { return detail::name_of(kResponseNames, v); }
Response parse_response(std::string_view name) {
  return detail::value_of(kResponseNames, name, "sim::parse_response");
}
std::string to_string(ExcitationPhase v) { return detail::name_of(kExcitationPhaseNames, v); }
ExcitationPhase parse_excitation_phase(std::string_view name) {
  return detail::value_of(kExcitationPhaseNames, name, "sim::parse_excitation_phase");
}
std::string to_string(SpeedMode v) { return detail::name_of(kSpeedModeNames, v); }
SpeedMode parse_speed_mode(std::string_view name) {
  return detail::value_of(kSpeedModeNames, name, "sim::parse_speed_mode");
}
std::string to_string(RoadLoadMode v) { return detail::name_of(kRoadLoadModeNames, v); }
RoadLoadMode parse_road_load_mode(std::string_view name) {
  return detail::value_of(kRoadLoadModeNames, name, "sim::parse_road_load_mode");
}
std::string to_string(InertiaVariant v) { return detail::name_of(kInertiaVariantNames, v); }
InertiaVariant parse_inertia_variant(std::string_view name) {
  return detail::value_of(kInertiaVariantNames, name, "sim::parse_inertia_variant");
}
std::string to_string(TuningScheme v) { return detail::name_of(kTuningSchemeNames, v); }
TuningScheme parse_tuning_scheme(std::string_view name) {
  return detail::value_of(kTuningSchemeNames, name, "sim::parse_tuning_scheme");
}
std::string to_string(Status v) { return detail::name_of(kStatusNames, v); }
Status parse_status(std::string_view name) {
  return detail::value_of(kStatusNames, name, "sim::parse_status");
}
std::string to_string(Integrator v) { return detail::name_of(kIntegratorNames, v); }
Integrator parse_integrator(std::string_view name) {
  return detail::value_of(kIntegratorNames, name, "sim::parse_integrator");
}

}  // namespace sift::sim
