// SPDX-License-Identifier: GPL-2.0-or-later
// End to end: `sift study OUT --quick --only absorber` (cli/study/stage_absorber.cpp), run once;
// the checks read its summary.json, CSVs and report.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "run_sift.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using sift::test::run_sift;
using sift::test::slurp;
using sift::test::TempDir;
using testing::HasSubstr;

// The stage runs once (it is the expensive part); each check below is a function so that a
// failure names what it checked.
void check_files(const std::string& out) {
  SCOPED_TRACE("figures, tables and report");
  for (const char* f :
       {"report.md", "summary.json", "fig17_g2_J1_following.png", "fig18_transient_following.png",
        "fig19_transient_modified.png", "fig20_g2_J1_three_schemes.png",
        "fig22_g2_J2_three_schemes.png", "fig23_g4_J1_three_schemes.png", "absorber_reductions.csv",
        "absorber_g2_J1_transient_frequencies.csv", "absorber_g2_J1_envelope.csv",
        "absorber_g4_J1_windowed_rms.csv"}) {
    const fs::path p = fs::path(out) / f;
    EXPECT_TRUE(fs::is_regular_file(p)) << f;
    if (fs::is_regular_file(p)) {
      EXPECT_GT(fs::file_size(p), 100U) << f;
    }
  }
  const std::string report = slurp(fs::path(out) / "report.md");
  EXPECT_THAT(report, HasSubstr("fig22_g2_J2_three_schemes.png"));
  EXPECT_THAT(report, HasSubstr("25.0 %"));  // the paper's number beside Sift's
  EXPECT_THAT(report, HasSubstr("Fig. 21"));
}

void check_levels(const json& stage) {
  SCOPED_TRACE("every case and scheme has finite levels");
  const json& cases = stage["cases"];
  ASSERT_EQ(cases.size(), 3U);
  for (const auto& [key, c] : cases.items()) {
    const json& s = c["schemes"];
    ASSERT_EQ(s.size(), 5U) << key;
    for (const auto& [name, v] : s.items()) {
      const double rms = v["rms_rad"].get<double>();
      const double peak = v["peak_rad"].get<double>();
      EXPECT_TRUE(std::isfinite(rms) && rms > 0.0) << key << " " << name;
      // A peak is at least the RMS, and for these sums of sines not absurdly more.
      EXPECT_GE(peak, rms) << key << " " << name;
      EXPECT_LT(peak, 20.0 * rms) << key << " " << name;
    }
    // Without an absorber the sweep's RMS is close to the quasi-static estimate from the
    // frequency response (sim::frf), an independent route: a wrong filter, scaling or channel
    // would show here. (Measured 0.2 % apart; a fast sweep builds resonances up less: 5 %.)
    const double rms = s["none"]["rms_rad"].get<double>();
    const double est = s["none"]["quasi_static_rms_rad"].get<double>();
    EXPECT_NEAR(rms, est, 0.05 * est) << key;
  }
}

void check_schemes_differ(const json& stage) {
  SCOPED_TRACE("absorber schemes change the response");
  for (const auto& [key, c] : stage["cases"].items()) {
    const double none = c["schemes"]["none"]["rms_rad"].get<double>();
    for (const char* s : {"follow", "modified", "band_follow", "band_modified"}) {
      const double rms = c["schemes"][s]["rms_rad"].get<double>();
      EXPECT_GT(std::abs(rms - none) / none, 0.01) << key << " " << s;
      // The stored change is the one these numbers give.
      EXPECT_NEAR(c["schemes"][s]["rms_change_pct"].get<double>(), 100.0 * (rms - none) / none,
                  1e-9)
          << key << " " << s;
    }
  }
  // The absorber at the excitation node following the dominant order takes most of it out.
  const json& a = stage["cases"]["g2_J1"]["schemes"];
  EXPECT_LT(a["follow"]["rms_rad"].get<double>(), a["none"]["rms_rad"].get<double>());
}

// Without an absorber, the 2nd-gear twist at steady speed (order 2 of the engine torque) is
// the linear model's frequency response times the harmonic: the time simulation and sim::frf
// are independent routes to it. A fixed absorber at J1 tuned to that frequency is an
// antiresonance: J1 stands still at that frequency and the twist nearly vanishes.
void check_antiresonance(const json& stage) {
  SCOPED_TRACE("a fixed absorber is an antiresonance matching the frequency response");
  const json& r = stage["antiresonance"];
  const double sim_none = r["sim_amplitude_none_rad"].get<double>();
  const double frf_none = r["frf_amplitude_none_rad"].get<double>();
  const double sim_abs = r["sim_amplitude_absorber_rad"].get<double>();
  const double frf_abs = r["frf_amplitude_absorber_rad"].get<double>();
  EXPECT_GT(sim_none, 1e-5);
  EXPECT_NEAR(sim_none, frf_none, 0.01 * frf_none);
  EXPECT_LT(sim_abs, 0.2 * sim_none);
  EXPECT_NEAR(sim_abs, frf_abs, 0.05 * frf_none);
}

void check_couplings(const json& stage) {
  SCOPED_TRACE("coupling points lie on the absorber tuning");
  // 100 % following the Table 4 band (180 -> 420 Hz) in 2nd gear with the absorber at J1
  // must veer with the mode the band crosses (the model's 287 Hz mode 5).
  const json& cp = stage["couplings"]["g2_J1"]["band_follow"];
  ASSERT_FALSE(cp.empty());
  bool mode5 = false;
  for (const auto& p : cp) {
    const double t = p["time_s"].get<double>();
    const double dur = stage["settings"]["duration_s"].get<double>();
    EXPECT_GE(t, 0.0);
    EXPECT_LE(t, dur);
    const double tuning = 180.0 + (420.0 - 180.0) * t / dur;
    EXPECT_NEAR(p["frequency_hz"].get<double>(), tuning, 0.1 * tuning);
    mode5 = mode5 || p["mode"].get<int>() == 5;
  }
  EXPECT_TRUE(mode5);
}

TEST(StudyAbsorberTest, QuickStudyComputesTheAbsorberCases) {
  const TempDir dir;
  const std::string out = (dir.path() / "study").string();
  const auto r = run_sift({"-q", "study", out, "--quick", "--only", "absorber"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json summary = json::parse(slurp(fs::path(out) / "summary.json"));
  ASSERT_TRUE(summary.contains("stages") && summary["stages"].contains("absorber"));
  const json& stage = summary["stages"]["absorber"];
  EXPECT_TRUE(summary["quick"].get<bool>());
  check_files(out);
  check_levels(stage);
  check_schemes_differ(stage);
  check_antiresonance(stage);
  check_couplings(stage);
}

}  // namespace
