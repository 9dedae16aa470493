// SPDX-License-Identifier: GPL-2.0-or-later
// Hostile option values (issue #15): every one is refused before any work starts, with one line
// "sift: ..." that names the option, echoes the value and says what to give instead, and exit
// code 2. Sizes that depend on several values are estimated against the --max-memory limit.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/args.hpp"
#include "run_sift.hpp"

namespace {

using sift::test::run_sift;
using sift::test::RunResult;
using sift::test::TempDir;
using testing::HasSubstr;
using testing::Not;
using testing::StartsWith;

/// A tone of n samples as a one-column CSV (read with --fs).
std::string write_tone(const TempDir& d, const std::string& name, std::size_t n) {
  std::ofstream out(d / name);
  out << "x\n";
  for (std::size_t i = 0; i < n; ++i) out << std::sin(0.3 * static_cast<double>(i)) << "\n";
  return d / name;
}

/// A float64 NPY of shape (0,): a file with no samples.
std::string write_empty_npy(const TempDir& d, const std::string& name) {
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (0,), }";
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::ofstream out(d / name, std::ios::binary);
  out.write("\x93NUMPY\x01\x00", 8);
  const auto len = static_cast<unsigned>(header.size());
  out.put(static_cast<char>(len & 0xff));
  out.put(static_cast<char>(len >> 8));
  out << header;
  return d / name;
}

/// The run failed as a usage error with one line on stderr, the `sift: ` prefix and `what`.
void expect_usage_error(const RunResult& r, const std::string& what) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, StartsWith("sift: "));
  EXPECT_THAT(r.err, HasSubstr(what));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_LT(r.err.size(), 400U) << r.err;  // no 309-digit bounds
}

// ---- --max-memory ------------------------------------------------------------------------

TEST(MaxMemory, ParsesSizesWithBinaryUnits) {
  using sift::cli::parse_byte_size;
  EXPECT_EQ(parse_byte_size("4096"), 4096U);
  EXPECT_EQ(parse_byte_size("512M"), 512ULL << 20);
  EXPECT_EQ(parse_byte_size("4G"), 4ULL << 30);
  EXPECT_EQ(parse_byte_size("8GiB"), 8ULL << 30);
  EXPECT_EQ(parse_byte_size("8gb"), 8ULL << 30);
  EXPECT_EQ(parse_byte_size("1.5k"), 1536U);
  EXPECT_EQ(parse_byte_size("2Ti"), 2ULL << 40);
  for (const char* bad : {"", "G", "-1G", "4X", "4 G", "0", "0.1", "1e9", "nan", "9000000T"}) {
    EXPECT_THROW((void)parse_byte_size(bad), std::invalid_argument) << bad;
  }
}

TEST(MaxMemory, AppliesBeforeTheCommandWhereverItIsGiven) {
  TempDir d;
  const auto in = write_tone(d, "x.csv", 4096);
  // 4097 frames x 513 bins: about 120 MB, refused under 1 MiB, before or after the command.
  const std::vector<std::string> stft = {"stft",  in,  "--fs", "1000",
                                         "--hop", "1", "-o",   d / "z.npy"};
  std::vector<std::string> before = {"--max-memory", "1M"};
  before.insert(before.end(), stft.begin(), stft.end());
  std::vector<std::string> after = stft;
  after.insert(after.end(), {"--max-memory", "1M"});
  for (const auto& args : {before, after}) {
    const auto r = run_sift(args);
    expect_usage_error(r, "--frame 1024 --hop 1 --nfft 1024 on 4096 samples");
    EXPECT_THAT(r.err, HasSubstr("more than the 1.0 MB memory limit (--max-memory)"));
    EXPECT_FALSE(std::filesystem::exists(d / "z.npy"));
  }
  const auto ok =
      run_sift({"--max-memory", "8GiB", "stft", in, "--fs", "1000", "-q", "-o", d / "z.npy"});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

TEST(MaxMemory, BadSizesAreUsageErrorsAndHelpDocumentsIt) {
  expect_usage_error(run_sift({"--max-memory", "4X", "info", "x"}), "--max-memory: '4X'");
  expect_usage_error(run_sift({"--max-memory", "-1G", "info", "x"}), "is not a size");
  const auto help = run_sift({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.out, HasSubstr("--max-memory"));
  EXPECT_THAT(help.out, HasSubstr("512M, 4G, 8GiB"));
}

// ---- sizes that exhaust memory or time ---------------------------------------------------

TEST(OptionBounds, MemoryEstimatesRefuseBeforeAllocating) {
  TempDir d;
  const auto in = write_tone(d, "x.csv", 2000);
  // --frame 10^8 once planned 3.3 GB of FFT buffers and died in fftw_malloc (exit 1).
  expect_usage_error(
      run_sift({"stft", in, "--fs", "1000", "--frame", "100000000", "-o", d / "z.npy"}),
      "--frame 100000000");
  expect_usage_error(run_sift({"hht", in, "--fs", "1000", "--bins", "100000", "--decimate", "1",
                               "-o", d / "h.csv"}),
                     "the Hilbert spectrum (--bins 100000, --decimate 1");
  expect_usage_error(run_sift({"emd", in, "--fs", "1000", "--method", "ceemdan", "--ensemble",
                               "1e5", "--max-memory", "100M", "-o", d / "i.csv"}),
                     "--method ceemdan --ensemble 100000");
  expect_usage_error(run_sift({"stft", in, "--fs", "1000", "--svg", d / "big.svg", "--width",
                               "8192", "--height", "8192", "--max-memory", "1G"}),
                     "a 8192 x 8192 SVG picture needs about 2.7 GB");
  expect_usage_error(
      run_sift({"simulate", "sweep", "--duration", "1e5", "--fs", "1e6", "-o", d / "s.npy"}),
      "--duration 100000 s at --fs 1e+06 Hz");
  expect_usage_error(run_sift({"hht", in, "--fs", "1000", "--rpm-column", "x", "--rpm-bins",
                               "1048576", "--order-bins", "1048576", "-o", d / "h.csv"}),
                     "the engine-order map (--rpm-bins 1048576 x --order-bins 1048576)");
  for (const char* f : {"z.npy", "h.csv", "i.csv", "big.svg", "s.npy"}) {
    EXPECT_FALSE(std::filesystem::exists(d / f)) << f;
  }
}

TEST(OptionBounds, FixedBoundsNameTheOptionAndTheRange) {
  TempDir d;
  const auto in = write_tone(d, "x.csv", 2000);
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"campbell", "--points", "4e9"},
       "sift: campbell: --points: 4000000000 is out of range; give a whole number in [2, 100000]"},
      {{"emd", in, "--fs", "1000", "--stop", "fixed:100000000", "-o", d / "i.csv"},
       "100000000 siftings is more than the 10000 an IMF may take"},
      {{"emd", in, "--fs", "1000", "--max-siftings", "20000", "-o", d / "i.csv"},
       "--max-siftings: 20000 is out of range; give a whole number in [1, 10000]"},
      {{"emd", in, "--fs", "1000", "--method", "eemd", "--ensemble", "1e9", "-o", d / "i.csv"},
       "--ensemble: 1000000000 is out of range; give a whole number in [1, 100000]"},
      {{"emd", in, "--fs", "1000", "--max-imfs", "1000000", "-o", d / "i.csv"}, "--max-imfs"},
      {{"emd", in, "--fs", "1000", "--threads", "100000", "-o", d / "i.csv"}, "--threads"},
      {{"emd", in, "--fs", "1000", "--noise", "1e300", "-o", d / "i.csv"},
       "--noise: 1e300 is out of range; give a number in [0, 100]"},
      {{"hht", in, "--fs", "1000", "--smooth-time", "1e9", "-o", d / "h.csv"}, "--smooth-time"},
      {{"hht", in, "--fs", "1000", "--bins", "0", "-o", d / "h.csv"}, "--bins"},
      {{"frf", "--points", "1e8", "-o", d / "f.csv"}, "--points"},
      {{"stft", in, "--fs", "1000", "--frame", "1e10", "-o", d / "z.csv"}, "--frame"},
      {{"stft", in, "--fs", "1000", "--beta", "1000", "-o", d / "z.csv"}, "--beta"},
      {{"stft", in, "--fs", "nan", "-o", d / "z.csv"}, "--fs: 'nan' is not a finite number"},
      {{"stft", in, "--fs", "-3", "-o", d / "z.csv"}, "--fs: -3 is out of range"},
      {{"dominant", in, "--fs", "1000", "--tracks", "1001", "-o", d / "t.csv"}, "--tracks"},
      {{"marginal", in, "--fs", "1000", "--peaks", "0"}, "--peaks"},
      {{"plot", in, "--png", d / "p.png", "--width", "20000"},
       "--width: 20000 is out of range; give a whole number in [64, 8192]"},
      {{"simulate", "shift", "--from", "-2", "-o", d / "s.csv"}, "--from"},
      {{"simulate", "steady", "--rtol", "2", "-o", d / "s.csv"}, "--rtol"},
      {{"bench", "sim", "--duration", "1e9"}, "--duration"},
      {{"bench", "stft", "--hop-divisor", "0"}, "--hop-divisor"},
      {{"bench", "emd", "--sizes", "100,1e12"}, "--sizes"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args.front() + " " + c.message);
    expect_usage_error(run_sift(c.args), c.message);
  }
}

// ---- unsigned options refuse negatives -------------------------------------------------------

TEST(OptionBounds, UnsignedOptionsRefuseNegatives) {
  TempDir d;
  const auto in = write_tone(d, "x.csv", 2000);
  const auto seed = run_sift({"emd", in, "--fs", "1000", "--seed", "-1", "-o", d / "i.csv"});
  expect_usage_error(seed, "--seed");
  EXPECT_EQ(seed.err, "sift: emd: --seed: -1 is negative; give a whole number >= 0\n");
  expect_usage_error(run_sift({"hht", in, "--fs", "1000", "--decimate", "-1", "-o", d / "h.csv"}),
                     "sift: hht: --decimate: -1 is negative; give a whole number >= 0");
  expect_usage_error(run_sift({"frf", "--points", "-1", "-o", d / "f.csv"}),
                     "sift: frf: --points: -1 is negative; give a whole number >= 0");
  expect_usage_error(run_sift({"study", d / "s", "--threads", "-0"}), "--threads: -0 is negative");
  expect_usage_error(run_sift({"bench", "stft", "--frames", "256,-512"}),
                     "--frames: -512 is negative");
  // Whole numbers may be written with an exponent; octal and hexadecimal are not numbers here.
  expect_usage_error(run_sift({"emd", in, "--fs", "1000", "--seed", "1.5", "-o", d / "i.csv"}),
                     "--seed: 1.5 is not a whole number");
  expect_usage_error(run_sift({"emd", in, "--fs", "1000", "--seed", "0x10", "-o", d / "i.csv"}),
                     "--seed: '0x10' is not a number");
  const auto ok = run_sift(
      {"emd", in, "--fs", "1000", "--seed", "1e3", "--max-imfs", "010", "-q", "-o", d / "i.csv"});
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const std::string text = sift::test::slurp(d / "i.csv");
  EXPECT_THAT(text, HasSubstr("# seed = 1000\n"));  // the provenance records the number meant
  EXPECT_THAT(text, HasSubstr("# max-imfs = 10\n"));
}

// ---- parse errors: one line, with the command ----------------------------------------------

TEST(ParseErrors, AreOneLineNamingTheCommand) {
  struct Case {
    std::vector<std::string> args;
    std::string line;
  };
  const std::vector<Case> cases = {
      {{"frobnicate"}, "sift: frobnicate: unknown command; run 'sift --help' for the list"},
      {{}, "sift: give a command; run 'sift --help' for the list"},
      {{"stft", "x.wav", "--frame", "abc"}, "sift: stft: --frame: 'abc' is not a number"},
      {{"stft", "x.wav", "--frobnicate"},
       "sift: stft: --frobnicate: unknown option; run 'sift stft --help' for the options"},
      {{"stft"}, "sift: stft: IN is required; run 'sift stft --help'"},
      {{"stft", "x.wav", "--frame"},
       "sift: stft: --frame: give it a value; run 'sift stft --help'"},
      {{"simulate"},
       "sift: simulate: give one of its commands: sweep, shift, sequence, steady; run 'sift "
       "simulate --help'"},
      {{"simulate", "warp"},
       "sift: simulate: warp: unknown command; run 'sift simulate --help' for the list"},
      {{"bench", "stft", "--frames", "x"}, "sift: bench stft: --frames: 'x' is not a number"},
      {{"stft", "x.wav", "--padding", "mirror"},
       "sift: stft: --padding: 'mirror' is not one of zeros, reflect"},
      {{"hht", "x.wav", "--rpm-from-manifest", "--rpm-column", "rpm"}, "exclude each other"},
      {{"stft", "x.wav", "extra"}, "sift: stft: unexpected argument 'extra'"},
      {{"emd", "x.wav", "--noise", "-1"},
       "sift: emd: --noise: -1 is out of range; give a number in [0, 100]"},
      {{"stft", "x.wav", "--fmin", "-1"}, "sift: stft: --fmin: -1 is negative; give a number >= 0"},
      {{"modes", "--rpm", "0"},
       "sift: modes: --rpm: 0 is out of range; give a number in (0, "
       "100000]"},
      {{"stft", "x.wav", "--db=maybe"}, "sift: stft: --db:"},
      {{"frobnicate\x1b[2J"}, "sift: frobnicate\\x1b[2J: unknown command"},
      {{"stft", "x.wav", "-o", "a.csv", "-o", "b.csv"},
       "sift: stft: --output: given more than once; give it once"},
      {{"emd", "x.wav", "--threads", "1e30"},
       "sift: emd: --threads: 1e30 is out of range; give a whole number in [0, 1024]"},
      {{"emd", "x.wav", "--seed", "1e30"},
       "sift: emd: --seed: 1e30 is out of range; give a whole number >= 0, at most "
       "18446744073709551615"},
      {{"stft", "x.wav", "--fmax", "1e400"}, "sift: stft: --fmax: '1e400' is beyond the range"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.line);
    const auto r = run_sift(c.args);
    expect_usage_error(r, c.line);
    EXPECT_THAT(r.err, Not(HasSubstr("Run with --help")));
  }
}

// ---- --allow-nonfinite only where it works -------------------------------------------------

TEST(AllowNonfinite, IsOfferedOnlyByCommandsThatProcessNaN) {
  TempDir d;
  const std::string in = d / "nan.csv";
  {
    std::ofstream out(in);
    out << "x\n";
    for (int i = 0; i < 2048; ++i) {
      if (i == 700) {
        out << "nan\n";
      } else {
        out << std::sin(0.3 * i) << "\n";
      }
    }
  }
  for (const char* cmd : {"emd", "hht", "marginal", "compare"}) {
    SCOPED_TRACE(cmd);
    expect_usage_error(run_sift({cmd, in, "--fs", "1000", "--allow-nonfinite", "-o", d / "o.csv"}),
                       "--allow-nonfinite: unknown option");
  }
  expect_usage_error(
      run_sift({"dominant", in, "--fs", "1000", "--allow-nonfinite", "-o", d / "o.csv"}),
      "--allow-nonfinite: --method hht cannot decompose NaN/Inf samples");
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"stft", in, "--fs", "1000", "--allow-nonfinite", "-o",
                                 d / "s.csv"},
        {"psd", in, "--fs", "1000", "--allow-nonfinite", "-o", d / "p.csv"},
        {"peaks", in, "--fs", "1000", "--allow-nonfinite", "-o", d / "k.csv"},
        {"dominant", in, "--fs", "1000", "--method", "stft", "--allow-nonfinite", "-o",
         d / "t.csv"}}) {
    SCOPED_TRACE(args.front());
    const auto r = run_sift(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
}

// ---- pictures that cannot be written --------------------------------------------------------

TEST(PictureOutputs, AnUnwritablePathIsNamedWithTheReasonBeforeTheWork) {
  TempDir d;
  const auto in = write_tone(d, "x.csv", 2000);
  // /proc takes no new file (for root as for anyone): the error names the path and the OS's
  // reason instead of cairo's "cannot create the SVG surface".
  for (const char* flag : {"--svg", "--png"}) {
    SCOPED_TRACE(flag);
    const auto r = run_sift({"stft", in, "--fs", "1000", flag, "/proc/sift-test.picture"});
    expect_usage_error(r, "/proc/sift-test.picture");
    EXPECT_THAT(r.err, Not(HasSubstr("surface")));
    EXPECT_THAT(r.err, Not(HasSubstr("error while writing to output stream")));
  }
  const auto plot = run_sift({"plot", in, "--svg", "/proc/sift-test.svg"});
  expect_usage_error(plot, "/proc/sift-test.svg");
  EXPECT_THAT(plot.err, Not(HasSubstr("surface")));
}

TEST(PictureOutputs, PlotRefusesAFileWithoutSamples) {
  TempDir d;
  const auto in = write_empty_npy(d, "empty.npy");
  const auto r = run_sift({"plot", in, "--png", d / "e.png"});
  expect_usage_error(r, "empty.npy: has no samples to plot");
  EXPECT_FALSE(std::filesystem::exists(d / "e.png"));
}

// ---- the manifest must belong to the trace -------------------------------------------------

TEST(RpmFromManifest, RefusesAnotherTracesManifest) {
  TempDir d;
  for (const auto& [name, fs] : {std::pair{"a.csv", "1000"}, std::pair{"b.csv", "2000"}}) {
    const auto r =
        run_sift({"simulate", "steady", "--duration", "0.5", "--fs", fs, "-q", "-o", d / name});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  std::filesystem::copy_file(d / "b.csv.manifest.json", d / "a.csv.manifest.json",
                             std::filesystem::copy_options::overwrite_existing);
  const auto r = run_sift(
      {"hht", d / "a.csv", "--channel", "accel_J2", "--rpm-from-manifest", "-o", d / "h.csv"});
  expect_usage_error(r, "a.csv.manifest.json: describes");
  EXPECT_THAT(r.err, HasSubstr("b.csv"));
  EXPECT_THAT(r.err, HasSubstr("1001 samples at 2000 Hz"));
  EXPECT_THAT(r.err, HasSubstr("501 samples at 1000 Hz"));
}

// ---- bench --json - keeps stdout one JSON document ---------------------------------------

TEST(BenchJson, StdoutIsOnlyTheRecords) {
  const std::vector<std::vector<std::string>> benches = {
      {"bench", "stft", "--frames", "256", "--length", "4096", "--min-time", "0.001"},
      {"bench", "emd", "--sizes", "1000", "--min-time", "0.001"},
      {"bench", "hht", "--sizes", "4096", "--frame", "256", "--hop", "64", "--min-time", "0.001"},
      {"bench", "sim", "--duration", "0.2", "--fs", "1000"},
  };
  for (auto args : benches) {
    SCOPED_TRACE(args[1]);
    args.insert(args.end(), {"--json", "-"});
    const auto r = run_sift(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(nlohmann::json::accept(r.out)) << r.out;
    EXPECT_FALSE(r.err.empty());  // the table went to stderr
  }
}

}  // namespace
