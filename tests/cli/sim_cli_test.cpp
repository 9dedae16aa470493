// SPDX-License-Identifier: GPL-2.0-or-later
// End to end: the sim commands (`modes`, `frf`, `simulate`, `campbell`, `sensitivity`,
// `bench sim`) and the powertrain configuration reader.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pipeline/errors.hpp"
#include "pipeline/powertrain_config.hpp"
#include "run_sift.hpp"
#include "sift/io/signal.hpp"
#include "sift/sim/dual_clutch.hpp"
#include "sift/sim/modes.hpp"

namespace {

using nlohmann::json;
using sift::test::run_sift;
using sift::test::source_path;
using testing::HasSubstr;
using testing::StartsWith;

struct Csv {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  [[nodiscard]] std::size_t column(const std::string& name) const {
    const auto it = std::find(names.begin(), names.end(), name);
    EXPECT_NE(it, names.end()) << name;
    return static_cast<std::size_t>(it - names.begin());
  }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

Csv read_csv(const std::string& path) {
  std::ifstream in(path);
  Csv c;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (c.names.empty()) {
      c.names = split(line);
      continue;
    }
    std::vector<double> row;
    for (const auto& cell : split(line)) row.push_back(std::stod(cell));
    c.rows.push_back(std::move(row));
  }
  return c;
}

int lines_of(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

TEST(SiftModes, PaperVariantThirdGearReproducesTable2) {
  const auto r = run_sift({"modes", "--gear", "3", "--variant", "paper", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["variant"], "paper");
  ASSERT_EQ(j["gears"].size(), 1U);
  const json& modes = j["gears"][0]["modes"];
  ASSERT_EQ(modes.size(), 6U);
  EXPECT_TRUE(modes[0]["rigid"].get<bool>());
  // Table 2: modes 3-6 within 0.05 %, the paper's damping ratios of modes 2-5 within 0.05 points.
  const double f[] = {33.21, 84.20, 356.81, 522.57};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(modes[i + 2]["frequency_hz"].get<double>(), f[i], 5e-4 * f[i]) << i + 3;
  }
  const double z[] = {12.50, 22.03, 3.12, 0.12};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(100.0 * modes[i + 1]["damping_paper"].get<double>(), z[i], 0.05) << i + 2;
  }
  EXPECT_EQ(j["gears"][0]["dofs"].size(), 6U);
  EXPECT_EQ(modes[3]["shape"].size(), 6U);
}

TEST(SiftModes, TableListsEveryGear) {
  const auto r = run_sift({"modes", "--shapes"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (int g = 1; g <= 6; ++g) EXPECT_THAT(r.out, HasSubstr("gear " + std::to_string(g)));
  EXPECT_THAT(r.out, HasSubstr("mode shapes"));
  EXPECT_THAT(r.out, HasSubstr("77.85"));  // consistent variant, 3rd gear, mode 4
}

TEST(SiftSimulate, ShiftWritesAnExactGridAndAManifest) {
  sift::test::TempDir d;
  const std::string out = d / "shift.csv";
  const auto r = run_sift({"simulate", "shift", "--from", "2", "--to", "3", "--fs", "2000",
                           "--duration", "2", "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv c = read_csv(out);
  ASSERT_FALSE(c.names.empty());
  EXPECT_EQ(c.names.front(), "time_s");
  for (const char* n : {"theta_J1", "omega_J1", "accel_J1", "theta_J2-theta_J1", "slip_clutch_odd",
                        "torque_clutch_even", "rpm"}) {
    EXPECT_THAT(c.names, testing::Contains(n));
  }
  ASSERT_EQ(c.rows.size(), 4001U);
  for (std::size_t k = 0; k < c.rows.size(); ++k) {
    ASSERT_NEAR(c.rows[k][0], static_cast<double>(k) / 2000.0, 1e-12) << k;
    ASSERT_EQ(c.rows[k].size(), c.names.size());
  }
  const json m = json::parse(sift::test::slurp(out + ".manifest.json"));
  EXPECT_EQ(m["sample_rate"], 2000.0);
  EXPECT_EQ(m["scenario"], "shift");
  EXPECT_EQ(m["channels"].get<std::vector<std::string>>(), c.names);
  EXPECT_EQ(m["units"]["omega_J1"], "rad/s");
  EXPECT_EQ(m["rpm_track"]["mode"], "constant");
  EXPECT_EQ(m["rpm_track"]["column"], "rpm");
  EXPECT_EQ(m["shifts"][0]["from"], 2);
  EXPECT_EQ(m["shifts"][0]["to"], 3);
  bool odd_locked = false;
  for (const auto& e : m["clutch_events"]) {
    if (e["clutch"] == "clutch_odd" && e["locked"].get<bool>()) {
      odd_locked = true;
      EXPECT_GT(e["time_s"].get<double>(), 0.5);
    }
  }
  EXPECT_TRUE(odd_locked);
  EXPECT_EQ(m["parameters"]["inertias"]["J1"], 0.40);
  EXPECT_EQ(m["solver"]["integrator"], "bdf");  // auto keeps BDF where there are clutches
  // The on-coming clutch's slip is gone at the end.
  EXPECT_NEAR(c.rows.back()[c.column("slip_clutch_odd")], 0.0, 1e-3);
}

TEST(SiftSimulate, WavKeepsPhysicalUnitsInFloat) {
  sift::test::TempDir d;
  const std::string out = d / "steady.wav";
  const auto r =
      run_sift({"simulate", "steady", "--gear", "3", "--rpm", "1800", "--duration", "0.05", "--fs",
                "4000", "--channels", "theta_J2-theta_J1,rpm", "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json m = json::parse(sift::test::slurp(out + ".manifest.json"));
  EXPECT_EQ(m["channels"], json({"theta_J2-theta_J1", "rpm"}));
  EXPECT_TRUE(m["time_column"].is_null());
  const sift::io::Signal s = sift::io::read_signal(out);
  ASSERT_EQ(s.channels.size(), 2U);
  EXPECT_EQ(s.frames(), 201U);
  EXPECT_EQ(s.sample_rate, 4000.0);
  EXPECT_EQ(s.channels[1].front(), 1800.0);  // rpm, not scaled into [-1, 1]
  // The static twist of K1 under the 100 N m mean torque, -0.01 rad, plus the ripple.
  EXPECT_NEAR(s.channels[0].back(), -0.01, 0.01);
}

TEST(SiftSimulate, BadConfigIsOneLineNamingFileAndPath) {
  sift::test::TempDir d;
  const std::pair<const char*, const char*> cases[] = {
      {R"({"inertias": {"J1": 0.4, "J7": 1.0}})", "inertias.J7"},
      {R"({"inertias": {"J1": "heavy"}})", "inertias.J1"},
      {R"({"inertias": {"J1": -0.4}})", "inertias.J1"},
      {R"({"gears": [{"i1": 3.46, "i2": 4.12, "i3": 3.04}, {"i1": 2.05, "i2": "x", "i3": 1}]})",
       "gears[1].i2"},
      {R"({"stiffness": {"K1": 1e4}})", "stiffness"},
      {R"({"clutch": {"surfaces": 1.5}})", "clutch.surfaces"},
      {R"({"inertias": {"J1": 0.4,})", "not valid JSON"}};
  int k = 0;
  for (const auto& [text, path] : cases) {
    const std::string file = d / ("bad" + std::to_string(k++) + ".json");
    std::ofstream(file) << text;
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"modes", "--config", file},
          std::vector<std::string>{"simulate", "steady", "--config", file, "--duration", "0.01",
                                   "-o", d / "t.csv"}}) {
      const auto r = run_sift(args);
      EXPECT_EQ(r.exit_code, 2) << text;
      EXPECT_EQ(lines_of(r.err), 1) << r.err;
      EXPECT_THAT(r.err, StartsWith("sift: " + file + ": ")) << r.err;
      EXPECT_THAT(r.err, HasSubstr(path)) << r.err;
    }
  }
  EXPECT_FALSE(std::filesystem::exists(d / "t.csv"));
}

TEST(SiftSimulate, MissingOutputFolderExitsTwoAndLeavesNothing) {
  sift::test::TempDir d;
  const std::string out = d / "no-such-folder/trace.csv";
  const auto r = run_sift({"simulate", "steady", "--duration", "0.05", "-o", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(lines_of(r.err), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("no-such-folder"));
  EXPECT_TRUE(std::filesystem::is_empty(d.path()));
}

TEST(SiftSimulate, UsageErrorsExitTwo) {
  sift::test::TempDir d;
  const std::vector<std::vector<std::string>> cases = {
      {"simulate", "shift", "--from", "2", "--to", "4", "-o", d / "a.csv"},
      {"simulate", "sweep", "--rpm", "1500", "-o", d / "a.csv"},
      {"simulate", "steady", "--scheme", "follow", "-o", d / "a.csv"},
      {"simulate", "steady", "-o", d / "a.txt"},
      {"simulate", "sequence", "--gears", "1,3", "-o", d / "a.csv"},
      {"simulate", "steady", "--integrator", "rk4", "-o", d / "a.csv"},
      {"frf", "--input", "J9", "-o", d / "f.csv"},
      {"modes", "--gear", "7"}};
  for (const auto& args : cases) {
    const auto r = run_sift(args);
    EXPECT_EQ(r.exit_code, 2) << args[1] << " " << r.err;
    EXPECT_EQ(lines_of(r.err), 1) << r.err;
  }
  EXPECT_TRUE(std::filesystem::is_empty(d.path()));
}

TEST(SiftFrf, EqualsTheLibrarysFrf) {
  sift::test::TempDir d;
  const std::string out = d / "frf.csv";
  const auto r = run_sift({"frf", "--gear", "3", "--input", "J1", "--output", "J2-J1", "--fmin",
                           "10", "--fmax", "100", "--points", "10", "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv c = read_csv(out);
  EXPECT_EQ(c.names,
            (std::vector<std::string>{"freq_hz", "magnitude", "phase_deg", "real", "imag"}));
  ASSERT_EQ(c.rows.size(), 10U);
  const auto p = sift::cli::read_powertrain_config(source_path("samples/dct_powertrain.json"));
  const auto lin = sift::sim::assemble(sift::sim::dual_clutch::gear_network(p, 3));
  const double f60[] = {60.0};
  const auto h = sift::sim::frf(lin, "J1", {"J2", "J1"}, f60);
  const auto& row = c.rows[5];
  ASSERT_DOUBLE_EQ(row[0], 60.0);
  EXPECT_NEAR(row[3], h[0].real(), 1e-12 * std::abs(h[0]));
  EXPECT_NEAR(row[4], h[0].imag(), 1e-12 * std::abs(h[0]));
  EXPECT_NEAR(row[1], std::abs(h[0]), 1e-12 * std::abs(h[0]));
  EXPECT_NEAR(row[2], std::arg(h[0]) * 180.0 / 3.14159265358979323846, 1e-9);
}

TEST(SiftCampbell, CrossingsAreWhereTheOrderLineMeetsEachMode) {
  const auto r = run_sift({"campbell", "--gear", "3", "--orders", "2", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  const auto lin = sift::sim::assemble(sift::sim::dual_clutch::gear_network({}, 3));
  const auto modes = sift::sim::modes(lin);
  // Order 2 over 1500-4500 rpm spans 50-150 Hz: only mode 4 (77.85 Hz) is crossed.
  ASSERT_EQ(j["crossings"].size(), 1U) << j.dump();
  const json& x = j["crossings"][0];
  EXPECT_EQ(x["mode"], 4);
  EXPECT_EQ(x["point"], 1);
  EXPECT_NEAR(x["rpm"].get<double>(), 30.0 * modes[3].frequency, 1e-6);
  EXPECT_NEAR(x["frequency_hz"].get<double>(), modes[3].frequency, 1e-8);
}

TEST(SiftCampbell, WritesTheLines) {
  sift::test::TempDir d;
  const auto r = run_sift({"campbell", "--points", "11", "-o", d / "c.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv c = read_csv(d / "c.csv");
  ASSERT_EQ(c.rows.size(), 11U);
  EXPECT_EQ(c.names[0], "rpm");
  EXPECT_EQ(c.names[1], "order_2_hz");
  EXPECT_EQ(c.names[2], "order_4_hz");
  EXPECT_EQ(c.names.size(), 3U + 6U * 5U);  // five oscillating modes in each of six gears
  EXPECT_DOUBLE_EQ(c.rows[10][1], 150.0);
  EXPECT_THAT(r.out, HasSubstr("crossings"));
}

TEST(SiftSensitivity, MatchesTheLibrary) {
  sift::test::TempDir d;
  const auto r = run_sift({"sensitivity", "--gear", "3", "-o", d / "s.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv c = read_csv(d / "s.csv");
  ASSERT_EQ(c.rows.size(), 6U);
  const sift::sim::dual_clutch::Parameters p;
  const auto net = sift::sim::dual_clutch::gear_network(p, 3);
  const auto lin = sift::sim::assemble(net);
  const auto modes = sift::sim::modes(lin);
  const auto s =
      sift::sim::inertia_sensitivities(net, lin, modes, sift::sim::InertiaVariant::consistent);
  const std::size_t col = c.column("im_dlambda_dJ3B");
  EXPECT_NEAR(c.rows[4][col], s(4, 3).imag(), 1e-9 * std::abs(s(4, 3)));
}

TEST(SiftSimulate, IntegratorIsChosenAndRecorded) {
  // A steady run without clutches: auto takes the explicit Runge-Kutta method; --integrator
  // names one; the manifest says which ran. The two agree to 1e-5 of the twist's scale: each
  // is that close to a tight reference at the default rtol 1e-8 (IntegratorChoiceTest).
  sift::test::TempDir d;
  std::vector<Csv> traces;
  for (const char* integrator : {"auto", "bdf", "erk"}) {
    const std::string out = d / (std::string(integrator) + ".csv");
    const auto r = run_sift({"simulate", "steady", "--gear", "3", "--rpm", "1800", "--duration",
                             "0.5", "--fs", "2000", "--integrator", integrator, "-o", out});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json m = json::parse(sift::test::slurp(out + ".manifest.json"));
    EXPECT_EQ(m["solver"]["integrator"], std::string(integrator) == "bdf" ? "bdf" : "erk");
    EXPECT_EQ(m["solver"]["jac_evals"].get<long>() > 0, std::string(integrator) == "bdf");
    traces.push_back(read_csv(out));
  }
  const std::size_t col = traces[1].column("theta_J2-theta_J1");
  double scale = 0.0;
  for (const auto& row : traces[1].rows) scale = std::max(scale, std::abs(row[col]));
  ASSERT_GT(scale, 1e-3);
  for (std::size_t k = 0; k < traces[1].rows.size(); ++k) {
    ASSERT_NEAR(traces[2].rows[k][col], traces[1].rows[k][col], 1e-5 * scale) << k;
  }
}

TEST(SiftBenchSim, ReportsTheRealTimeFactor) {
  const auto r = run_sift({"bench", "sim", "--duration", "0.2", "--json", "-", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_GT(j["realtime_factor"].get<double>(), 0.0);
  EXPECT_GT(j["rhs_per_sim_s"].get<double>(), 0.0);
  EXPECT_EQ(j["rows"], 2001);
  // auto (the explicit method on this sweep) and BDF, timed in the same run.
  EXPECT_EQ(j["integrator"], "erk");
  EXPECT_EQ(j["bdf"]["integrator"], "bdf");
  EXPECT_GT(j["bdf"]["jac_per_sim_s"].get<double>(), 0.0);
  EXPECT_GT(j["speedup_over_bdf"].get<double>(), 0.0);
  const auto one = run_sift(
      {"bench", "sim", "--duration", "0.1", "--integrator", "bdf", "--json", "-", "--quiet"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const json k = json::parse(one.out);
  EXPECT_EQ(k["integrator"], "bdf");
  EXPECT_FALSE(k.contains("bdf"));
}

TEST(PowertrainConfig, SampleEqualsTheBuiltInDefaultsAndRoundTrips) {
  const auto p = sift::cli::read_powertrain_config(source_path("samples/dct_powertrain.json"));
  const json j = sift::cli::powertrain_to_json(p);
  EXPECT_EQ(j, sift::cli::powertrain_to_json(sift::sim::dual_clutch::Parameters{}));
  const auto q = sift::cli::parse_powertrain_config(j.dump(), "round-trip");
  EXPECT_EQ(sift::cli::powertrain_to_json(q), j);
  EXPECT_EQ(q.gears.size(), 6U);
  EXPECT_DOUBLE_EQ(q.gear(5).i2, 3.04);
}

TEST(PowertrainConfig, PartialFileKeepsDefaults) {
  const auto p = sift::cli::parse_powertrain_config(
      R"({"_comment": "x", "inertias": {"J1": 0.5}, "absorber": {"node": "J2",
         "tuning": {"scheme": "follow", "order": 4}}})",
      "partial");
  EXPECT_EQ(p.J1, 0.5);
  EXPECT_EQ(p.J2, 0.40);
  EXPECT_EQ(p.absorber.node, "J2");
  EXPECT_EQ(p.absorber.tuning.scheme, sift::sim::TuningScheme::follow);
  EXPECT_EQ(p.absorber.tuning.order, 4.0);
  EXPECT_THAT(
      [] {
        (void)sift::cli::parse_powertrain_config(R"({"engine": {"harmonics": [{"order": 2}]}})",
                                                 "h");
      },
      testing::ThrowsMessage<sift::cli::InputError>(HasSubstr("h: engine.harmonics[0]")));
}

}  // namespace
