// SPDX-License-Identifier: GPL-2.0-or-later
// Every public sim enum's to_string() / parse_<enum>() pair, as tests/hht/enum_names_test.cpp
// checks hht's: each name parses back to its value, aliases parse, unknown names are refused
// with a message listing the known ones.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <initializer_list>
#include <stdexcept>
#include <string_view>

#include "sift/sim/drive.hpp"
#include "sift/sim/modes.hpp"
#include "sift/sim/network.hpp"
#include "sift/sim/simulate.hpp"

namespace sift::sim {
namespace {

using ::testing::HasSubstr;
using ::testing::Property;
using ::testing::Throws;

template <class E>
void expect_round_trip(std::initializer_list<E> all, E (*parse)(std::string_view)) {
  for (E e : all) {
    EXPECT_EQ(parse(to_string(e)), e) << to_string(e);
    EXPECT_NE(to_string(e), "unknown");
  }
  EXPECT_THROW((void)parse("no such name"), std::invalid_argument);
}

TEST(SimEnumNames, EveryEnumParsesItsOwnNames) {
  expect_round_trip({Response::angle, Response::velocity, Response::acceleration}, parse_response);
  expect_round_trip({ExcitationPhase::physical, ExcitationPhase::paper_literal},
                    parse_excitation_phase);
  expect_round_trip({SpeedMode::constant, SpeedMode::ramp, SpeedMode::table, SpeedMode::state},
                    parse_speed_mode);
  expect_round_trip({RoadLoadMode::none, RoadLoadMode::eq14, RoadLoadMode::balance},
                    parse_road_load_mode);
  expect_round_trip({InertiaVariant::consistent, InertiaVariant::paper}, parse_inertia_variant);
  expect_round_trip(
      {TuningScheme::fixed, TuningScheme::follow, TuningScheme::modified, TuningScheme::table},
      parse_tuning_scheme);
  expect_round_trip({Status::success, Status::too_much_work, Status::too_much_accuracy,
                     Status::error_test_failure, Status::convergence_failure, Status::rhs_failure,
                     Status::other_failure},
                    parse_status);
  expect_round_trip({Integrator::automatic, Integrator::bdf, Integrator::erk}, parse_integrator);
}

TEST(SimEnumNames, NamesAliasesAndTheMessage) {
  EXPECT_EQ(to_string(ExcitationPhase::paper_literal), "paper_literal");
  EXPECT_EQ(parse_excitation_phase("paper-literal"), ExcitationPhase::paper_literal);  // the CLI's
  EXPECT_EQ(to_string(Status::too_much_work), "too_much_work");
  EXPECT_EQ(to_string(Integrator::automatic), "auto");  // the CLI's --integrator auto
  EXPECT_EQ(parse_integrator("automatic"), Integrator::automatic);
  EXPECT_EQ(to_string(static_cast<TuningScheme>(99)), "unknown");
  EXPECT_THAT([] { (void)parse_tuning_scheme("adaptive"); },
              Throws<std::invalid_argument>(
                  Property(&std::invalid_argument::what,
                           HasSubstr("is not one of fixed, follow, modified, table"))));
}

}  // namespace
}  // namespace sift::sim
