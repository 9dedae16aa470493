// SPDX-License-Identifier: GPL-2.0-or-later
// The contract-message helpers (fft/src/check.hpp; hht/src/check.hpp is the same file, which the
// ContractHelpersAgree test checks): value formatting, the message shape, the enum name tables;
// and every public fft enum's to_string() / parse_<enum>() pair.
#include "../../fft/src/check.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string>

#include "sift/fft/fft.hpp"

namespace sift::fft {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(CheckTest, NumbersAreTheShortestTextThatReadsBackExactly) {
  using detail::format_value;
  EXPECT_EQ(format_value(-1e-9), "-1e-09");  // std::to_string gave "-0.000000"
  EXPECT_EQ(format_value(0.1), "0.1");
  EXPECT_EQ(format_value(1e300), "1e+300");
  EXPECT_EQ(format_value(256.0), "256");
  EXPECT_EQ(format_value(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(std::stod(format_value(1.0 / 3.0)), 1.0 / 3.0);
  EXPECT_EQ(format_value(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(format_value(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(format_value(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(format_value(-std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(format_value(std::size_t{4096}), "4096");
  EXPECT_EQ(format_value(std::numeric_limits<std::uint64_t>::max()), "18446744073709551615");
  EXPECT_EQ(format_value(-3), "-3");
  EXPECT_EQ(format_value(true), "true");
  EXPECT_EQ(format_value(false), "false");
  EXPECT_EQ(format_value("moved-from"), "moved-from");
  EXPECT_EQ(format_value(std::string("dB")), "dB");
}

TEST(CheckTest, RequireAndFailThrowTheOneMessageShape) {
  EXPECT_NO_THROW(detail::require(true, "fft::stft", "hop_size", 0, "never read"));
  EXPECT_THAT([] { detail::require(false, "fft::stft", "hop_size", 65, "not in [1, 64]"); },
              ThrowsMessage<std::invalid_argument>("fft::stft: hop_size = 65 not in [1, 64]"));
  EXPECT_THAT(
      [] { detail::fail("fft::Band", "band.fmin", -1e-9, "not in [0, inf)"); },
      ThrowsMessage<std::invalid_argument>("fft::Band: band.fmin = -1e-09 not in [0, inf)"));
  EXPECT_THAT(
      [] { detail::require_size(7, 8, "fft::RealPlan::forward", "in"); },
      ThrowsMessage<std::invalid_argument>("fft::RealPlan::forward: in.size() = 7 must be 8"));
}

enum class Colour { red, green };
constexpr std::array kColourNames{detail::Named<Colour>{"red", Colour::red},
                                  detail::Named<Colour>{"green", Colour::green},
                                  detail::Named<Colour>{"rouge", Colour::red}};  // an alias

TEST(CheckTest, NameTablesPrintNamesAndParseNamesAndAliases) {
  EXPECT_EQ(detail::name_of(kColourNames, Colour::red), "red");
  EXPECT_EQ(detail::name_of(kColourNames, static_cast<Colour>(7)), "unknown");
  EXPECT_EQ(detail::names_of(kColourNames), "red, green");
  EXPECT_EQ(detail::value_of(kColourNames, "rouge", "fft::parse_colour"), Colour::red);
  EXPECT_THAT([] { (void)detail::value_of(kColourNames, "blue", "fft::parse_colour"); },
              ThrowsMessage<std::invalid_argument>(
                  "fft::parse_colour: name = blue is not one of red, green"));
}

template <class E>
void expect_round_trip(std::initializer_list<E> all, E (*parse)(std::string_view)) {
  for (E e : all) {
    EXPECT_EQ(parse(to_string(e)), e) << to_string(e);
  }
  EXPECT_THROW((void)parse("no such name"), std::invalid_argument);
}

TEST(EnumNamesTest, EveryEnumParsesItsOwnNames) {
  expect_round_trip({Scaling::none, Scaling::backward, Scaling::ortho}, parse_scaling);
  expect_round_trip({Rigor::estimate, Rigor::measure}, parse_rigor);
  expect_round_trip({Symmetry::periodic, Symmetry::symmetric}, parse_symmetry);
  expect_round_trip({Padding::zeros, Padding::reflect}, parse_padding);
  expect_round_trip({Detrend::none, Detrend::constant}, parse_detrend);
  expect_round_trip({Average::mean, Average::median}, parse_average);
  expect_round_trip({PeakInterpolation::none, PeakInterpolation::parabolic,
                     PeakInterpolation::gaussian, PeakInterpolation::hann},
                    parse_peak_interpolation);
  EXPECT_EQ(to_string(Scaling::ortho), "ortho");
  EXPECT_EQ(to_string(PeakInterpolation::gaussian), "gaussian");
  EXPECT_THAT([] { (void)parse_average("mode"); },
              ThrowsMessage<std::invalid_argument>(
                  "fft::parse_average: name = mode is not one of mean, median"));
}

}  // namespace
}  // namespace sift::fft
