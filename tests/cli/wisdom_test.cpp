// SPDX-License-Identifier: GPL-2.0-or-later
// The FFTW wisdom cache between runs (cli/app/wisdom_cache.hpp): a run that plans writes it, the
// next run reads it and gives the same bytes, a damaged cache is ignored and replaced, "off"
// writes nothing, and a run that plans nothing or fails leaves it alone.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "run_sift.hpp"
#include "signals.hpp"

namespace {

using sift::test::run_sift;
using sift::test::slurp;
using sift::test::TempDir;

/// Sets SIFT_FFTW_WISDOM for the runs of one test.
class WisdomEnv {
 public:
  explicit WisdomEnv(const std::string& value) { setenv("SIFT_FFTW_WISDOM", value.c_str(), 1); }
  WisdomEnv(const WisdomEnv&) = delete;
  WisdomEnv& operator=(const WisdomEnv&) = delete;
  ~WisdomEnv() { unsetenv("SIFT_FFTW_WISDOM"); }
};

/// A 50 Hz tone of 12345 samples (a length no other test plans) as a one-column CSV.
std::string write_tone(const TempDir& d) {
  const std::string path = d / "x.csv";
  std::ofstream out(path);
  out << "x\n";
  out.precision(17);
  for (const double v : sift::test::tone(12345, 1000.0, 50.0)) out << v << "\n";
  return path;
}

TEST(WisdomCache, ARunThatPlansWritesItAndTheNextReadsItForTheSameBytes) {
  TempDir d;
  const std::string in = write_tone(d);
  const std::string cache = (d.path() / "cache" / "wisdom").string();
  const WisdomEnv env(cache);
  auto r = run_sift({"stft", in, "--fs", "1000", "-o", d / "a.npy"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(std::filesystem::exists(cache)) << "the folder is made as needed";
  const std::string wisdom = slurp(cache);
  EXPECT_EQ(wisdom.rfind("(fftw-3.3", 0), 0U) << wisdom.substr(0, 80);
  const auto stamp = std::filesystem::last_write_time(cache);

  r = run_sift({"stft", in, "--fs", "1000", "-o", d / "b.npy"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(slurp(d / "a.npy"), slurp(d / "b.npy"));
  EXPECT_EQ(slurp(cache), wisdom) << "nothing new was learnt";
  EXPECT_EQ(std::filesystem::last_write_time(cache), stamp) << "so the cache is not rewritten";

  // A run planning other lengths adds to it.
  r = run_sift({"hht", in, "--fs", "1000", "-o", d / "h.npy"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(slurp(cache).size(), wisdom.size());
}

TEST(WisdomCache, ADamagedCacheIsIgnoredAndReplaced) {
  TempDir d;
  const std::string in = write_tone(d);
  {
    const WisdomEnv off("off");
    ASSERT_EQ(run_sift({"stft", in, "--fs", "1000", "-o", d / "ref.npy"}).exit_code, 0);
  }
  const std::string cache = d / "wisdom";
  { std::ofstream(cache) << "(fftw-3.3.10 fftw_wisdom #x3c273034 #x1 garbage"; }
  const WisdomEnv env(cache);
  const auto r = run_sift({"stft", in, "--fs", "1000", "-o", d / "z.npy"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("wisdom"), std::string::npos) << "a cache is not worth a message: " << r.err;
  EXPECT_EQ(slurp(d / "z.npy"), slurp(d / "ref.npy"));
  EXPECT_EQ(slurp(cache).find("garbage"), std::string::npos) << "replaced by real wisdom";
}

TEST(WisdomCache, AFifoOrAFolderAsTheCacheIsNeitherReadNorWritten) {
  TempDir d;
  const std::string in = write_tone(d);
  const std::string fifo = d / "fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& cache : {fifo, d.path().string()}) {
    const WisdomEnv env(cache);
    // Opening the FIFO would block until a writer came: the run would never end.
    const auto r = run_sift({"stft", in, "--fs", "1000", "-o", d / "z.npy"});
    EXPECT_EQ(r.exit_code, 0) << cache << ": " << r.err;
  }
  EXPECT_TRUE(std::filesystem::is_fifo(fifo));
}

TEST(WisdomCache, OffWritesNothingAndRunsThatDoNotPlanOrFailLeaveItAlone) {
  TempDir d;
  const std::string in = write_tone(d);
  {
    const WisdomEnv off("off");
    ASSERT_EQ(run_sift({"stft", in, "--fs", "1000", "-o", d / "z.npy"}).exit_code, 0);
  }
  const std::string cache = d / "wisdom";
  const WisdomEnv env(cache);
  EXPECT_EQ(run_sift({"--version"}).exit_code, 0);
  EXPECT_EQ(run_sift({"info", in, "--fs", "1000"}).exit_code, 0);
  EXPECT_NE(run_sift({"stft", d / "missing.npy", "--fs", "1000", "-o", d / "y.npy"}).exit_code, 0);
  EXPECT_FALSE(std::filesystem::exists(cache));
  for (const auto& e : std::filesystem::directory_iterator(d.path())) {
    EXPECT_EQ(e.path().filename().string().find("wisdom"), std::string::npos) << e.path();
  }
}

}  // namespace
