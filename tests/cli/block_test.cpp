// SPDX-License-Identifier: GPL-2.0-or-later
// End to end: block-wise `sift marginal`, `sift dominant` and `sift hht` (--block) against the
// whole-signal path, on a recording read piece by piece from WAV and NPY files.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "csv.hpp"
#include "run_sift.hpp"
#include "sift/io/npy.hpp"
#include "signals.hpp"

namespace {

using sift::test::Csv;
using sift::test::read_csv;
using sift::test::run_sift;
using sift::test::TempDir;
using testing::HasSubstr;

constexpr double kFs = 20000.0;
constexpr std::size_t kN = std::size_t{1} << 16;

void write_wav(const std::string& path, const std::vector<double>& x) {
  SF_INFO info{};
  info.samplerate = static_cast<int>(kFs);
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_DOUBLE;
  SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
  ASSERT_NE(f, nullptr) << sf_strerror(nullptr);
  ASSERT_EQ(sf_writef_double(f, x.data(), static_cast<sf_count_t>(x.size())),
            static_cast<sf_count_t>(x.size()));
  sf_close(f);
}

// A C-order (n, 2) NPY of (other, x) with a side file naming the columns and the rate: the
// reader picks column x out of each row.
void write_npy(const std::string& path, const std::vector<double>& x) {
  std::string bytes = sift::io::npy_header(x.size(), 2, false);
  for (double v : x) {
    const double other = -v;
    bytes.append(reinterpret_cast<const char*>(&other), sizeof other);
    bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  std::ofstream(path, std::ios::binary) << bytes;
  std::ofstream(path + ".json") << R"({"columns": ["other", "x"], "sample_rate": 20000})";
}

// 16384 samples kept per block, 4096 on each side (12 IMFs), fixed siftings (a local stop
// rule: docs/conventions-hht.md#block-wise-spectrum).
const std::vector<std::string> kBlocks = {"--block", "0.8192", "--block-overlap",
                                          "0.2048",  "--stop", "fixed:10"};

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

std::vector<double> column(const Csv& c, std::size_t k) {
  std::vector<double> v;
  for (const auto& r : c.rows) v.push_back(r[k]);
  return v;
}

// `sift COMMAND x.wav` of the recording whole (--block off) into whole.csv and in blocks
// (kBlocks) into parts.csv, in d; both must succeed.
void run_whole_and_blocks(const TempDir& d, const std::string& command) {
  write_wav(d / "x.wav", sift::test::recording(kN, kFs));
  const auto whole = run_sift(
      {command, d / "x.wav", "--block", "off", "--stop", "fixed:10", "-o", d / "whole.csv"});
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const auto parts = run_sift(with({command, d / "x.wav", "-o", d / "parts.csv"}, kBlocks));
  ASSERT_EQ(parts.exit_code, 0) << parts.err;
}

TEST(SiftBlock, MarginalAgreesWithTheWholeSignalWithinOnePercent) {
  TempDir d;
  ASSERT_NO_FATAL_FAILURE(run_whole_and_blocks(d, "marginal"));
  const auto w = column(read_csv(d / "whole.csv"), 1), b = column(read_csv(d / "parts.csv"), 1);
  ASSERT_EQ(w.size(), 256u);
  ASSERT_EQ(b.size(), w.size());
  double diff = 0.0, norm = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    diff += std::abs(b[i] - w[i]);
    norm += w[i];
  }
  EXPECT_LT(diff / norm, 0.01);  // relative L1
}

TEST(SiftBlock, DominantTrackAgreesWithTheWholeSignalWithinOnePercent) {
  TempDir d;
  ASSERT_NO_FATAL_FAILURE(run_whole_and_blocks(d, "dominant"));
  const Csv w = read_csv(d / "whole.csv"), b = read_csv(d / "parts.csv");
  ASSERT_EQ(b.rows.size(), w.rows.size());
  std::vector<double> dev;
  for (std::size_t j = 0; j < w.rows.size(); ++j) {
    EXPECT_DOUBLE_EQ(b.rows[j][0], w.rows[j][0]);  // the same steps
    if (std::isfinite(w.rows[j][1]) && std::isfinite(b.rows[j][1])) {
      dev.push_back(std::abs(b.rows[j][1] - w.rows[j][1]) / w.rows[j][1]);
    }
  }
  ASSERT_GT(dev.size(), w.rows.size() * 9 / 10);
  std::nth_element(dev.begin(), dev.begin() + static_cast<std::ptrdiff_t>(dev.size() / 2),
                   dev.end());
  EXPECT_LT(dev[dev.size() / 2], 0.01);  // median relative deviation
}

TEST(SiftBlock, NpyColumnReadInPiecesGivesTheWavResult) {
  TempDir d;
  const auto x = sift::test::recording(kN, kFs);
  write_wav(d / "x.wav", x);
  write_npy(d / "x.npy", x);
  const auto a = run_sift(with({"hht", d / "x.wav", "-o", d / "a.csv"}, kBlocks));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_THAT(a.err, HasSubstr("hht: 12 IMFs per block"));
  const auto b = run_sift(with({"hht", d / "x.npy", "--channel", "x", "-o", d / "b.csv"}, kBlocks));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const Csv ca = read_csv(d / "a.csv"), cb = read_csv(d / "b.csv");
  EXPECT_EQ(ca.header, cb.header);
  EXPECT_EQ(ca.rows, cb.rows);
  EXPECT_EQ(ca.rows.size(), (kN + 32) / 33);  // the whole signal's steps (--decimate 33)
}

TEST(SiftBlock, AutoLeavesShortSignalsWhole) {
  TempDir d;
  write_wav(d / "x.wav", sift::test::recording(kN, kFs));
  const auto a = run_sift({"marginal", d / "x.wav", "--stop", "fixed:10"});
  const auto b = run_sift({"marginal", d / "x.wav", "--stop", "fixed:10", "--block", "off"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(a.out, b.out);
}

TEST(SiftBlock, RefusesWhatBlocksCannotDo) {
  TempDir d;
  write_wav(d / "x.wav", sift::test::recording(kN, kFs));
  const auto masks = run_sift({"marginal", d / "x.wav", "--block", "1", "--mask", "zc"});
  EXPECT_EQ(masks.exit_code, 2);
  EXPECT_THAT(masks.err, HasSubstr("--mask zc (each block would choose its own masks) is not done "
                                   "block-wise; give --block off"));
  const auto orders = run_sift(
      {"marginal", d / "x.wav", "--block", "1", "--mask", "orders:2", "--rpm-column", "1"});
  EXPECT_EQ(orders.exit_code, 2);
  EXPECT_THAT(orders.err, HasSubstr("order masks follow the run) is not done block-wise"));
  const auto imfs = run_sift({"marginal", d / "x.wav", "--block", "1", "--max-imfs", "15"});
  EXPECT_EQ(imfs.exit_code, 2);
  EXPECT_THAT(imfs.err, HasSubstr("--max-imfs 15: a block overlap of 16384 samples holds 14 IMFs"));
  const auto word = run_sift({"marginal", d / "x.wav", "--block", "soon"});
  EXPECT_EQ(word.exit_code, 2);
  EXPECT_THAT(word.err, HasSubstr("--block 'soon': write auto, off or the seconds"));
}

}  // namespace
