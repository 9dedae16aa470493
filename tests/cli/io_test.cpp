// SPDX-License-Identifier: GPL-2.0-or-later
// Signal I/O: every reader and writer round-trips within its format's precision, and every bad
// input gives an InputError that names the file and the problem, leaving no output behind.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>

#include "pipeline/errors.hpp"
#include "run_sift.hpp"
#include "sift/io/atomic_file.hpp"
#include "sift/io/npy.hpp"
#include "sift/io/signal.hpp"
#include "sift/io/writers.hpp"

namespace {

using InputError = sift::io::Error;
using sift::test::TempDir;
using testing::HasSubstr;
namespace fs = std::filesystem;

std::vector<double> tone(std::size_t n, double f, double fs, double amp = 0.8) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = amp * std::sin(2.0 * std::numbers::pi * f * static_cast<double>(i) / fs + 0.3);
  }
  return x;
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double m = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

/// Folder holds exactly `names` (no temporaries left behind).
void expect_folder_holds(const TempDir& d, std::vector<std::string> names) {
  std::vector<std::string> have;
  for (const auto& e : fs::directory_iterator(d.path())) have.push_back(e.path().filename());
  std::sort(have.begin(), have.end());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(have, names);
}

template <typename F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return {};
}

// ---------------------------------------------------------------- round trips

TEST(CsvIo, RoundTripIsExactWithSeventeenDigits) {
  TempDir d;
  sift::io::Table t;
  const double fs = 1234.5;
  std::vector<double> time(300), a = tone(300, 50, fs), b(300);
  for (std::size_t i = 0; i < 300; ++i) {
    time[i] = static_cast<double>(i) / fs;
    b[i] = std::ldexp(1.0, -1000) * static_cast<double>(i) - 1e300;  // extremes of the range
  }
  t.names = {"time_s", "a", "b"};
  t.columns = {time, a, b};
  sift::io::write_csv(d / "x.csv", t, {"sift test", {{"alpha", "1"}}});
  const auto s = sift::io::read_csv(d / "x.csv");
  EXPECT_NEAR(s.sample_rate, fs, 1e-9 * fs);
  ASSERT_EQ(s.channels.size(), 2u);
  EXPECT_EQ(s.channel_names, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(s.channels[0], a);  // bitwise: 17 significant digits round-trip doubles
  EXPECT_EQ(s.channels[1], b);
  const std::string text = sift::test::slurp(d / "x.csv");
  EXPECT_THAT(text, HasSubstr("# command: sift test\n"));
  EXPECT_THAT(text, HasSubstr("# alpha = 1\n"));
  expect_folder_holds(d, {"x.csv"});
}

TEST(CsvIo, ReadsOneColumnWithFsSemicolonDecimalCommaTabsAndComments) {
  TempDir d;
  write_text(d / "one.csv", "# a comment\n\n0.5\n-0.25\n1e-3\n");
  sift::io::ReadOptions ro;
  ro.sample_rate = 100.0;
  auto s = sift::io::read_csv(d / "one.csv", ro);
  EXPECT_EQ(s.channels[0], (std::vector<double>{0.5, -0.25, 1e-3}));
  EXPECT_EQ(s.sample_rate, 100.0);

  write_text(d / "semi.csv", "time;x;y\n0,0;1,5;2\n0,5;-1,25;3\n1,0;0;4\n");
  s = sift::io::read_csv(d / "semi.csv");
  EXPECT_DOUBLE_EQ(s.sample_rate, 2.0);
  EXPECT_EQ(s.channels[0], (std::vector<double>{1.5, -1.25, 0.0}));

  write_text(d / "tab.tsv", "t\tv\r\n0\t1\r\n0.001\t2\r\n# mid comment\r\n0.002\t3\r\n");
  s = sift::io::read_csv(d / "tab.tsv");
  EXPECT_NEAR(s.sample_rate, 1000.0, 1e-9);
  EXPECT_EQ(s.channels[0], (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(*s.start_time, 0.0);
}

TEST(CsvIo, NamesTheFirstRowThatBreaksUniformTime) {
  TempDir d;
  write_text(d / "jitter.csv", "time_s,x\n0,1\n0.01,2\n0.02,3\n0.0300001,4\n0.04,5\n");
  EXPECT_THAT(input_error_of([&] { (void)sift::io::read_csv(d / "jitter.csv"); }),
              HasSubstr("line 5"));
  // 1e-7 relative jitter is inside the 1e-6 tolerance.
  write_text(d / "ok.csv", "time_s,x\n0,1\n0.01,2\n0.020000001,3\n0.03,4\n");
  EXPECT_NO_THROW((void)sift::io::read_csv(d / "ok.csv"));
  write_text(d / "back.csv", "time_s,x\n0.2,1\n0.1,2\n0,3\n");
  EXPECT_THAT(input_error_of([&] { (void)sift::io::read_csv(d / "back.csv"); }),
              HasSubstr("does not increase"));
}

TEST(NpyIo, TableRoundTripsWithSideFileAndAlignedHeader) {
  TempDir d;
  sift::io::Table t;
  const double fs = 500.0;
  std::vector<double> time(77), x = tone(77, 20, fs), y = tone(77, 7, fs, 0.1);
  for (std::size_t i = 0; i < 77; ++i) time[i] = static_cast<double>(i) / fs;
  t.names = {"time_s", "x", "y"};
  t.columns = {time, x, y};
  sift::io::write_npy_table(d / "t.npy", t, {"cmd", {}}, fs);
  const std::string bytes = sift::test::slurp(d / "t.npy");
  ASSERT_GE(bytes.size(), 10u);
  EXPECT_EQ(bytes.substr(0, 6), "\x93NUMPY");
  EXPECT_EQ(bytes[6], '\x01');
  const auto header_len = static_cast<std::size_t>(static_cast<unsigned char>(bytes[8]) |
                                                   (static_cast<unsigned char>(bytes[9]) << 8));
  EXPECT_EQ((10 + header_len) % 64, 0u);
  EXPECT_EQ(bytes.size(), 10 + header_len + 77 * 3 * sizeof(double));
  EXPECT_THAT(bytes.substr(10, header_len), HasSubstr("'fortran_order': True"));
  EXPECT_THAT(bytes.substr(10, header_len), HasSubstr("'shape': (77, 3)"));
  const auto s = sift::io::read_npy(d / "t.npy");
  EXPECT_EQ(s.sample_rate, fs);
  EXPECT_EQ(s.channel_names, (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(s.channels[0], x);
  EXPECT_EQ(s.channels[1], y);
  expect_folder_holds(d, {"t.npy", "t.npy.json"});
}

TEST(NpyIo, ReadsCOrderAndOtherDtypes) {
  // A C-order (2, 3) int16 array as numpy.save writes it.
  std::string dict = "{'descr': '<i2', 'fortran_order': False, 'shape': (2, 3), }";
  dict.append(64 - (10 + dict.size() + 1) % 64, ' ');
  dict += '\n';
  std::string bytes = std::string("\x93NUMPY\x01\x00", 8);
  bytes += static_cast<char>(dict.size() & 0xFF);
  bytes += static_cast<char>(dict.size() >> 8);
  bytes += dict;
  for (int v : {1, 2, 3, 4, 5, -6}) {
    bytes += static_cast<char>(v & 0xFF);
    bytes += static_cast<char>((v >> 8) & 0xFF);
  }
  const auto a = sift::io::parse_npy(bytes, "mem.npy");
  ASSERT_EQ(a.shape, (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(a.at(0, 2), 3.0);
  EXPECT_EQ(a.at(1, 0), 4.0);
  EXPECT_EQ(a.at(1, 2), -6.0);
  EXPECT_THAT(input_error_of(
                  [&] { (void)sift::io::parse_npy(bytes.substr(0, bytes.size() - 1), "cut.npy"); }),
              HasSubstr("truncated"));
}

// Regression: fuzz_npy found that a dtype width of 100 digits made std::stoi throw
// std::out_of_range (not an InputError), aborting the program; and a shape whose product
// overflows size_t must be refused before any allocation.
TEST(NpyIo, FuzzFoundHugeDtypeWidthAndShapeAreInputErrors) {
  auto npy_with_header = [](std::string dict) {
    std::string bytes = std::string("\x93NUMPY\x01\x00", 8);
    bytes += static_cast<char>(dict.size() & 0xFF);
    bytes += static_cast<char>(dict.size() >> 8);
    return bytes + dict + std::string(64, '\0');
  };
  const std::string wide = npy_with_header("{'descr': '<f" + std::string(90, '4') +
                                           "8', 'fortran_order': False, 'shape': (2,), }");
  EXPECT_THAT(input_error_of([&] { (void)sift::io::parse_npy(wide, "wide.npy"); }),
              HasSubstr("wide.npy: not a usable NPY file"));
  const std::string huge = npy_with_header(
      "{'descr': '<f8', 'fortran_order': False, 'shape': (4294967296, 4294967296), }");
  EXPECT_THAT(input_error_of([&] { (void)sift::io::parse_npy(huge, "huge.npy"); }),
              HasSubstr("shape too large"));
  const std::string digits = npy_with_header(
      "{'descr': '<f8', 'fortran_order': False, 'shape': (99999999999999999999999,), }");
  EXPECT_THAT(input_error_of([&] { (void)sift::io::parse_npy(digits, "digits.npy"); }),
              HasSubstr("bad shape"));
}

// Regression: fuzz_audio found a 242-byte WAV whose LIST chunk holds sub-chunks claiming
// 4 GiB; Debian's libsndfile 1.2.0 spins on it inside sf_open. The reader must refuse it
// at once, from a file and from memory.
TEST(BadInput, FuzzFoundListChunkHangIsRefusedQuickly) {
  const std::string path =
      sift::test::source_path("tests/fuzz/corpus/audio/regression-list-chunk-hang.wav");
  EXPECT_THAT(input_error_of([&] { (void)sift::io::read_audio(path); }),
              HasSubstr("malformed WAV"));
  const std::string bytes = sift::test::slurp(path);
  EXPECT_THAT(input_error_of([&] { (void)sift::io::parse_audio(bytes, "mem.wav"); }),
              HasSubstr("mem.wav: malformed WAV"));
}

struct AudioCase {
  const char* ext;
  sift::io::AudioEncoding enc;
  double tolerance;  // the format's precision for |x| <= 1
};

void PrintTo(const AudioCase& c, std::ostream* os) { *os << c.ext; }

class AudioRoundTrip : public testing::TestWithParam<AudioCase> {};

TEST_P(AudioRoundTrip, WritesAndReadsBackWithinFormatPrecision) {
  const auto& c = GetParam();
  TempDir d;
  const double fs = 8000.0;
  // 150 000 frames: more than two of the reader's 64 Ki-frame blocks.
  const auto a = tone(150000, 441.0, fs, 0.9);
  const auto b = tone(150000, 97.0, fs, -0.5);
  const std::string path = d / (std::string("x") + c.ext);
  sift::io::write_audio(path, {a, b}, fs, c.enc, "round trip");
  const auto s = sift::io::read_audio(path);
  EXPECT_EQ(s.sample_rate, fs);
  ASSERT_EQ(s.channels.size(), 2u);
  EXPECT_EQ(s.frames(), a.size());
  EXPECT_LE(max_abs_diff(s.channels[0], a), c.tolerance);
  EXPECT_LE(max_abs_diff(s.channels[1], b), c.tolerance);
  EXPECT_EQ(sift::io::select_channel(s, "2").samples, s.channels[1]);
  expect_folder_holds(d, {std::string("x") + c.ext});
}

// float32 keeps 24 bits of mantissa: |x| < 1 within 2^-24; PCM_24 quantises to 2^-23 steps
// (half a step of rounding error, plus libsndfile's scaling by 2^23 - 1 rather than 2^23).
// Vorbis is lossy: the tolerance is loose and only checks that the tones survive.
INSTANTIATE_TEST_SUITE_P(Formats, AudioRoundTrip,
                         testing::Values(AudioCase{".wav", sift::io::AudioEncoding::float32, 6e-8},
                                         AudioCase{".wav", sift::io::AudioEncoding::pcm24, 2.5e-7},
                                         AudioCase{".flac", sift::io::AudioEncoding::pcm24, 2.5e-7},
                                         AudioCase{".aiff", sift::io::AudioEncoding::pcm24, 2.5e-7},
                                         AudioCase{".rf64", sift::io::AudioEncoding::float32, 6e-8},
                                         AudioCase{".ogg", sift::io::AudioEncoding::pcm24, 0.1}),
                         [](const auto& param_info) {
                           return std::string(param_info.param.ext + 1) +
                                  (param_info.param.enc == sift::io::AudioEncoding::float32
                                       ? "Float"
                                       : "Pcm24");
                         });

TEST(JsonIo, WritesParseableJson) {
  TempDir d;
  sift::io::write_json(d / "s.json", {{"a", 1.5}, {"b", {1, 2}}});
  const auto j = nlohmann::json::parse(sift::test::slurp(d / "s.json"));
  EXPECT_EQ(j["a"], 1.5);
}

// ---------------------------------------------------------------- bad input

TEST(BadInput, EmptyMissingFolderAndUnknownFormat) {
  TempDir d;
  write_text(d / "empty.wav", "");
  EXPECT_THAT(input_error_of([&] { (void)sift::io::read_signal(d / "empty.wav"); }),
              HasSubstr("empty.wav: file is empty"));
  EXPECT_THAT(input_error_of([&] { (void)sift::io::read_signal(d / "nope.flac"); }),
              HasSubstr("nope.flac: no such file"));
  EXPECT_THAT(input_error_of([&] { (void)sift::io::read_signal(d.path().string()); }),
              HasSubstr("is a folder"));
  write_text(d / "junk.wav", std::string(1000, '\x5a'));
  EXPECT_THAT(input_error_of([&] { (void)sift::io::read_signal(d / "junk.wav"); }),
              HasSubstr("junk.wav: not a readable audio file"));
}

TEST(BadInput, UnreadableFileIsRefused) {
  TempDir d;
  write_text(d / "locked.csv", "x\n1\n");
  fs::permissions(d / "locked.csv", fs::perms::none);
  if (::geteuid() == 0) {
    // root reads any file whatever its mode bits, so the refusal cannot be provoked here;
    // the check (access(R_OK)) is still exercised by the non-root developer runs.
    GTEST_SKIP() << "running as root: permission bits do not stop reads";
  }
  EXPECT_THAT(input_error_of([&] { (void)sift::io::read_signal(d / "locked.csv"); }),
              HasSubstr("locked.csv: permission denied"));
}

TEST(BadInput, TruncatedWavIsRefused) {
  TempDir d;
  sift::io::write_audio(d / "full.wav", {tone(4000, 100, 8000)}, 8000,
                        sift::io::AudioEncoding::pcm24);
  const std::string full = sift::test::slurp(d / "full.wav");
  write_text(d / "cut.wav", full.substr(0, full.size() / 2));
  EXPECT_THAT(input_error_of([&] { (void)sift::io::read_signal(d / "cut.wav"); }),
              HasSubstr("cut.wav: truncated"));
  write_text(d / "stub.wav", full.substr(0, 30));
  EXPECT_THAT(input_error_of([&] { (void)sift::io::read_signal(d / "stub.wav"); }),
              HasSubstr("stub.wav: malformed WAV"));
}

TEST(BadInput, NonNumericCellNamesRowAndColumn) {
  TempDir d;
  write_text(d / "bad.csv", "# header comment\ntime_s,accel\n0,1\n0.1,abc\n");
  EXPECT_THAT(input_error_of([&] { (void)sift::io::read_signal(d / "bad.csv"); }),
              HasSubstr("bad.csv: line 4, column 2 ('accel'): 'abc' is not a number"));
  write_text(d / "ragged.csv", "time_s,accel\n0,1\n0.1\n");
  EXPECT_THAT(input_error_of([&] { (void)sift::io::read_signal(d / "ragged.csv"); }),
              HasSubstr("line 3 has 1 cells, expected 2"));
  write_text(d / "nodata.csv", "time_s,accel\n# nothing\n");
  EXPECT_THAT(input_error_of([&] { (void)sift::io::read_signal(d / "nodata.csv"); }),
              HasSubstr("no data rows"));
}

TEST(BadInput, NonFiniteSamplesRefusedWithCountUnlessAllowed) {
  TempDir d;
  write_text(d / "nan.csv", "x\n1\nnan\n2\ninf\n-inf\n");
  sift::io::ReadOptions ro;
  ro.sample_rate = 10.0;
  EXPECT_THAT(input_error_of([&] { (void)sift::io::read_signal(d / "nan.csv", ro); }),
              HasSubstr("3 NaN/Inf samples (first: channel x, sample 1)"));
  ro.allow_nonfinite = true;
  const auto s = sift::io::read_signal(d / "nan.csv", ro);
  EXPECT_TRUE(std::isnan(s.channels[0][1]));
  EXPECT_EQ(s.channels[0][3], std::numeric_limits<double>::infinity());
}

TEST(BadInput, SampleRateZeroNegativeMissingOrContradicting) {
  TempDir d;
  write_text(d / "one.csv", "x\n1\n2\n");
  sift::io::ReadOptions ro;
  EXPECT_THAT(input_error_of([&] { (void)sift::io::read_signal(d / "one.csv", ro); }),
              HasSubstr("give the sample rate with --fs"));
  for (double bad : {0.0, -8000.0, std::numeric_limits<double>::quiet_NaN()}) {
    ro.sample_rate = bad;
    EXPECT_THAT(input_error_of([&] { (void)sift::io::read_signal(d / "one.csv", ro); }),
                HasSubstr("is not a sample rate"));
  }
  sift::io::write_audio(d / "a.wav", {tone(100, 10, 1000)}, 1000, sift::io::AudioEncoding::float32);
  ro.sample_rate = 44100.0;
  EXPECT_THAT(input_error_of([&] { (void)sift::io::read_signal(d / "a.wav", ro); }),
              HasSubstr("disagrees with the file's 1000 Hz"));
}

TEST(BadInput, MissingOutputFolderLeavesNothing) {
  TempDir d;
  sift::io::Table t{{"x"}, {{1.0, 2.0}}};
  EXPECT_THAT(input_error_of([&] { sift::io::write_csv(d / "no/such/x.csv", t, {}); }),
              HasSubstr("output folder"));
  EXPECT_THAT(input_error_of([&] {
                const std::vector<double> loud{0.5, 1.5};
                sift::io::write_audio(d / "loud.flac", {loud}, 1000,
                                      sift::io::AudioEncoding::pcm24);
              }),
              HasSubstr("within [-1, 1]"));
  expect_folder_holds(d, {});
}

TEST(AtomicFile, UncommittedWriteLeavesNoFileAndKeepsTheOldOne) {
  TempDir d;
  write_text(d / "keep.csv", "old\n");
  {
    sift::io::AtomicFile f(d / "keep.csv");
    f.stream() << "half a result";
    // destroyed without commit(), as when an exception unwinds
  }
  EXPECT_EQ(sift::test::slurp(d / "keep.csv"), "old\n");
  expect_folder_holds(d, {"keep.csv"});
  {
    sift::io::AtomicFile f(d / "keep.csv");
    f.stream() << "new\n";
    f.commit();
  }
  EXPECT_EQ(sift::test::slurp(d / "keep.csv"), "new\n");
  expect_folder_holds(d, {"keep.csv"});
}

TEST(SelectChannel, ByIndexNameAndErrors) {
  sift::io::Signal s;
  s.path = "m.csv";
  s.sample_rate = 10;
  s.channel_names = {"a", "b"};
  s.channels = {{1.0}, {2.0}};
  EXPECT_EQ(sift::io::select_channel(s, "").samples[0], 1.0);
  EXPECT_EQ(sift::io::select_channel(s, "b").samples[0], 2.0);
  EXPECT_EQ(sift::io::select_channel(s, "2").name, "b");
  EXPECT_THAT(input_error_of([&] { (void)sift::io::select_channel(s, "3"); }),
              HasSubstr("--channel 3 out of range: the file has 2 channels"));
  EXPECT_THAT(input_error_of([&] { (void)sift::io::select_channel(s, "c"); }),
              HasSubstr("no channel named 'c'; the channels are: a, b"));
}

}  // namespace
