// SPDX-License-Identifier: GPL-2.0-or-later
// End to end: every command with --png draws a picture of the requested size that is not blank,
// and a bad picture path fails before any work with exit 2 and no file.
#include <cairo.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "run_sift.hpp"

namespace {

using sift::test::run_sift;
using sift::test::source_path;
using sift::test::TempDir;

struct Picture {
  int width = 0;
  int height = 0;
  double luma_variance = 0.0;
};

Picture read_png(const std::string& path) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  Picture p;
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    p.width = cairo_image_surface_get_width(s);
    p.height = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char* data = cairo_image_surface_get_data(s);
    double sum = 0.0, sum2 = 0.0;
    for (int y = 0; y < p.height; ++y) {
      const auto* row = reinterpret_cast<const std::uint32_t*>(data + y * stride);
      for (int x = 0; x < p.width; ++x) {
        const std::uint32_t px = row[x];
        const double luma =
            0.2126 * ((px >> 16) & 0xFF) + 0.7152 * ((px >> 8) & 0xFF) + 0.0722 * (px & 0xFF);
        sum += luma;
        sum2 += luma * luma;
      }
    }
    const double n = static_cast<double>(p.width) * p.height;
    p.luma_variance = sum2 / n - (sum / n) * (sum / n);
  }
  cairo_surface_destroy(s);
  return p;
}

void expect_picture(const std::vector<std::string>& args, const std::string& png, int w, int h) {
  const auto r = run_sift(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Picture p = read_png(png);
  EXPECT_EQ(p.width, w) << args.front();
  EXPECT_EQ(p.height, h) << args.front();
  // A drawn plot (axes, labels, data) varies far more than this; a blank page has 0.
  EXPECT_GT(p.luma_variance, 100.0) << args.front();
}

TEST(PngOptions, EveryCommandDrawsAPictureOfTheRequestedSize) {
  TempDir d;
  const std::string wav = source_path("samples/runup.wav");
  expect_picture({"stft", wav, "--png", d / "stft.png", "--width", "640", "--height", "400"},
                 d / "stft.png", 640, 400);
  expect_picture({"hht", wav, "-q", "--png", d / "hht.png", "--width", "500", "--height", "300"},
                 d / "hht.png", 500, 300);
  expect_picture({"emd", wav, "-q", "--max-imfs", "3", "--png", d / "emd.png", "--width", "600",
                  "--height", "700"},
                 d / "emd.png", 600, 700);
  expect_picture({"dominant", wav, "--method", "stft", "--band", "40:220", "--png", d / "dom.png",
                  "--width", "600", "--height", "400"},
                 d / "dom.png", 600, 400);
  expect_picture({"compare", wav, "-q", "--fmax", "500", "--png", d / "cmp.png", "--width", "900",
                  "--height", "400"},
                 d / "cmp.png", 900, 400);
  expect_picture(
      {"campbell", "--gear", "2", "--png", d / "camp.png", "--width", "700", "--height", "450"},
      d / "camp.png", 700, 450);
}

TEST(PngOptions, CampbellMapOfASweepAndTraceStack) {
  TempDir d;
  const auto sim = run_sift({"simulate",
                             "sweep",
                             "-q",
                             "--gear",
                             "2",
                             "--rpm",
                             "1500:3000",
                             "--duration",
                             "1",
                             "--fs",
                             "2000",
                             "--channels",
                             "time_s,accel_J2-accel_J1,rpm",
                             "-o",
                             d / "sweep.csv",
                             "--png",
                             d / "trace.png",
                             "--width",
                             "640",
                             "--height",
                             "480"});
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  EXPECT_EQ(read_png(d / "trace.png").width, 640);
  expect_picture(
      {"stft", d / "sweep.csv", "--channel", "accel_J2-accel_J1", "--frame", "256", "--hop", "64",
       "--rpm-column", "rpm", "--png", d / "campbell.png", "--width", "640", "--height", "400"},
      d / "campbell.png", 640, 400);
}

TEST(PngOptions, BadPicturePathFailsFirstAndLeavesNothing) {
  TempDir d;
  const auto r = run_sift({"stft", source_path("samples/runup.wav"), "-o", d / "s.csv", "--png",
                           d / "missing/dir/s.png"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, testing::HasSubstr("output folder"));
  EXPECT_FALSE(std::filesystem::exists(d / "s.csv"));
  const auto c =
      run_sift({"stft", source_path("samples/runup.wav"), "--png", d / "x.png", "--cmap", "jet"});
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(d / "x.png"));
}

}  // namespace
