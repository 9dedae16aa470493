// SPDX-License-Identifier: GPL-2.0-or-later
// Order-tracked masks through the whole program, on the simulator's own responses.
// - The powertrain in one gear is a linear system: its response to orders 2 and 4 together is
//   the sum of its responses to each alone (checked first, to 1e-3 of the peak). So the
//   response to one order is known exactly: (that order alone) - (no harmonics). With order
//   masks, the two IMFs of the combined response must correlate >= 0.95 with the two; plain
//   EMD mixes them (its best IMF correlates < 0.6 with order 4, asserted).
// - The demo's 2 -> 3 shift at 954.93 rpm: the two largest marginal peaks of the order-masked
//   HHT lie within 1 % of orders 2 and 4 (31.83 and 63.66 Hz).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "csv.hpp"
#include "emd_signals.hpp"
#include "npy.hpp"
#include "run_sift.hpp"

namespace {

using sift::test::read_npy;
using sift::test::run_sift;
using sift::test::source_path;
using sift::test::TempDir;
using testing::HasSubstr;

// Correlation over the middle 90 % (the ends carry the boundary's transients).
double corr(const std::vector<double>& a, const std::vector<double>& b) {
  return sift::test::correlation(a, b, a.size() / 20, a.size() - a.size() / 20);
}

std::vector<double> col(const sift::test::NpyArray& a, std::size_t c) {
  std::vector<double> v(a.rows);
  for (std::size_t r = 0; r < a.rows; ++r) v[r] = a.at(r, c);
  return v;
}

// The sample configuration with the given engine harmonics, simulated as a 2nd-gear sweep;
// returns the NPY path (columns time_s, accel_J2-accel_J1, rpm).
std::string sweep(const TempDir& dir, const std::string& name, const nlohmann::json& harmonics) {
  std::ifstream in(source_path("samples/dct_powertrain.json"));
  nlohmann::json c = nlohmann::json::parse(in);
  c["engine"]["harmonics"] = harmonics;
  const std::string cfg = dir / (name + ".json");
  std::ofstream(cfg) << c.dump();
  const std::string out = dir / (name + ".npy");
  const auto r =
      run_sift({"simulate", "sweep", "--config", cfg, "--gear", "2", "--duration", "5", "--fs",
                "2000", "--channels", "time_s,accel_J2-accel_J1,rpm", "-o", out, "--quiet"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return out;
}

TEST(OrderMasks, SeparateTheOrdersOfALinearSweep) {
  TempDir dir;
  const nlohmann::json h2 = {{"order", 2}, {"amplitude", 1.8}};
  const nlohmann::json h4 = {{"order", 4}, {"amplitude", 0.7}};
  const auto none = col(read_npy(sweep(dir, "none", nlohmann::json::array())), 1);
  const auto o2 = col(read_npy(sweep(dir, "o2", nlohmann::json::array({h2}))), 1);
  const auto o4 = col(read_npy(sweep(dir, "o4", nlohmann::json::array({h4}))), 1);
  const std::string both_path = sweep(dir, "both", nlohmann::json::array({h2, h4}));
  const auto both = col(read_npy(both_path), 1);
  std::vector<double> r2(none.size()), r4(none.size());
  double peak = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < none.size(); ++i) {
    r2[i] = o2[i] - none[i];
    r4[i] = o4[i] - none[i];
    peak = std::max(peak, std::abs(both[i]));
    worst = std::max(worst, std::abs(both[i] - none[i] - r2[i] - r4[i]));
  }
  ASSERT_LT(worst, 1e-3 * peak) << "the sweep is not linear: superposition fails";

  const auto plain = run_sift(
      {"emd", both_path, "--channel", "accel_J2-accel_J1", "-o", dir / "plain.npy", "--quiet"});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  const auto p = read_npy(dir / "plain.npy");
  double best4 = -1.0;
  for (std::size_t c = 1; c + 1 < p.cols; ++c) best4 = std::max(best4, corr(col(p, c), r4));
  EXPECT_LT(best4, 0.6) << "plain EMD separates order 4 already";

  const auto m = run_sift({"emd", both_path, "--channel", "accel_J2-accel_J1", "--mask",
                           "orders:4,2", "--rpm-column", "rpm", "-o", dir / "m.npy", "--quiet"});
  ASSERT_EQ(m.exit_code, 0) << m.err;
  const auto d = read_npy(dir / "m.npy");
  ASSERT_EQ(d.cols, 4U);  // time, order 4, order 2, residue
  EXPECT_GE(corr(col(d, 1), r4), 0.95);
  EXPECT_GE(corr(col(d, 2), r2), 0.95);

  // Both domains, named (the default above is the angle domain: a turning shaft, --method emd).
  // Measured: time 0.9993 / 0.9999, angle 0.9999 / 1.0000 (orders 4 / 2); asserted with the
  // margin of the worse: time >= 0.998, angle >= 0.9995.
  for (const auto& [domain, floor] : {std::pair{"time", 0.998}, std::pair{"angle", 0.9995}}) {
    const std::string out = dir / (std::string(domain) + ".npy");
    const auto r =
        run_sift({"emd", both_path, "--channel", "accel_J2-accel_J1", "--mask", "orders:4,2",
                  "--rpm-column", "rpm", "--mask-domain", domain, "-o", out, "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto e = read_npy(out);
    EXPECT_GE(corr(col(e, 1), r4), floor) << domain;
    EXPECT_GE(corr(col(e, 2), r2), floor) << domain;
  }

  // The ensembles with order masks (time domain), 20 members: the masked IMF takes all the
  // added noise above its mask, so the noise must be small against the orders. Measured with
  // noise 0.02: EEMD 0.998 / 0.999, CEEMDAN 0.998 / 0.984 (ICEEMDAN at 0.01: 0.998 / 0.999);
  // with noise 0.05 EEMD gave 0.944 / 0.887 and 50 members 0.949 / 0.881. Asserted >= 0.95.
  for (const char* method : {"eemd", "ceemdan", "iceemdan"}) {
    const std::string out = dir / (std::string(method) + ".npy");
    const auto r = run_sift({"emd", both_path, "--channel", "accel_J2-accel_J1", "--mask",
                             "orders:4,2", "--rpm-column", "rpm", "--method", method, "--ensemble",
                             "20", "--noise", "0.02", "--seed", "1", "-o", out, "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto e = read_npy(out);
    ASSERT_EQ(e.cols, 4U) << method;
    EXPECT_GE(corr(col(e, 1), r4), 0.95) << method;
    EXPECT_GE(corr(col(e, 2), r2), 0.95) << method;
  }
  // The angle domain refuses the ensembles (their noise on the resampled grid lost the orders).
  const auto ens = run_sift({"emd", both_path, "--channel", "accel_J2-accel_J1", "--mask",
                             "orders:4,2", "--rpm-column", "rpm", "--method", "eemd",
                             "--mask-domain", "angle", "-o", dir / "x.npy", "--quiet"});
  EXPECT_EQ(ens.exit_code, 2);
  EXPECT_THAT(ens.err, HasSubstr("--method emd only"));
}

/// The demo's 2 -> 3 shift at 954.93 rpm (orders 2 and 4 at 31.83 and 63.66 Hz), 3 s at 2 kHz,
/// the relative acceleration and the engine speed.
constexpr double kDemoRpm = 954.93;
void simulate_demo_shift(const std::string& trace) {
  const auto s = run_sift({"simulate", "shift", "--from", "2", "--to", "3", "--rpm",
                           std::to_string(kDemoRpm), "--duration", "3", "--fs", "2000",
                           "--channels", "time_s,accel_J2-accel_J1,rpm", "-o", trace, "--quiet"});
  ASSERT_EQ(s.exit_code, 0) << s.err;
}

TEST(OrderMasks, TheShiftsMarginalPeaksAreTheOrders) {
  TempDir dir;
  const std::string trace = dir / "shift.csv";
  ASSERT_NO_FATAL_FAILURE(simulate_demo_shift(trace));
  const double rpm = kDemoRpm;
  const auto m = run_sift({"marginal", trace, "--channel", "accel_J2-accel_J1", "--mask",
                           "orders:4,2", "--rpm-column", "rpm", "--fmax", "150", "--bins", "600",
                           "-o", dir / "m.csv", "--quiet"});
  ASSERT_EQ(m.exit_code, 0) << m.err;
  const auto c = sift::test::read_csv(dir / "m.csv");
  // The two largest local maxima.
  std::vector<std::pair<double, double>> peaks;  // (value, freq)
  for (std::size_t i = 1; i + 1 < c.rows.size(); ++i) {
    const double v = c.rows[i][1];
    if (v > c.rows[i - 1][1] && v >= c.rows[i + 1][1]) peaks.emplace_back(v, c.rows[i][0]);
  }
  ASSERT_GE(peaks.size(), 2U);
  std::sort(peaks.rbegin(), peaks.rend());
  std::vector<double> f = {peaks[0].second, peaks[1].second};
  std::sort(f.begin(), f.end());
  EXPECT_NEAR(f[0], 2.0 * rpm / 60.0, 0.01 * 2.0 * rpm / 60.0);
  EXPECT_NEAR(f[1], 4.0 * rpm / 60.0, 0.01 * 4.0 * rpm / 60.0);
}

TEST(OrderMasks, TheShiftsTwoDominantTracksFollowTheOrders) {
  // The "K = 2 dominant tracks follow them": on the order-masked Hilbert spectrum of the
  // 2 -> 3 shift the two strongest ridges sit on orders 2 and 4 (31.83 and 63.66 Hz) at nearly
  // every step. Measured: medians 31.84 and 63.63 Hz, 98-99 % of the steps with a value.
  TempDir dir;
  const std::string trace = dir / "shift.csv";
  ASSERT_NO_FATAL_FAILURE(simulate_demo_shift(trace));
  const double rpm = kDemoRpm;
  const auto d = run_sift({"dominant", trace, "--channel", "accel_J2-accel_J1", "--mask",
                           "orders:4,2", "--rpm-column", "rpm", "--tracks", "2", "--fmax", "150",
                           "-o", dir / "t.csv", "--quiet"});
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const auto c = sift::test::read_csv(dir / "t.csv");
  ASSERT_EQ(c.header,
            (std::vector<std::string>{"time_s", "freq_hz_1", "energy_1", "freq_hz_2", "energy_2"}));
  std::vector<double> medians;
  for (const std::size_t col : {1U, 3U}) {
    std::vector<double> f;
    for (const auto& row : c.rows) {
      if (std::isfinite(row[col])) f.push_back(row[col]);
    }
    // Steps without a ridge are the first and last few of the decomposition's ends.
    EXPECT_GE(static_cast<double>(f.size()), 0.9 * static_cast<double>(c.rows.size())) << col;
    ASSERT_FALSE(f.empty());
    std::nth_element(f.begin(), f.begin() + static_cast<std::ptrdiff_t>(f.size() / 2), f.end());
    medians.push_back(f[f.size() / 2]);
  }
  std::sort(medians.begin(), medians.end());
  EXPECT_NEAR(medians[0], 2.0 * rpm / 60.0, 0.01 * 2.0 * rpm / 60.0);
  EXPECT_NEAR(medians[1], 4.0 * rpm / 60.0, 0.01 * 4.0 * rpm / 60.0);
}

TEST(OrderMasks, ClearErrors) {
  TempDir dir;
  const std::string trace = dir / "s.csv";
  ASSERT_EQ(run_sift({"simulate", "steady", "--rpm", "3000", "--duration", "0.5", "--fs", "1000",
                      "--channels", "time_s,accel_J2,rpm", "-o", trace, "--quiet"})
                .exit_code,
            0);
  const auto no_rpm =
      run_sift({"emd", trace, "--channel", "accel_J2", "--mask", "orders:2", "-o", dir / "o.npy"});
  EXPECT_EQ(no_rpm.exit_code, 2);
  EXPECT_THAT(no_rpm.err, HasSubstr("--rpm-column"));
  // Order 12 at 3000 rpm is 600 Hz, above Nyquist at 1 kHz.
  const auto high = run_sift({"emd", trace, "--channel", "accel_J2", "--mask", "orders:12",
                              "--rpm-column", "rpm", "-o", dir / "o.npy"});
  EXPECT_EQ(high.exit_code, 2);
  EXPECT_THAT(high.err, HasSubstr("Nyquist"));
  const auto bad = run_sift({"emd", trace, "--channel", "accel_J2", "--mask", "orders:2,x",
                             "--rpm-column", "rpm", "-o", dir / "o.npy"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("orders:"));
  const auto col = run_sift({"emd", trace, "--channel", "accel_J2", "--mask", "orders:2",
                             "--rpm-column", "speed", "-o", dir / "o.npy"});
  EXPECT_EQ(col.exit_code, 2);
  EXPECT_FALSE(std::ifstream(dir / "o.npy").good());
  // A shaft that stops: the angle domain is refused by name, the default (auto) falls back to
  // the time domain and gives finite IMFs.
  const std::string stop = dir / "stop.csv";
  {
    std::ofstream f(stop);
    f << "time_s,x,rpm\n";
    double phi = 0.0;
    for (int i = 0; i < 2000; ++i) {
      const double t = i / 1000.0, rpm = t < 1.0 ? 1800.0 * (1.0 - t) : 0.0;
      phi += 2.0 * 3.141592653589793 * rpm / 60.0 / 1000.0;
      f << t << ',' << std::cos(2.0 * phi) + 0.3 * std::cos(4.0 * phi) << ',' << rpm << '\n';
    }
  }
  const auto angle =
      run_sift({"emd", stop, "--channel", "x", "--mask", "orders:4,2", "--rpm-column", "rpm",
                "--mask-domain", "angle", "-o", dir / "a.npy"});
  EXPECT_EQ(angle.exit_code, 2);
  EXPECT_THAT(angle.err, HasSubstr("turning shaft"));
  const auto fallback = run_sift({"emd", stop, "--channel", "x", "--mask", "orders:4,2",
                                  "--rpm-column", "rpm", "-o", dir / "a.npy", "--quiet"});
  ASSERT_EQ(fallback.exit_code, 0) << fallback.err;
  const auto a = read_npy(dir / "a.npy");
  for (std::size_t r = 0; r < a.rows; ++r) {
    for (std::size_t c = 0; c < a.cols; ++c) ASSERT_TRUE(std::isfinite(a.at(r, c)));
  }
}

}  // namespace
