// SPDX-License-Identifier: GPL-2.0-or-later
// End to end: `sift hht`, `sift marginal`, `sift dominant` and `sift bench hht` on CSV signals
// whose content is known (tones, a tone switch, an order-2 run-up).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "csv.hpp"
#include "npy.hpp"
#include "run_sift.hpp"

namespace {

using sift::test::run_sift;
using testing::HasSubstr;

constexpr double kFs = 1000.0;
constexpr std::size_t kN = 4000;

using sift::test::Csv;
using sift::test::parse_csv;
using sift::test::read_csv;

// time_s,x,rpm: x switches from f1 to f2 at 2 s (phase-continuous); rpm ramps 600 -> 3000.
// With f1 = f2 = 0 the signal is the second order of the rpm ramp instead.
void write_signal(const std::string& path, double f1, double f2) {
  std::ofstream out(path);
  out << "time_s,x,rpm\n";
  out.precision(17);
  double phase = 0.0, shaft = 0.0;
  for (std::size_t i = 0; i < kN; ++i) {
    const double rpm = 600.0 + 2400.0 * static_cast<double>(i) / static_cast<double>(kN - 1);
    const double x = f1 > 0.0 ? std::cos(phase) : std::cos(2.0 * shaft);
    out << static_cast<double>(i) / kFs << ',' << x << ',' << rpm << '\n';
    phase += 2.0 * std::numbers::pi * (i < kN / 2 ? f1 : f2) / kFs;
    shaft += 2.0 * std::numbers::pi * rpm / 60.0 / kFs;
  }
}

std::size_t argmax(const std::vector<double>& row, std::size_t from) {
  std::size_t best = from;
  for (std::size_t j = from; j < row.size(); ++j) {
    if (row[j] > row[best]) best = j;
  }
  return best;
}

TEST(SiftHht, WritesATimeFrequencyMapInTheStftLayout) {
  sift::test::TempDir d;
  write_signal(d / "tone.csv", 40.0, 40.0);
  const auto r = run_sift({"hht", d / "tone.csv", "--bins", "100", "--fmax", "100", "--decimate",
                           "40", "-o", d / "map.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv c = parse_csv(sift::test::slurp(d.path() / "map.csv"));
  ASSERT_EQ(c.header.size(), 101u);
  EXPECT_EQ(c.header[0], "time_s");
  EXPECT_DOUBLE_EQ(std::stod(c.header[1]), 0.5);  // 1 Hz bins, centres at 0.5, 1.5, ...
  ASSERT_EQ(c.rows.size(), kN / 40);
  EXPECT_NEAR(c.rows[1][0], 0.0595, 1e-12);  // middle of samples 40..79
  // In the interior every row peaks at the 40 Hz tone (bin [40, 41) or its neighbour below)
  // with energy a^2/2 = 0.5 summed over the row.
  for (std::size_t j = 5; j + 5 < c.rows.size(); ++j) {
    const std::size_t b = argmax(c.rows[j], 1);
    EXPECT_NEAR(std::stod(c.header[b]), 40.0, 1.0) << j;
    double sum = 0.0;
    for (std::size_t k = 1; k < c.rows[j].size(); ++k) sum += c.rows[j][k];
    EXPECT_NEAR(sum, 0.5, 0.01) << j;
  }
}

TEST(SiftHht, SpreadLightsEveryBinAlongAFastRidge) {
  // The run-up's order 2 moves 0.02 Hz per sample, through 50-52 Hz; on 0.005 Hz bins one
  // sample per bin lights one bin in four, --spread all of them.
  sift::test::TempDir d;
  write_signal(d / "runup.csv", 0.0, 0.0);
  const auto lit = [&](bool spread) {
    std::vector<std::string> args = {
        "hht", d / "runup.csv", "--channel", "x",          "--fmin", "50", "--fmax",
        "52",  "--bins",        "400",       "--decimate", "1",      "-o", d / "m.npy"};
    if (spread) args.push_back("--spread");
    const auto r = run_sift(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const auto m = sift::test::read_npy(d / "m.npy");
    std::size_t on = 0;
    for (std::size_t b = 1; b < m.cols; ++b) {  // column 0 is time_s
      double sum = 0.0;
      for (std::size_t i = 0; i < m.rows; ++i) sum += m.at(i, b);
      on += sum > 0.0 ? 1 : 0;
    }
    return static_cast<double>(on) / static_cast<double>(m.cols - 1);
  };
  EXPECT_LT(lit(false), 0.4);
  EXPECT_GT(lit(true), 0.99);
}

TEST(SiftHht, EngineOrderViewFromAnRpmColumn) {
  sift::test::TempDir d;
  write_signal(d / "runup.csv", 0.0, 0.0);
  const auto r =
      run_sift({"hht", d / "runup.csv", "--channel", "x", "--rpm-column", "rpm", "--order-max", "8",
                "--order-bins", "80", "--rpm-bins", "12", "-o", d / "orders.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv c = parse_csv(sift::test::slurp(d.path() / "orders.csv"));
  ASSERT_EQ(c.header.size(), 81u);
  EXPECT_EQ(c.header[0], "rpm");
  ASSERT_EQ(c.rows.size(), 12u);
  for (std::size_t j = 1; j + 1 < c.rows.size(); ++j) {
    EXPECT_NEAR(std::stod(c.header[argmax(c.rows[j], 1)]), 2.0, 0.1) << j;  // order 2
  }
}

TEST(SiftMarginal, PeaksAtTheToneOnStdout) {
  sift::test::TempDir d;
  write_signal(d / "tone.csv", 40.0, 40.0);
  const auto r =
      run_sift({"marginal", d / "tone.csv", "--if", "nht", "--bins", "50", "--fmax", "100"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv c = parse_csv(r.out);
  ASSERT_EQ(c.header, (std::vector<std::string>{"freq_hz", "energy"}));
  ASSERT_EQ(c.rows.size(), 50u);
  std::vector<double> v;
  double sum = 0.0;
  for (const auto& row : c.rows) {
    v.push_back(row[1]);
    sum += row[1];
  }
  EXPECT_NEAR(c.rows[argmax(v, 0)][0], 41.0, 2.0);  // 2 Hz bins: [40, 42) centre 41
  // The time mean of a^2/2 = 0.5 over the samples not flagged (the two end periods, 50 ms of
  // 4 s, contribute nothing): 0.5 * (1 - 0.0125) within 1 %.
  EXPECT_NEAR(sum, 0.5 * (1.0 - 0.0125), 0.005);
}

TEST(SiftDominant, HhtAndStftTracksSwitchAtTwoSeconds) {
  sift::test::TempDir d;
  write_signal(d / "switch.csv", 40.0, 120.0);
  for (const std::string method : {"hht", "stft"}) {
    const auto r = run_sift({"dominant", d / "switch.csv", "--method", method, "--band", "10:200",
                             "--jump-penalty", "0.01", "--decimate", "20", "--frame", "256",
                             "--hop", "20", "-o", d / (method + ".csv")});
    ASSERT_EQ(r.exit_code, 0) << method << ": " << r.err;
    const Csv c = parse_csv(sift::test::slurp(d.path() / (method + ".csv")));
    ASSERT_EQ(c.header, (std::vector<std::string>{"time_s", "freq_hz", "energy"}));
    double switched = -1.0;
    for (const auto& row : c.rows) {
      if (row[1] > 80.0) {
        switched = row[0];
        break;
      }
    }
    // hht: within one 20 ms step. stft: its 256-sample frame straddles the switch for
    // 0.256 s, so the larger bin changes within half a frame of 2 s.
    EXPECT_NEAR(switched, 2.0, method == "hht" ? 0.02 : 0.13) << method;
  }
}

TEST(SiftHht, UsageErrorsExitTwo) {
  sift::test::TempDir d;
  write_signal(d / "tone.csv", 40.0, 40.0);
  auto r = run_sift({"hht", d / "tone.csv", "--if", "hilbert", "-o", d / "m.csv"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--if 'hilbert'"));
  r = run_sift({"hht", d / "tone.csv", "--log", "-o", d / "m.csv"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--fmin"));
  r = run_sift({"hht", d / "tone.csv", "--rpm-column", "nope", "-o", d / "m.csv"});
  EXPECT_EQ(r.exit_code, 2);
  r = run_sift({"dominant", d / "tone.csv", "--method", "wavelet", "-o", d / "t.csv"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("hht or stft"));
}

TEST(SiftBenchHht, ReportsTheRatioToTheStft) {
  const auto r =
      run_sift({"--quiet", "bench", "hht", "--sizes", "4096", "--min-time", "0.01", "--json", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["n"], 4096);
  EXPECT_EQ(j[0]["bins"], 257);
  EXPECT_GT(j[0]["ratio_hht_to_stft"].get<double>(), 0.0);
  EXPECT_GE(j[0]["hht_steps"].get<std::size_t>(), 4096u / 128u);
}

}  // namespace
