// SPDX-License-Identifier: GPL-2.0-or-later
// Agreement with scipy 1.10 (reference files in tests/data/scipy/, made by generate.py there):
// scipy.signal.stft on random signals under five framings, scipy.signal.hilbert, get_window
// and welch. Tolerances: the data are written with 17 significant digits, so the only
// difference is the rounding of two FFT implementations (pocketfft in scipy, FFTW here) and of
// the window sums, ~1e-16 relative; 1e-10 absolute leaves a wide margin over the measured
// maxima, which are printed.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "sift/fft/hilbert.hpp"
#include "sift/fft/psd.hpp"
#include "sift/fft/stft.hpp"
#include "sift/fft/window.hpp"

namespace sift::fft {
namespace {

/// Blocks "<name> <count> <values...>" after '#' comment lines (format of generate.py).
std::map<std::string, std::vector<double>> read_blocks(const std::string& file) {
  const std::string path = std::string(SIFT_TEST_DATA_DIR) + "/scipy/" + file;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::map<std::string, std::vector<double>> blocks;
  std::string line;
  std::ostringstream body;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') body << line << '\n';
  std::istringstream tokens(body.str());
  std::string name;
  std::size_t count = 0;
  while (tokens >> name >> count) {
    std::vector<double> v(count);
    for (auto& x : v) tokens >> x;
    if (!tokens) throw std::runtime_error(path + ": truncated block " + name);
    blocks[name] = std::move(v);
  }
  return blocks;
}

std::size_t as_size(const std::vector<double>& v) { return static_cast<std::size_t>(v.at(0)); }

double max_abs_diff(std::span<const double> a, std::span<const double> b) {
  EXPECT_EQ(a.size(), b.size());
  double d = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

class ScipyStftTest : public ::testing::TestWithParam<const char*> {};

TEST_P(ScipyStftTest, ComplexStftMatchesScipyTo1e10) {
  auto d = read_blocks(GetParam());
  StftOptions o = StftOptions::scipy(as_size(d["nperseg"]), d["fs"].at(0));
  o.hop_size = o.frame_size - as_size(d["noverlap"]);
  o.nfft = as_size(d["nfft"]);
  o.center = as_size(d["boundary_none"]) == 0;
  o.padding = as_size(d["boundary_even"]) == 1 ? Padding::reflect : Padding::zeros;
  o.pad_end = as_size(d["padded"]) == 1;
  o.detrend = as_size(d["detrend_constant"]) == 1 ? Detrend::constant : Detrend::none;
  const auto s = stft(d["x"], o);
  ASSERT_EQ(s.frames(), d["times"].size());
  ASSERT_EQ(s.bins(), d["freqs"].size());
  EXPECT_LT(max_abs_diff(s.times, d["times"]), 1e-12);
  EXPECT_LT(max_abs_diff(s.freqs, d["freqs"]), 1e-9);
  double worst = 0.0;
  for (std::size_t k = 0; k < s.frames(); ++k)
    for (std::size_t b = 0; b < s.bins(); ++b) {
      const std::complex<double> ref(d["re"][k * s.bins() + b], d["im"][k * s.bins() + b]);
      worst = std::max(
          worst,
          std::abs(s.values(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(b)) - ref));
    }
  std::printf("%s: max |Z - Z_scipy| = %.3g\n", GetParam(), worst);
  EXPECT_LT(worst, 1e-10);
}

INSTANTIATE_TEST_SUITE_P(Cases, ScipyStftTest,
                         ::testing::Values("stft_default.txt", "stft_odd.txt", "stft_nfft.txt",
                                           "stft_even_detrend.txt", "stft_noboundary.txt"),
                         [](const auto& param_info) {
                           std::string n = param_info.param;
                           n = n.substr(5, n.size() - 9);  // stft_<case>.txt
                           n.erase(std::remove(n.begin(), n.end(), '_'), n.end());
                           return n;
                         });

TEST(ScipyReferenceTest, PresetMagnitudesEqualAbsOfScipyStft) {
  // The CLI's `--preset scipy` promise: |stft| == abs(scipy.signal.stft(x, nperseg=64)[2]).T
  auto d = read_blocks("stft_default.txt");
  const auto m = spectrogram(d["x"], StftOptions::scipy(64), SpectrumScaling::peak);
  const auto z = stft(d["x"], StftOptions::scipy(64));
  double worst = 0.0;
  for (std::size_t i = 0; i < d["re"].size(); ++i) {
    const double ref = std::hypot(d["re"][i], d["im"][i]);
    worst = std::max(worst, std::abs(std::abs(z.values.data()[i]) - ref));
  }
  EXPECT_LT(worst, 1e-10);
  // The peak-amplitude mode is the same magnitudes times 2 off DC/Nyquist.
  EXPECT_NEAR(m.values(3, 5), 2.0 * std::abs(z.values(3, 5)), 1e-15);
  EXPECT_NEAR(m.values(3, 0), std::abs(z.values(3, 0)), 1e-15);
}

TEST(ScipyReferenceTest, AnalyticSignalMatchesScipyHilbertForOddAndEvenLengths) {
  auto d = read_blocks("hilbert.txt");
  for (const char* n : {"63", "64"}) {
    const auto z = analytic_signal(d[std::string("x") + n]);
    std::vector<double> re(z.size()), im(z.size());
    for (std::size_t i = 0; i < z.size(); ++i) {
      re[i] = z[i].real();
      im[i] = z[i].imag();
    }
    EXPECT_LT(max_abs_diff(re, d[std::string("re") + n]), 1e-13) << n;
    EXPECT_LT(max_abs_diff(im, d[std::string("im") + n]), 1e-13) << n;
  }
}

TEST(ScipyReferenceTest, WindowsMatchScipyGetWindow) {
  auto d = read_blocks("windows.txt");
  struct Case {
    const char* name;
    WindowSpec spec;
  };
  const std::vector<Case> cases{{"rectangular", {.kind = Window::rectangular}},
                                {"hann", {.kind = Window::hann}},
                                {"hamming", {.kind = Window::hamming}},
                                {"blackman", {.kind = Window::blackman}},
                                {"blackman_harris", {.kind = Window::blackman_harris}},
                                {"flat_top", {.kind = Window::flat_top}},
                                {"kaiser", {.kind = Window::kaiser, .beta = 8.6}},
                                {"tukey", {.kind = Window::tukey, .alpha = 0.5}},
                                {"tukey03", {.kind = Window::tukey, .alpha = 0.3}}};
  std::size_t checked = 0;
  for (std::size_t n : {15UL, 16UL})
    for (const auto& c : cases)
      for (Symmetry sym : {Symmetry::periodic, Symmetry::symmetric}) {
        WindowSpec spec = c.spec;
        spec.symmetry = sym;
        const std::string key =
            std::string(c.name) + (sym == Symmetry::periodic ? "_p" : "_s") + std::to_string(n);
        ASSERT_TRUE(d.count(key)) << key;
        EXPECT_LT(max_abs_diff(make_window(spec, n), d[key]), 1e-14) << key;
        ++checked;
      }
  EXPECT_EQ(checked, 36U);
}

TEST(ScipyReferenceTest, WelchMatchesScipyForDensitySpectrumAndMedian) {
  auto d = read_blocks("welch.txt");
  const double fs = d["fs"].at(0);
  struct Case {
    const char* tag;
    WelchOptions opts;
    SpectrumScaling scaling;
  };
  const std::vector<Case> cases{
      {"density_mean", {.sample_rate = fs}, SpectrumScaling::psd},
      {"spectrum_mean", {.sample_rate = fs}, SpectrumScaling::power},
      {"density_median", {.sample_rate = fs, .average = Average::median}, SpectrumScaling::psd},
      {"density_nfft",
       {.segment_size = 100,
        .hop_size = 75,
        .nfft = 256,
        .window = {.kind = Window::hamming},
        .sample_rate = fs},
       SpectrumScaling::psd}};
  for (const auto& c : cases) {
    const auto p = welch(d["x"], c.opts, c.scaling);
    const auto& ref = d[std::string(c.tag) + "_values"];
    double peak = 0.0;
    for (double v : ref) peak = std::max(peak, v);
    EXPECT_LT(max_abs_diff(p.freqs, d[std::string(c.tag) + "_freqs"]), 1e-9) << c.tag;
    // relative to the spectrum's peak: the values span ~8 decades
    EXPECT_LT(max_abs_diff(p.values, ref) / peak, 1e-12) << c.tag;
  }
}

}  // namespace
}  // namespace sift::fft
