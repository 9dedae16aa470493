// SPDX-License-Identifier: GPL-2.0-or-later
// End to end: several readings of one map (issue #14, item 3). `sift marginal --peaks K` on two
// tones of known amplitude, `sift dominant --tracks K` (stft and hht) on the same tones and on
// a pair of linear chirps, `sift dominant --orders` on a synthetic run-up whose orders have
// known amplitudes, and the usage errors. Also the glue of pipeline/tracks.hpp on hand-made input.
#include "pipeline/tracks.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "csv.hpp"
#include "pipeline/errors.hpp"
#include "run_sift.hpp"

namespace {

using sift::test::Csv;
using sift::test::read_csv;
using sift::test::run_sift;
using sift::test::TempDir;
using testing::HasSubstr;

constexpr double kFs = 1000.0;
constexpr double kPi = std::numbers::pi;

// One column x at kFs (read with --fs 1000): 2 cos(2 pi 40 t) + cos(2 pi 90 t), 4 s.
std::string write_two_tones(const TempDir& d) {
  const std::string path = d / "tones.csv";
  std::ofstream out(path);
  out.precision(17);
  out << "x\n";
  for (std::size_t i = 0; i < 4000; ++i) {
    const double t = static_cast<double>(i) / kFs;
    out << 2.0 * std::cos(2.0 * kPi * 40.0 * t) + std::cos(2.0 * kPi * 90.0 * t) << '\n';
  }
  return path;
}

// Linear chirps at a constant ratio of 2 over 4 s: 20 -> 60 Hz (amplitude 1) and
// 40 -> 120 Hz (amplitude 0.7). Instantaneous frequencies f1(t) = 20 + 10 t, f2 = 2 f1.
double chirp_f1(double t) { return 20.0 + 10.0 * t; }
std::string write_chirps(const TempDir& d) {
  const std::string path = d / "chirps.csv";
  std::ofstream out(path);
  out.precision(17);
  out << "x\n";
  for (std::size_t i = 0; i < 4000; ++i) {
    const double t = static_cast<double>(i) / kFs;
    const double phi = 2.0 * kPi * (20.0 * t + 5.0 * t * t);
    out << std::cos(phi) + 0.7 * std::cos(2.0 * phi) << '\n';
  }
  return path;
}

// time_s,x,rpm: a 10 s run-up 1200 -> 3000 rpm (linear), x = 2 cos(2 phi) + 0.5 cos(4 phi)
// with phi the shaft angle integrated from rpm (trapezoid rule, as a sampled trace would be).
std::string write_runup(const TempDir& d) {
  const std::string path = d / "runup.csv";
  std::ofstream out(path);
  out.precision(17);
  out << "time_s,x,rpm\n";
  constexpr std::size_t n = 10000;
  double phi = 0.0, prev_rpm = 1200.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / kFs;
    const double rpm = 1200.0 + 1800.0 * t / 10.0;
    if (i > 0) phi += 2.0 * kPi / 60.0 / kFs * 0.5 * (prev_rpm + rpm);
    prev_rpm = rpm;
    out << t << ',' << 2.0 * std::cos(2.0 * phi) + 0.5 * std::cos(4.0 * phi) << ',' << rpm << '\n';
  }
  return path;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

std::size_t column(const Csv& c, const std::string& name) {
  const auto it = std::find(c.header.begin(), c.header.end(), name);
  EXPECT_NE(it, c.header.end()) << name;
  return static_cast<std::size_t>(it - c.header.begin());
}

// The values of column `name` over rows whose time lies in [t0, t1].
std::vector<double> between(const Csv& c, const std::string& name, double t0, double t1) {
  const std::size_t k = column(c, name);
  std::vector<double> v;
  for (const auto& row : c.rows) {
    if (row[0] >= t0 && row[0] <= t1) v.push_back(row[k]);
  }
  return v;
}

// EMD leaves about 5 % of each tone in the other's IMF, so each IMF's instantaneous frequency
// wobbles by +-2.3 Hz around its tone (asymmetrically for the weaker 90 Hz one: on the default
// 1.95 Hz bins its largest bin is 88.9 Hz). 5 Hz bins centred on multiples of 5 Hz hold each
// tone's energy as one lobe.
TEST(SiftMarginalPeaks, FindsBothTonesStrongerFirst) {
  TempDir d;
  const std::string in = write_two_tones(d);
  const auto r = run_sift({"marginal", in, "--fs", "1000", "--peaks", "2", "--fmin", "2.5",
                           "--fmax", "202.5", "--bins", "40", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv c = sift::test::parse_csv(r.out);
  ASSERT_EQ(c.header, (std::vector<std::string>{"rank", "freq_hz", "energy", "share"}));
  ASSERT_EQ(c.rows.size(), 2u);
  EXPECT_EQ(c.rows[0][0], 1.0);
  EXPECT_EQ(c.rows[1][0], 2.0);
  EXPECT_NEAR(c.rows[0][1], 40.0, 0.005 * 40.0);
  EXPECT_NEAR(c.rows[1][1], 90.0, 0.005 * 90.0);
  EXPECT_GT(c.rows[0][2], c.rows[1][2]);
  // The shares are fractions of the whole spectrum: each in (0, 1), together at most 1.
  EXPECT_GT(c.rows[1][3], 0.0);
  EXPECT_LE(c.rows[0][3] + c.rows[1][3], 1.0 + 1e-12);
  EXPECT_NEAR(c.rows[0][3] / c.rows[1][3], c.rows[0][2] / c.rows[1][2], 1e-9);
}

TEST(SiftMarginalPeaks, TheParabolaMovesOffTheBinCentre) {
  // The same 5 Hz bins with edges at multiples of 5 Hz: 40 Hz lies on an edge, so its energy
  // is split between the bins centred on 37.5 and 42.5 Hz, and the vertex lies between them.
  TempDir d;
  const std::string in = write_two_tones(d);
  const auto r = run_sift(
      {"marginal", in, "--fs", "1000", "--peaks", "1", "--fmax", "200", "--bins", "40", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv c = sift::test::parse_csv(r.out);
  ASSERT_EQ(c.rows.size(), 1u);
  EXPECT_NEAR(c.rows[0][1], 40.0, 1.0);  // a bin centre would be 2.5 Hz off
  EXPECT_GT(std::abs(c.rows[0][1] - 37.5), 1e-3);
  EXPECT_GT(std::abs(c.rows[0][1] - 42.5), 1e-3);
}

TEST(SiftMarginalPeaks, WritesATableAndFewerRowsWhenFewerMaxima) {
  TempDir d;
  const std::string in = write_two_tones(d);
  const auto r = run_sift({"marginal", in, "--fs", "1000", "--peaks", "1000", "--value",
                           "amplitude", "-o", d / "peaks.csv", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv c = read_csv(d / "peaks.csv");
  ASSERT_EQ(c.header, (std::vector<std::string>{"rank", "freq_hz", "amplitude", "share"}));
  // 256 bins have at most 127 local maxima, so 1000 asked gives fewer rows.
  ASSERT_GE(c.rows.size(), 2u);
  EXPECT_LT(c.rows.size(), 128u);
  EXPECT_NEAR(c.rows[0][1], 40.0, 0.2);
  for (std::size_t k = 1; k < c.rows.size(); ++k) EXPECT_LE(c.rows[k][2], c.rows[k - 1][2]) << k;
}

TEST(SiftDominantTracks, TwoTonesByStftAndHht) {
  TempDir d;
  const std::string in = write_two_tones(d);
  for (const std::string method : {"stft", "hht"}) {
    const std::string out = d / (method + ".csv");
    const auto r = run_sift({"dominant", in, "--fs", "1000", "--method", method, "--tracks", "2",
                             "-o", out, "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << method << ": " << r.err;
    const Csv c = read_csv(out);
    ASSERT_EQ(c.header, (std::vector<std::string>{"time_s", "freq_hz_1", "energy_1", "freq_hz_2",
                                                  "energy_2"}))
        << method;
    EXPECT_NEAR(median(between(c, "freq_hz_1", 1.0, 3.0)), 40.0, 1.0) << method;
    EXPECT_NEAR(median(between(c, "freq_hz_2", 1.0, 3.0)), 90.0, 1.0) << method;
    // Ridge 1 is the stronger: energy 2 (a^2/2 for a = 2) against 0.5, or the power
    // spectrogram's equivalent (ratio (2/1)^2 = 4 either way). The STFT reads it to a few per
    // cent; a Hilbert cell holds only the part of an IMF's energy that falls in its bin.
    const double e1 = median(between(c, "energy_1", 1.0, 3.0));
    const double e2 = median(between(c, "energy_2", 1.0, 3.0));
    EXPECT_NEAR(e1 / e2, 4.0, method == "stft" ? 0.2 : 1.5) << method;
  }
}

TEST(SiftDominantTracks, OneTrackIsTheSingleTrack) {
  TempDir d;
  const std::string in = write_two_tones(d);
  for (const std::string method : {"stft", "hht"}) {
    for (const std::string penalty : {"0", "0.01"}) {
      const std::string one = d / "one.csv", plain = d / "plain.csv";
      const std::vector<std::string> common = {
          "dominant", in, "--fs", "1000", "--method", method, "--quiet", "--jump-penalty", penalty};
      std::vector<std::string> a = common, b = common;
      a.insert(a.end(), {"--tracks", "1", "-o", one});
      b.insert(b.end(), {"-o", plain});
      ASSERT_EQ(run_sift(a).exit_code, 0);
      ASSERT_EQ(run_sift(b).exit_code, 0);
      const Csv c1 = read_csv(one), c0 = read_csv(plain);
      ASSERT_EQ(c1.header, (std::vector<std::string>{"time_s", "freq_hz_1", "energy_1"}));
      ASSERT_EQ(c1.rows.size(), c0.rows.size());
      std::size_t finite = 0;
      for (std::size_t j = 0; j < c0.rows.size(); ++j) {
        ASSERT_EQ(c1.rows[j].size(), c0.rows[j].size());
        for (std::size_t k = 0; k < c0.rows[j].size(); ++k) {
          const double x = c1.rows[j][k], y = c0.rows[j][k];
          ASSERT_TRUE(x == y || (std::isnan(x) && std::isnan(y)))
              << method << " " << penalty << " row " << j << ": " << x << " vs " << y;
        }
        if (std::isfinite(c0.rows[j][1])) ++finite;
      }
      EXPECT_GT(finite, c0.rows.size() / 2) << method;
    }
  }
}

TEST(SiftDominantTracks, StftTracksFollowAChirpPair) {
  TempDir d;
  const std::string in = write_chirps(d);
  for (const std::string penalty : {"0", "0.01"}) {
    const std::string out = d / "chirps_out.csv";
    const auto r =
        run_sift({"dominant", in, "--fs", "1000", "--method", "stft", "--frame", "256", "--hop",
                  "32", "--tracks", "2", "--jump-penalty", penalty, "-o", out, "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Csv c = read_csv(out);
    std::vector<double> err1, err2;
    // Frames wholly inside the signal (the 256-sample frame is 0.256 s long).
    for (const auto& row : c.rows) {
      if (row[0] < 0.2 || row[0] > 3.8) continue;
      err1.push_back(std::abs(row[column(c, "freq_hz_1")] - chirp_f1(row[0])));
      err2.push_back(std::abs(row[column(c, "freq_hz_2")] - 2.0 * chirp_f1(row[0])));
    }
    ASSERT_GT(err1.size(), 100u);
    EXPECT_LT(median(err1), 2.0) << penalty;
    EXPECT_LT(median(err2), 2.0) << penalty;
  }
}

TEST(SiftDominantOrders, StftOrderCutReadsTheOrderAmplitudes) {
  TempDir d;
  const std::string in = write_runup(d);
  const std::string out = d / "orders.csv";
  const auto r = run_sift({"dominant", in, "--channel", "x", "--method", "stft", "--orders", "2,4",
                           "--rpm-column", "rpm", "-o", out, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv c = read_csv(out);
  ASSERT_EQ(c.header, (std::vector<std::string>{"time_s", "rpm", "order_2", "order_4"}));
  // The rpm column is the input's, at each frame's centre.
  for (const auto& row : c.rows) EXPECT_NEAR(row[1], 1200.0 + 180.0 * row[0], 1e-6) << row[0];
  EXPECT_NEAR(median(between(c, "order_2", 1.0, 9.0)), 2.0, 0.2);
  EXPECT_NEAR(median(between(c, "order_4", 1.0, 9.0)), 0.5, 0.05);
}

TEST(SiftDominantOrders, HhtOrderCutReadsTheOrderAmplitudes) {
  // Plain EMD cannot part orders 2 and 4 at 2 : 0.5 (their extrema have equal curvature, so
  // IMF 1 is nearly the whole signal): order masks do.
  TempDir d;
  const std::string in = write_runup(d);
  const std::string out = d / "orders.csv";
  const auto r = run_sift({"dominant", in, "--channel", "x", "--method", "hht", "--orders", "2,4",
                           "--rpm-column", "rpm", "--mask", "orders:4,2", "-o", out, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv c = read_csv(out);
  ASSERT_EQ(c.header, (std::vector<std::string>{"time_s", "rpm", "order_2", "order_4"}));
  EXPECT_NEAR(median(between(c, "order_2", 1.0, 9.0)), 2.0, 0.2);
  EXPECT_NEAR(median(between(c, "order_4", 1.0, 9.0)), 0.5, 0.05);
}

TEST(SiftDominantOrders, AnOrderAboveNyquistIsNan) {
  TempDir d;
  const std::string in = write_runup(d);
  const std::string out = d / "orders.csv";
  // Order 12 reaches Nyquist (500 Hz) at 2500 rpm.
  const auto r = run_sift({"dominant", in, "--channel", "x", "--method", "stft", "--orders", "2,12",
                           "--rpm-column", "rpm", "-o", out, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv c = read_csv(out);
  ASSERT_EQ(c.header, (std::vector<std::string>{"time_s", "rpm", "order_2", "order_12"}));
  std::size_t above = 0, below = 0;
  for (const auto& row : c.rows) {
    EXPECT_TRUE(std::isfinite(row[2])) << row[0];
    if (12.0 * row[1] / 60.0 >= 500.0) {
      EXPECT_TRUE(std::isnan(row[3])) << row[0];
      ++above;
    } else {
      EXPECT_TRUE(std::isfinite(row[3])) << row[0];
      EXPECT_LT(row[3], 0.05) << row[0];  // nothing at order 12
      ++below;
    }
  }
  EXPECT_GT(above, 10u);
  EXPECT_GT(below, 10u);
}

TEST(SiftTracks, BadValuesExitTwoNamingTheOption) {
  TempDir d;
  const std::string in = write_runup(d);
  struct Case {
    std::vector<std::string> args;
    std::string says;
  };
  const std::vector<Case> cases = {
      {{"dominant", in, "--channel", "x", "--tracks", "0", "-o", d / "t.csv"}, "--tracks"},
      {{"dominant", in, "--channel", "x", "--tracks", "1001", "-o", d / "t.csv"}, "--tracks"},
      {{"marginal", in, "--channel", "x", "--peaks", "0"}, "--peaks"},
      {{"dominant", in, "--channel", "x", "--orders", "2", "-o", d / "t.csv"}, "--rpm-column"},
      {{"dominant", in, "--channel", "x", "--orders", "x", "--rpm-column", "rpm", "-o",
        d / "t.csv"},
       "--orders 'x'"},
      {{"dominant", in, "--channel", "x", "--orders", "2,,4", "--rpm-column", "rpm", "-o",
        d / "t.csv"},
       "--orders"},
      {{"dominant", in, "--channel", "x", "--orders", "2", "--tracks", "2", "--rpm-column", "rpm",
        "-o", d / "t.csv"},
       "--tracks"},
      {{"dominant", in, "--channel", "x", "--orders", "2", "--rpm-column", "nope", "-o",
        d / "t.csv"},
       "nope"},
  };
  for (const Case& k : cases) {
    const auto r = run_sift(k.args);
    EXPECT_EQ(r.exit_code, 2) << k.says << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr(k.says));
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(d / "t.csv"));
  }
}

TEST(TracksGlue, MarginalPeaksRefineByTheParabola) {
  // Bins of width 2 Hz from 10 Hz; a maximum at bin 2 (centre 15 Hz) with neighbours 1 and 2:
  // vertex offset d = (a - c) / (2 (a - 2b + c)) = (1 - 2) / (2 (1 - 6 + 2)) = 1/6 bin.
  const sift::hht::FrequencyGrid g{10.0, 30.0, 10, sift::hht::FrequencyScale::linear};
  sift::hht::MarginalSpectrum m{g.centres(), {0.0, 1.0, 3.0, 2.0, 0.0, 0.5, 1.5, 0.5, 0.0, 4.0}};
  const auto p = sift::cli::marginal_peaks(m, g, 5);
  ASSERT_EQ(p.size(), 2u);  // bin 9 (4.0) is the last bin, not a local maximum
  EXPECT_NEAR(p[0].freq, 15.0 + 2.0 / 6.0, 1e-12);
  EXPECT_EQ(p[0].value, 3.0);
  EXPECT_NEAR(p[0].share, 3.0 / 12.5, 1e-15);
  EXPECT_NEAR(p[1].freq, 23.0, 1e-12);  // symmetric neighbours: the centre of bin 6
  EXPECT_EQ(p[1].value, 1.5);
  EXPECT_EQ(sift::cli::marginal_peaks(m, g, 1).size(), 1u);
}

TEST(TracksGlue, StftRidgesClearAroundEachRidgeAndSortByEnergy) {
  // 3 frames x 40 bins of 1 Hz: a weak line at bin 10, a strong one at bin 30, and a
  // shoulder beside the strong one (bin 32) that a second pass must not take.
  sift::fft::MagnitudeSpectrogram s;
  s.values = sift::fft::RowMatrix<double>::Constant(3, 40, 1e-6);
  for (std::size_t b = 0; b < 40; ++b) s.freqs.push_back(static_cast<double>(b));
  s.times = {0.0, 0.1, 0.2};
  for (Eigen::Index k = 0; k < 3; ++k) {
    s.values(k, 10) = 2.0;
    s.values(k, 30) = 9.0;
    s.values(k, 32) = 5.0;
  }
  const auto r = sift::cli::stft_ridges(s, {}, 3, 0.0);
  ASSERT_EQ(r.freqs.size(), 3u);
  EXPECT_TRUE(r.imf.empty());
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(r.freqs[0][k], 30.0, 0.5);  // refined on s: pulled towards the shoulder
    EXPECT_NEAR(r.freqs[1][k], 10.0, 1e-9);
    EXPECT_NEAR(r.energy[1][k], 2.0, 1e-12);
    // Ridge 3 is the floor left after clearing 3 bins around 30 and around 10.
    EXPECT_GT(std::abs(r.freqs[2][k] - 30.0), 3.0);
    EXPECT_GT(std::abs(r.freqs[2][k] - 10.0), 3.0);
  }
  // A narrower gap lets the shoulder through as ridge 2.
  const auto narrow = sift::cli::stft_ridges(s, {}, 2, 1.5);
  EXPECT_NEAR(narrow.freqs[1][0], 32.0, 0.5);
}

TEST(TracksGlue, ParseOrdersKeepsTheTextAndRefusesBadItems) {
  const auto o = sift::cli::parse_orders("2,4.5,0.5", "--orders");
  ASSERT_EQ(o.size(), 3u);
  EXPECT_EQ(o[1].name, "4.5");
  EXPECT_EQ(o[1].value, 4.5);
  for (const char* bad : {"", "2,", "0", "-2", "2,2", "inf", "2;4"}) {
    EXPECT_THROW((void)sift::cli::parse_orders(bad, "--orders"), sift::cli::InputError) << bad;
  }
}

}  // namespace
