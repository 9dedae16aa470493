// SPDX-License-Identifier: GPL-2.0-or-later
// End to end: `sift info`, the program shell (help, version, usage errors) and the rule that
// bad input gives one line on stderr naming the file, and exit code 2.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "run_sift.hpp"

namespace {

using sift::test::run_sift;
using sift::test::source_path;
using testing::HasSubstr;
using testing::StartsWith;

int lines_of(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

TEST(SiftShell, HelpVersionAndUsageErrors) {
  auto r = run_sift({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("info"));
  r = run_sift({"--version"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, StartsWith("sift "));
  r = run_sift({});
  EXPECT_EQ(r.exit_code, 2);
  r = run_sift({"no-such-command"});
  EXPECT_EQ(r.exit_code, 2);
  r = run_sift({"info", "--no-such-option", source_path("samples/runup.wav")});
  EXPECT_EQ(r.exit_code, 2);
}

TEST(SiftInfo, DescribesTheSample) {
  const auto r = run_sift({"info", "--json", source_path("samples/runup.wav")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["sample_rate"], 8000.0);
  EXPECT_EQ(j["channels"], 1);
  EXPECT_EQ(j["frames"], 32000);
  EXPECT_DOUBLE_EQ(j["duration_s"].get<double>(), 4.0);
  // The generator (samples/make_runup.py) scales to 0.9 of full scale a signal whose RMS is
  // sqrt(0.5^2/2 + 0.2^2/2 + 0.05^2/2 + 0.02^2) = 0.3826: 0.344 after scaling.
  EXPECT_NEAR(j["channel_stats"][0]["rms"].get<double>(), 0.3826 * 0.9, 0.005);
  EXPECT_EQ(j["channel_stats"][0]["nan"], 0);
}

TEST(SiftInfo, CountsNonFiniteSamples) {
  sift::test::TempDir d;
  std::ofstream(d / "n.csv") << "time_s,x\n0,1\n1,nan\n2,inf\n3,2\n";
  const auto r = run_sift({"info", "--json", d / "n.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["channel_stats"][0]["nan"], 1);
  EXPECT_EQ(j["channel_stats"][0]["inf"], 1);
  EXPECT_EQ(j["channel_stats"][0]["max"], 2.0);
}

TEST(SiftInfo, BadInputIsOneLineNamingTheFileWithExitTwo) {
  sift::test::TempDir d;
  std::ofstream(d / "empty.wav").close();
  std::ofstream(d / "bad.csv") << "time_s,x\n0,1\n1,oops\n";
  for (const std::string& path : {d / "empty.wav", d / "bad.csv", d / "missing.flac"}) {
    const auto r = run_sift({"info", path});
    EXPECT_EQ(r.exit_code, 2) << path;
    EXPECT_EQ(lines_of(r.err), 1) << r.err;
    EXPECT_THAT(r.err, StartsWith("sift: " + path + ": "));
    EXPECT_TRUE(r.out.empty());
  }
}

}  // namespace
