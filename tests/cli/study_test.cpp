// SPDX-License-Identifier: GPL-2.0-or-later
// `sift study`: the quick study end to end (every stage but `absorber`, which has its own
// test), its numbers against analytic truths, and how it refuses bad output folders. Plus the
// study's small helpers (track statistics, envelopes, the Markdown report).
#include "study/study.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>

#include "run_sift.hpp"
#include "study/analysis.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using sift::test::run_sift;
using sift::test::slurp;
using sift::test::TempDir;

constexpr double kRpm = 100.0 * 30.0 / std::numbers::pi;  // the paper's 100 rad/s

class StudyQuick : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    result_ = new sift::test::RunResult(
        run_sift({"study", *dir_ / "out", "--quick", "--only",
                  "modes,excitation,shift,sweep,campbell", "--threads", "2"}));
    if (result_->exit_code == 0)
      summary_ = new json(json::parse(slurp(*dir_ / "out/summary.json")));
  }
  static void TearDownTestSuite() {
    delete summary_;
    delete result_;
    delete dir_;
  }
  void SetUp() override {
    ASSERT_EQ(result_->exit_code, 0) << result_->err;
    ASSERT_NE(summary_, nullptr);
  }
  static const json& stage(const char* name) { return (*summary_)["stages"][name]; }
  static TempDir* dir_;
  static sift::test::RunResult* result_;
  static json* summary_;
};
TempDir* StudyQuick::dir_ = nullptr;
sift::test::RunResult* StudyQuick::result_ = nullptr;
json* StudyQuick::summary_ = nullptr;

TEST_F(StudyQuick, WritesEveryFileItListsAndNoTemporaryFolder) {
  const fs::path out = dir_->path() / "out";
  const auto& files = (*summary_)["files"];
  ASSERT_GE(files.size(), 15U);
  for (const auto& f : files) {
    const fs::path p = out / f.get<std::string>();
    EXPECT_TRUE(fs::is_regular_file(p)) << p;
    EXPECT_GT(fs::file_size(p), 100U) << p;
  }
  for (const char* f : {"report.md", "fig12_shift23_hht_stft.png", "fig15_campbell.png",
                        "fig14_dominant_tracks.png", "table2_modes.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  for (const auto& e : fs::directory_iterator(dir_->path()))
    EXPECT_EQ(e.path().filename(), "out") << "left behind: " << e.path();
  const std::string report = slurp(out / "report.md");
  EXPECT_NE(report.find("Table 4 (Hz)"), std::string::npos);
  EXPECT_NE(report.find("![Fig. 12"), std::string::npos);
}

TEST_F(StudyQuick, Table2PaperVariantThirdGear) {
  const auto& f = stage("modes")["table2"]["paper"][2]["frequency_hz"];
  const double printed[] = {33.21, 84.20, 356.81, 522.57};
  for (std::size_t k = 0; k < 4; ++k)
    EXPECT_NEAR(f[k + 2].get<double>(), printed[k], 5e-4 * printed[k]);
  EXPECT_LT(stage("modes")["table2_paper_variant_worst_damping_error_points"].get<double>(), 0.05);
}

TEST_F(StudyQuick, ShiftStftTrackSitsOnOrderTwo) {
  // At a constant 100 rad/s the strongest harmonic (order 2, 1.8 T_E0) is at 2·rpm/60 Hz; the
  // STFT's largest bin, refined, lands on it to within a fraction of its 3.9 Hz bin.
  const double f2 = 2.0 * kRpm / 60.0;
  EXPECT_NEAR(stage("shift")["order2_hz"].get<double>(), f2, 1e-9);
  const auto& m = stage("shift")["shift_2_3"];
  ASSERT_EQ(m.size(), 5U);  // STFT, EMD, EEMD, ICEEMDAN, order-masked EMD
  EXPECT_NEAR(m[0]["track_mode_hz"].get<double>(), f2, 1.0);
  // ... and its marginal spectrum peaks at orders 2 and 4.
  const auto& peaks = m[0]["marginal_peaks_hz"];
  ASSERT_EQ(peaks.size(), 2U);
  EXPECT_NEAR(peaks[0].get<double>(), f2, 1.0);
  EXPECT_NEAR(peaks[1].get<double>(), 2.0 * f2, 1.0);
  // The order-masked HHT sits on order 2 too (plain EMD's track sits near 37 Hz), and its
  // order-2 IMF follows the order line (median IF within 2 %; the quick run's 1.5 s window is
  // half shift transient).
  EXPECT_NEAR(m[4]["track_mode_hz"].get<double>(), f2, 1.0);
  EXPECT_GT(std::abs(m[1]["track_mode_hz"].get<double>() - f2), 3.0);
  const auto& dev = m[4]["imf_if_median_deviation_from_order"];
  ASSERT_EQ(dev.size(), 2U);
  EXPECT_LT(dev[1].get<double>(), 0.02);
}

TEST_F(StudyQuick, OrderMaskedSweepsFollowBothOrderLines) {
  const auto& s = stage("sweep")["order_masked_sweeps"];
  ASSERT_EQ(s.size(), 6U);
  for (const auto& g : s) {
    const auto& dev = g["imf_if_median_deviation_from_order"];
    ASSERT_EQ(dev.size(), 2U);
    EXPECT_LT(dev[0].get<double>(), 0.01) << "gear " << g["gear"];  // order 4
    EXPECT_LT(dev[1].get<double>(), 0.01) << "gear " << g["gear"];  // order 2
  }
}

TEST_F(StudyQuick, PhysicalBandsIgnoreTheGearAndLiteralBandsClimb) {
  const auto& t4 = stage("sweep")["table4"];
  ASSERT_EQ(t4.size(), 6U);
  const double T = stage("sweep")["seconds_per_gear"].get<double>();
  const double w0 = 1500.0 * std::numbers::pi / 30.0, w1 = 4500.0 * std::numbers::pi / 30.0;
  for (std::size_t g = 0; g < 6; ++g) {
    // Physical: order 2 runs 50 -> 150 Hz in every gear; the 5th-95th percentile trims 5 Hz
    // at each end; one 3.9 Hz bin of slack.
    const auto& ph = t4[g]["physical_stft"];
    EXPECT_NEAR(ph[0].get<double>(), 55.0, 5.0) << "gear " << g + 1;
    EXPECT_NEAR(ph[1].get<double>(), 145.0, 5.0) << "gear " << g + 1;
    // Paper-literal: order 2 at n(ω + t dω/dt)/2π over [(g) T, (g+1) T]; the same trimming
    // (5 % of a 200 Hz range) and bin slack.
    const double rate = (w1 - w0) / T, t0 = static_cast<double>(g) * T;
    const double lo = 2.0 * (w0 + t0 * rate) / (2 * std::numbers::pi);
    const double hi = 2.0 * (w1 + (t0 + T) * rate) / (2 * std::numbers::pi);
    const auto& li = t4[g]["literal_stft"];
    EXPECT_NEAR(li[0].get<double>(), lo + 10.0, 6.0) << "gear " << g + 1;
    EXPECT_NEAR(li[1].get<double>(), hi - 10.0, 6.0) << "gear " << g + 1;
    if (g > 0) {
      EXPECT_GT(t4[g]["literal_hht"][0].get<double>(), t4[g - 1]["literal_hht"][0].get<double>());
    }
  }
}

TEST_F(StudyQuick, CampbellCrossingsLieOnTheirOrderLines) {
  const auto& x = stage("campbell")["crossings"];
  ASSERT_FALSE(x.empty());
  for (const auto& c : x) {
    EXPECT_NEAR(c["frequency_hz"].get<double>(),
                c["order"].get<double>() * c["rpm"].get<double>() / 60.0, 1e-9);
    EXPECT_GE(c["rpm"].get<double>(), 1500.0);
    EXPECT_LE(c["rpm"].get<double>(), 4500.0);
  }
}

TEST(StudyCli, RefusesANonEmptyFolderWithoutForceAndKeepsIt) {
  TempDir d;
  fs::create_directories(d.path() / "out");
  { std::ofstream(d / "out/keep.txt") << "mine"; }
  const auto r = run_sift({"study", d / "out", "--quick", "--only", "campbell"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not empty"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(d / "out/keep.txt"), "mine");
  // With --force the old folder is replaced only once the new one is complete.
  const auto f = run_sift({"study", d / "out", "--quick", "--only", "campbell", "--force"});
  ASSERT_EQ(f.exit_code, 0) << f.err;
  EXPECT_FALSE(fs::exists(d / "out/keep.txt"));
  EXPECT_TRUE(fs::exists(d / "out/fig15_campbell.png"));
  for (const auto& e : fs::directory_iterator(d.path())) EXPECT_EQ(e.path().filename(), "out");
}

TEST(StudyCli, UnknownStageAndMissingParentAreUsageErrors) {
  TempDir d;
  auto r = run_sift({"study", d / "out", "--only", "modes,nosuch"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown stage 'nosuch'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "out"));
  r = run_sift({"study", d / "missing/out", "--quick"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  // A folder where nothing can be created (even by root): a usage error, not a crash.
  r = run_sift({"study", "/proc/sift-study-test", "--quick", "--only", "campbell"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cannot create"), std::string::npos) << r.err;
  r = run_sift({"study", "--list"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("absorber"), std::string::npos);
}

// ---- helpers ----

TEST(StudyHelpers, TrackModeAndPercentile) {
  const std::vector<double> f{10.0, 10.2, 9.9, 20.0, NAN, 10.1, 30.0};
  EXPECT_DOUBLE_EQ(sift::cli::study::track_mode(f, 0.5), 10.0);
  const std::vector<double> v{4.0, 1.0, 3.0, 2.0, NAN};
  EXPECT_DOUBLE_EQ(sift::cli::study::percentile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(sift::cli::study::percentile(v, 100.0), 4.0);
  EXPECT_DOUBLE_EQ(sift::cli::study::percentile(v, 50.0), 2.5);
  EXPECT_TRUE(std::isnan(sift::cli::study::percentile(std::vector<double>{NAN}, 50.0)));
}

TEST(StudyHelpers, EnvelopeKeepsEveryColumnsExtremes) {
  std::vector<double> t, y;
  for (int i = 0; i < 100000; ++i) {
    t.push_back(i * 1e-4);
    y.push_back(std::sin(2 * std::numbers::pi * 440.0 * i * 1e-4) * (1.0 + i * 1e-5));
  }
  const auto l = sift::cli::study::envelope_line(t, y, 500);
  ASSERT_EQ(l.x.size(), 1000U);
  // Each 200-sample column spans 8.8 periods: its range is the local amplitude.
  for (std::size_t c = 0; c < 500; ++c) {
    const double amp = 1.0 + static_cast<double>(c * 200 + 100) * 1e-5;
    EXPECT_NEAR(std::max(l.y[2 * c], l.y[2 * c + 1]), amp, 2e-3);
    EXPECT_NEAR(std::min(l.y[2 * c], l.y[2 * c + 1]), -amp, 2e-3);
  }
}

TEST(StudyHelpers, SlugMakesPlainFileNames) {
  EXPECT_EQ(sift::cli::study::slug("STFT (Hann 512, hop 64)"), "stft_hann_512_hop_64");
  EXPECT_EQ(sift::cli::study::slug("HHT, ICEEMDAN"), "hht_iceemdan");
  EXPECT_EQ(sift::cli::study::slug("--"), "");
}

TEST(StudyHelpers, ReportTableRejectsRaggedRows) {
  sift::cli::study::Report r;
  r.table({"a", "b"}, {{"1", "2"}});
  EXPECT_EQ(r.markdown(), "| a | b |\n| --- | --- |\n| 1 | 2 |\n\n");
  EXPECT_THROW(r.table({"a", "b"}, {{"1"}}), std::logic_error);
}

}  // namespace
