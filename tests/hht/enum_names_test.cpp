// SPDX-License-Identifier: GPL-2.0-or-later
// Every public hht enum's to_string() / parse_<enum>() pair, and the shape of parse's message.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <initializer_list>
#include <stdexcept>
#include <string_view>

#include "sift/hht/hht.hpp"

namespace sift::hht {
namespace {

using ::testing::ThrowsMessage;

template <class E>
void expect_round_trip(std::initializer_list<E> all, E (*parse)(std::string_view)) {
  for (E e : all) {
    EXPECT_EQ(parse(to_string(e)), e) << to_string(e);
  }
  EXPECT_THROW((void)parse("no such name"), std::invalid_argument);
}

TEST(EnumNamesTest, EveryEnumParsesItsOwnNames) {
  expect_round_trip({Spline::not_a_knot, Spline::natural, Spline::pchip, Spline::akima},
                    parse_spline);
  expect_round_trip({Boundary::mirror, Boundary::linear_extrapolation, Boundary::none,
                     Boundary::antisymmetric, Boundary::reflect_extrema},
                    parse_boundary);
  expect_round_trip({StopRule::fixed, StopRule::s_number, StopRule::fix_h, StopRule::cauchy_sd,
                     StopRule::rilling, StopRule::pyemd},
                    parse_stop_rule);
  expect_round_trip({Convention::sift, Convention::emdm, Convention::pyemd, Convention::libeemd,
                     Convention::emd_package},
                    parse_convention);
  expect_round_trip(
      {SiftStop::fixed, SiftStop::s_number, SiftStop::cauchy_sd, SiftStop::rilling,
       SiftStop::max_siftings, SiftStop::few_extrema, SiftStop::fix_h, SiftStop::pyemd},
      parse_sift_stop);
  expect_round_trip({DecompositionStop::too_few_samples, DecompositionStop::max_imfs,
                     DecompositionStop::few_extrema, DecompositionStop::energy_ratio,
                     DecompositionStop::small_residue},
                    parse_decomposition_stop);
  expect_round_trip(
      {FrequencyMethod::analytic, FrequencyMethod::nht, FrequencyMethod::dq, FrequencyMethod::gzc},
      parse_frequency_method);
  expect_round_trip({PhaseDerivative::central, PhaseDerivative::robust}, parse_phase_derivative);
  expect_round_trip({EndTreatment::none, EndTreatment::mirror}, parse_end_treatment);
  expect_round_trip({FrequencyScale::linear, FrequencyScale::log}, parse_frequency_scale);
  expect_round_trip({SpectrumValue::energy, SpectrumValue::amplitude}, parse_spectrum_value);
}

TEST(EnumNamesTest, NamesAreTheEnumeratorsAndParseListsThem) {
  EXPECT_EQ(to_string(Spline::not_a_knot), "not_a_knot");
  EXPECT_EQ(to_string(SiftStop::max_siftings), "max_siftings");
  EXPECT_EQ(to_string(DecompositionStop::small_residue), "small_residue");
  EXPECT_EQ(to_string(static_cast<SiftStop>(99)), "unknown");
  EXPECT_THAT(
      [] { (void)parse_spline("cubic"); },
      ThrowsMessage<std::invalid_argument>(
          "hht::parse_spline: name = cubic is not one of not_a_knot, natural, pchip, akima"));
}

TEST(ContractMessageTest, ValuesAreWrittenAtFullPrecision) {
  EmdOptions o;
  o.amplitude_floor = -1e-9;
  EXPECT_THAT([&] { o.validate(); },
              ThrowsMessage<std::invalid_argument>(
                  "hht::EmdOptions: amplitude_floor = -1e-09 not in [0, 1)"));
  InstantaneousOptions io;
  io.sample_rate = 0.1 - 0.3;
  EXPECT_THAT([&] { io.validate(); },
              ThrowsMessage<std::invalid_argument>(
                  "hht::InstantaneousOptions: sample_rate = -0.19999999999999998 not in (0, inf)"));
  // The band is fft::Band, checked (and named) as in fft.
  DominantTrackOptions to;
  to.band = {.fmin = 5.0, .fmax = 1.0};
  EXPECT_THAT([&] { to.validate(); },
              ThrowsMessage<std::invalid_argument>(
                  "hht::DominantTrackOptions: band.fmax = 1 not in (fmin = 5, inf]"));
}

}  // namespace
}  // namespace sift::hht
