// SPDX-License-Identifier: GPL-2.0-or-later
// End to end: `sift stft`, `sift psd`, `sift peaks` and `sift bench stft` on signals written
// into a temporary folder. Numbers are compared with the library computed in-process (whose
// agreement with scipy is tested in tests/fft/scipy_reference_test.cpp).
#include "sift/fft/stft.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "csv.hpp"
#include "npy.hpp"
#include "run_sift.hpp"
#include "signals.hpp"

namespace {

using sift::test::run_sift;
using sift::test::TempDir;
using testing::HasSubstr;

/// Writes x as a one-column CSV (header "x"); read back with --fs.
std::string write_signal(const TempDir& d, const std::string& name, const std::vector<double>& x) {
  std::ofstream out(d / name);
  out << "x\n";
  char buf[32];
  for (double v : x) {
    std::snprintf(buf, sizeof buf, "%.17g\n", v);
    out << buf;
  }
  return d / name;
}

using sift::test::Csv;
using sift::test::parse_csv;
using sift::test::read_csv;

TEST(SiftStft, ScipyPresetWritesAbsOfScipyStftTransposed) {
  TempDir d;
  const auto x = sift::test::gaussian_noise(1000, 3);
  const auto in = write_signal(d, "x.csv", x);
  const auto r = run_sift(
      {"stft", in, "--fs", "100", "--preset", "scipy", "--frame", "64", "-o", d / "z.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv c = read_csv(d / "z.csv");
  const auto z = sift::fft::stft(x, sift::fft::StftOptions::scipy(64, 100.0));
  ASSERT_EQ(c.header.size(), z.bins() + 1);
  EXPECT_EQ(c.header[0], "time_s");
  EXPECT_EQ(c.header[1], "0");
  EXPECT_EQ(c.header[2], "1.5625");
  ASSERT_EQ(c.rows.size(), z.frames());
  double worst = 0.0;
  for (std::size_t k = 0; k < z.frames(); ++k) {
    EXPECT_DOUBLE_EQ(c.rows[k][0], z.times[k]);
    for (std::size_t b = 0; b < z.bins(); ++b)
      worst = std::max(
          worst, std::abs(c.rows[k][b + 1] - std::abs(z.values(static_cast<Eigen::Index>(k),
                                                               static_cast<Eigen::Index>(b)))));
  }
  EXPECT_LT(worst, 1e-15);  // 17 significant digits in the CSV
}

TEST(SiftStft, ToneReadsItsAmplitudeAndBandDbAndComplexOptionsShapeTheOutput) {
  TempDir d;
  const double fs = 1024.0;
  const auto in = write_signal(d, "tone.csv", sift::test::tone(8192, fs, 64.0, 0.5));
  auto r = run_sift({"stft", in, "--fs", "1024", "--frame", "256", "--hop", "64", "--fmin", "32",
                     "--fmax", "96", "-o", d / "a.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  Csv c = read_csv(d / "a.csv");
  ASSERT_EQ(c.header.size(), 1U + 17U);  // bins 8..24 of 4 Hz
  EXPECT_EQ(c.header[1], "32");
  EXPECT_EQ(c.header.back(), "96");
  EXPECT_NEAR(c.rows[40][1 + 8], 0.5, 1e-9);  // 64 Hz column in peak units
  r = run_sift({"stft", in, "--fs", "1024", "--frame", "256", "--scaling", "rms", "--db", "-o",
                d / "b.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  c = read_csv(d / "b.csv");
  EXPECT_NEAR(c.rows[20][1 + 16], 20.0 * std::log10(0.5 / std::numbers::sqrt2), 1e-8);
  r = run_sift({"stft", in, "--fs", "1024", "--frame", "256", "--complex", "--fmax", "8", "-o",
                d / "c.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  c = read_csv(d / "c.csv");
  EXPECT_THAT(c.header,
              testing::ElementsAre("time_s", "re_0", "im_0", "re_4", "im_4", "re_8", "im_8"));
}

TEST(SiftStft, NpyOutputHasFramesByBinsAndAxesInTheSideFile) {
  TempDir d;
  const auto in = write_signal(d, "x.csv", sift::test::uniform_noise(2000, 1));
  const auto r = run_sift({"stft", in, "--fs", "8", "--frame", "128", "--hop", "32", "--nfft",
                           "256", "-o", d / "z.npy"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream side(d / "z.npy.json");
  const auto j = nlohmann::json::parse(side);
  const std::size_t frames = j["times_s"].size(), bins = j["freqs_hz"].size();
  EXPECT_EQ(bins, 129U);
  EXPECT_EQ(frames, (2000U + 128U - 128U) / 32U + 1U);
  EXPECT_EQ(j["layout"], "frames x bins");
  EXPECT_DOUBLE_EQ(j["freqs_hz"][1].get<double>(), 8.0 / 256.0);
  const std::string npy = sift::test::slurp(d.path() / "z.npy");
  ASSERT_GT(npy.size(), 10U);
  EXPECT_EQ(npy.substr(1, 5), "NUMPY");
  EXPECT_THAT(npy, HasSubstr(std::to_string(frames) + ", " + std::to_string(bins)));
}

TEST(SiftStft, BadOptionsExitWithCode2AndNameTheField) {
  TempDir d;
  const auto in = write_signal(d, "x.csv", sift::test::uniform_noise(500, 1));
  auto r = run_sift({"stft", in, "--fs", "1", "--frame", "64", "--hop", "65", "-o", d / "z.csv"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("hop_size = 65"));
  r = run_sift({"stft", in, "--fs", "1", "--window", "gauss", "-o", d / "z.csv"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("gauss"));
  r = run_sift({"stft", in, "--fs", "1", "-o", d / "z.txt"});
  EXPECT_EQ(r.exit_code, 2);
  r = run_sift({"stft", in, "--fs", "1", "--fmin", "0.6", "-o", d / "z.csv"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--fmin"));
}

TEST(SiftPsd, WelchLevelOfNoiseAndToneAmplitude) {
  TempDir d;
  const double fs = 1000.0, sigma = 0.5;
  auto x = sift::test::gaussian_noise(1 << 16, 8, sigma);
  const auto tone = sift::test::tone(x.size(), fs, 125.0, 2.0);
  auto r = run_sift({"psd", write_signal(d, "n.csv", x), "--fs", "1000", "-o", d / "p.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  Csv c = read_csv(d / "p.csv");
  EXPECT_THAT(c.header, testing::ElementsAre("freq_hz", "psd"));
  ASSERT_EQ(c.rows.size(), 129U);
  double level = 0.0;
  for (std::size_t b = 1; b < 128; ++b) level += c.rows[b][1] / 127.0;
  EXPECT_NEAR(level, 2.0 * sigma * sigma / fs, 0.03 * 2.0 * sigma * sigma / fs);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = tone[i];
  r = run_sift({"psd", write_signal(d, "t.csv", x), "--fs", "1000", "--scaling", "peak", "--band",
                "100:150", "-o", d / "a.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  c = read_csv(d / "a.csv");
  double best = 0.0, at = 0.0;
  for (const auto& row : c.rows)
    if (row[1] > best) {
      best = row[1];
      at = row[0];
    }
  EXPECT_NEAR(at, 125.0, 1e-9);
  EXPECT_NEAR(best, 2.0, 1e-6);
  EXPECT_GE(c.rows.front()[0], 100.0);
  EXPECT_LE(c.rows.back()[0], 150.0);
}

TEST(SiftPeaks, DominantTrackFollowsAChirpInsideTheBand) {
  TempDir d;
  const double fs = 4000.0;
  auto x = sift::test::linear_chirp(16000, fs, 200.0, 600.0, 1.5);
  const auto hum = sift::test::tone(x.size(), fs, 50.0, 3.0);  // stronger, outside the band
  for (std::size_t i = 0; i < x.size(); ++i) x[i] += hum[i];
  const auto r = run_sift({"peaks", write_signal(d, "c.csv", x), "--fs", "4000", "--band",
                           "100:", "--frame", "512", "-o", d / "track.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv c = read_csv(d / "track.csv");
  EXPECT_THAT(c.header, testing::ElementsAre("time_s", "freq_hz", "amplitude"));
  const double rate = 400.0 / (15999.0 / fs);
  std::size_t checked = 0;
  for (const auto& row : c.rows) {
    if (row[0] < 0.2 || row[0] > 3.8) continue;
    EXPECT_NEAR(row[1], 200.0 + rate * row[0], 2.0) << row[0];
    EXPECT_NEAR(row[2], 1.5, 0.15) << row[0];
    ++checked;
  }
  EXPECT_GT(checked, 100U);
  const auto ridge = run_sift({"peaks", d / "c.csv", "--fs", "4000", "--band", "100:", "--frame",
                               "512", "--method", "ridge", "--max-rate", "200", "-o", d / "r.csv"});
  ASSERT_EQ(ridge.exit_code, 0) << ridge.err;
  const Csv rc = read_csv(d / "r.csv");
  ASSERT_EQ(rc.rows.size(), c.rows.size());
  for (const auto& row : rc.rows) {
    if (row[0] >= 0.2 && row[0] <= 3.8) {
      EXPECT_NEAR(row[1], 200.0 + rate * row[0], 2.0) << row[0];
    }
  }
}

TEST(SiftBenchStft, ReportsThroughputAndRatioToRawFftw) {
  const auto r = run_sift({"bench", "stft", "--frames", "256,1024", "--length", "65536",
                           "--min-time", "0.01", "--json", "-", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out.substr(r.out.find('[')));
  ASSERT_EQ(j.size(), 2U);
  EXPECT_EQ(j[1]["frame"], 1024);
  EXPECT_GT(j[1]["samples_per_s"].get<double>(), 0.0);
  EXPECT_GT(j[1]["ratio_to_fft"].get<double>(), 0.0);
}

}  // namespace

namespace {

// The NPY matrix (frames x bins, written from the magnitudes where they lie) holds the CSV's
// cells (17 significant digits: the same doubles), for the whole spectrogram, in dB, and for a
// band; and --complex's re/im pairs likewise.
TEST(SiftStft, NpyCellsAreTheCsvCellsForEveryLayout) {
  TempDir d;
  const auto in = write_signal(d, "x.csv", sift::test::gaussian_noise(3000, 11));
  const std::vector<std::vector<std::string>> variants = {
      {}, {"--db"}, {"--fmin", "10", "--fmax", "30", "--scaling", "psd"}, {"--complex"}};
  for (const auto& extra : variants) {
    std::vector<std::string> npy = {"stft", in,      "--fs", "100", "--frame",
                                    "128",  "--hop", "32",   "-o",  d / "z.npy"};
    std::vector<std::string> csv = {"stft", in,      "--fs", "100", "--frame",
                                    "128",  "--hop", "32",   "-o",  d / "z.csv"};
    npy.insert(npy.end(), extra.begin(), extra.end());
    csv.insert(csv.end(), extra.begin(), extra.end());
    const auto rn = run_sift(npy);
    ASSERT_EQ(rn.exit_code, 0) << rn.err;
    const auto rc = run_sift(csv);
    ASSERT_EQ(rc.exit_code, 0) << rc.err;
    const auto m = sift::test::read_npy(d / "z.npy");
    const Csv c = read_csv(d / "z.csv");
    ASSERT_EQ(m.rows, c.rows.size());
    ASSERT_EQ(m.cols + 1, c.header.size());  // the CSV's time column
    for (std::size_t k = 0; k < m.rows; ++k)
      for (std::size_t b = 0; b < m.cols; ++b)
        ASSERT_EQ(m.at(k, b), c.rows[k][b + 1]) << "frame " << k << " column " << b;
  }
}

TEST(SiftStft, AFrameShorterThanTheDefaultHopAsksForAHop) {
  TempDir d;
  const auto in = write_signal(d, "x.csv", sift::test::gaussian_noise(3000, 11));
  const auto r = run_sift({"stft", in, "--fs", "100", "--frame", "128", "-o", d / "z.npy"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--frame 128 is shorter than the default hop of 256 samples: "
                               "give --hop (e.g. --hop 32)"));
  EXPECT_FALSE(std::filesystem::exists(d / "z.npy"));
}

}  // namespace
