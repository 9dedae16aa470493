// SPDX-License-Identifier: GPL-2.0-or-later
// End to end: `sift emd` writes time_s, imf_1..imf_K, residue that sum back to the input, a
// JSON summary with the diagnostics, and refuses bad options with exit code 2;
// `sift bench emd --json` gives one record per size.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "csv.hpp"
#include "run_sift.hpp"

namespace {

using sift::test::run_sift;
using sift::test::TempDir;
using testing::HasSubstr;

// Two tones at fs = 1000 Hz as a one-column CSV (used with --fs).
std::string write_input(const TempDir& dir, std::size_t n) {
  const std::string path = dir / "x.csv";
  std::ofstream out(path);
  out.precision(17);
  out << "x\n";
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i);
    out << std::sin(2.0 * M_PI * t / 16.0) + std::sin(2.0 * M_PI * t / 64.0 + 0.3) << "\n";
  }
  return path;
}

using sift::test::Csv;
using sift::test::parse_csv;
using sift::test::read_csv;

TEST(SiftEmd, WritesCompleteImfsAndSummary) {
  TempDir dir;
  const std::string in = write_input(dir, 1024);
  for (const char* method : {"emd", "eemd", "ceemdan", "iceemdan"}) {
    const std::string out = dir / (std::string(method) + ".csv");
    const std::string sum = dir / (std::string(method) + ".json");
    const auto r = run_sift({"emd", in, "--fs", "1000", "--method", method, "--ensemble", "8",
                             "--threads", "2", "-o", out, "--summary", sum, "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << method << ": " << r.err;
    const Csv c = read_csv(out);
    ASSERT_GE(c.header.size(), 4U);
    EXPECT_EQ(c.header.front(), "time_s");
    EXPECT_EQ(c.header[1], "imf_1");
    EXPECT_EQ(c.header.back(), "residue");
    ASSERT_EQ(c.rows.size(), 1024U);
    // The CSV has 17 significant digits: the columns sum back to the input to ~1e-15 of |x|;
    // 1e-12 is the library's completeness bound.
    double worst = 0.0;
    for (std::size_t i = 0; i < c.rows.size(); ++i) {
      const double t = static_cast<double>(i);
      const double x = std::sin(2.0 * M_PI * t / 16.0) + std::sin(2.0 * M_PI * t / 64.0 + 0.3);
      double s = 0.0;
      for (std::size_t k = 1; k < c.rows[i].size(); ++k) s += c.rows[i][k];
      worst = std::max(worst, std::abs(s - x));
      ASSERT_NEAR(c.rows[i][0], t / 1000.0, 1e-12);
    }
    EXPECT_LT(worst, 1e-12) << method;
    std::ifstream js(sum);
    const auto j = nlohmann::json::parse(js);
    EXPECT_EQ(j["method"], method);
    EXPECT_EQ(j["imf_count"].get<std::size_t>(), c.header.size() - 2);
    EXPECT_LT(j["reconstruction_error"].get<double>(), 1e-12);
    EXPECT_EQ(j["imfs"].size(), c.header.size() - 2);
    EXPECT_TRUE(j["imfs"][0].contains("siftings"));
  }
}

TEST(SiftEmd, OptionsReachTheLibrary) {
  TempDir dir;
  const std::string in = write_input(dir, 512);
  const std::string sum = dir / "s.json";
  const auto r =
      run_sift({"emd", in, "--fs", "1000", "--stop", "fixed:7", "--spline", "pchip", "--boundary",
                "linear", "--max-imfs", "2", "-o", dir / "o.npy", "--summary", sum, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream js(sum);
  const auto j = nlohmann::json::parse(js);
  EXPECT_EQ(j["imf_count"], 2);
  EXPECT_EQ(j["imfs"][0]["siftings"], 7);
  EXPECT_EQ(j["imfs"][0]["stop"], "fixed");
  const auto p = run_sift({"emd", in, "--fs", "1000", "--preset", "rilling", "-o", dir / "p.csv",
                           "--summary", sum, "--quiet"});
  ASSERT_EQ(p.exit_code, 0) << p.err;
  std::ifstream js2(sum);
  EXPECT_EQ(nlohmann::json::parse(js2)["imfs"][0]["stop"], "rilling");
}

// Normalised inner product of the first IMF column with the fast tone of write_input, away
// from the ends.
double fast_tone_match(const Csv& c) {
  double dot = 0.0, nn = 0.0, tt = 0.0;
  for (std::size_t i = 100; i + 100 < c.rows.size(); ++i) {
    const double fast = std::sin(2.0 * M_PI * static_cast<double>(i) / 16.0);
    dot += c.rows[i][1] * fast;
    nn += c.rows[i][1] * c.rows[i][1];
    tt += fast * fast;
  }
  return dot / std::sqrt(nn * tt);
}

TEST(SiftEmd, MasksAndDiagnostics) {
  // Masks in Hz above each of the two tones (1000/16 and 1000/64 Hz) give one IMF per tone;
  // the summary carries the leak, both orthogonality indices (named) and the non-IMF count.
  TempDir dir;
  const std::string in = write_input(dir, 1024);
  const std::string sum = dir / "m.json";
  const auto r = run_sift({"emd", in, "--fs", "1000", "--preset", "emd", "--mask", "100,25", "-o",
                           dir / "m.csv", "--summary", sum, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv c = read_csv(dir / "m.csv");
  ASSERT_EQ(c.header.size(), 4U);  // time, two IMFs, residue
  EXPECT_GT(fast_tone_match(c), 0.98);
  std::ifstream js(sum);
  const auto j = nlohmann::json::parse(js);
  EXPECT_EQ(j["imf_count"], 2);
  EXPECT_GT(j["energy_leak"].get<double>(), 0.0);
  EXPECT_TRUE(j.contains("orthogonality_emdm"));
  EXPECT_THAT(j["orthogonality_emdm_definition"].get<std::string>(), HasSubstr("emd.m"));
  EXPECT_TRUE(j.contains("non_imfs"));
  EXPECT_TRUE(j["imfs"][0].contains("is_imf"));
  // The ensembles take masks too: EEMD's members are masked EMDs with the same masks. Sift's
  // adaptive rule (the default outside --preset emd) puts each mask on its component's
  // frequency (62.5 and 15.625 Hz), where the emd package's rule wants them above it.
  const auto e =
      run_sift({"emd", in, "--fs", "1000", "--method", "eemd", "--ensemble", "8", "--noise", "0.02",
                "--mask", "62.5,15.625", "-o", dir / "e.csv", "--quiet"});
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const Csv ec = read_csv(dir / "e.csv");
  ASSERT_EQ(ec.header.size(), 4U);
  EXPECT_GT(fast_tone_match(ec), 0.95);
}

TEST(SiftEmd, BadOptionsExitWithTwo) {
  TempDir dir;
  const std::string in = write_input(dir, 256);
  for (std::vector<std::string> bad : {
           std::vector<std::string>{"--stop", "often"},
           std::vector<std::string>{"--stop", "rilling:0.1,0.5"},
           std::vector<std::string>{"--spline", "cubic"},
           std::vector<std::string>{"--boundary", "wrap"},
           std::vector<std::string>{"--method", "vmd"},
           std::vector<std::string>{"--preset", "octave"},
           std::vector<std::string>{"--mask", "600"},  // above Nyquist (500 Hz)
           std::vector<std::string>{"--mask", "64,x"},
           std::vector<std::string>{"--stop", "fixh:0"},
       }) {
    std::vector<std::string> args = {"emd", in, "--fs", "1000", "-o", dir / "o.csv"};
    args.insert(args.end(), bad.begin(), bad.end());
    const auto r = run_sift(args);
    EXPECT_EQ(r.exit_code, 2) << bad[0] << " " << bad[1];
    EXPECT_THAT(r.err, HasSubstr(bad[0]));  // the option, in the user's words
  }
}

TEST(SiftBenchEmd, GivesRecords) {
  TempDir dir;
  const std::string js = dir / "b.json";
  const auto r = run_sift(
      {"bench", "emd", "--sizes", "2000,4000", "--min-time", "0.01", "--json", js, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(js);
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j.size(), 2U);
  for (const auto& rec : j) {
    EXPECT_GT(rec["emd_s"].get<double>(), 0.0);
    EXPECT_GT(rec["fft_s"].get<double>(), 0.0);
    EXPECT_NEAR(rec["ratio_to_fft"].get<double>(),
                rec["emd_s"].get<double>() / rec["fft_s"].get<double>(), 1e-9);
    EXPECT_GT(rec["ns_per_sample_sift"].get<double>(), 0.0);
    EXPECT_EQ(rec["siftings"].get<std::size_t>() % 10, 0U);  // 10 fixed siftings per IMF
  }
}

}  // namespace
