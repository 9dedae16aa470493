// SPDX-License-Identifier: GPL-2.0-or-later
// The plotting layer (sift::plot, cli/plot) and `sift plot`. Pictures are checked by reading the
// PNG back with cairo and measuring pixels where the layout says things are.
#include "sift/plot/plot.hpp"

#include <cairo.h>
#include <fmt/core.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "pipeline/errors.hpp"
#include "run_sift.hpp"

namespace {

namespace plot = sift::plot;
using sift::test::TempDir;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// ---- helpers ---------------------------------------------------------------------------------

/// A decoded PNG: ARGB32 pixels.
class Image {
 public:
  explicit Image(const std::string& path) : s_(cairo_image_surface_create_from_png(path.c_str())) {}
  Image(const Image&) = delete;
  Image& operator=(const Image&) = delete;
  ~Image() { cairo_surface_destroy(s_); }
  [[nodiscard]] bool ok() const { return cairo_surface_status(s_) == CAIRO_STATUS_SUCCESS; }
  [[nodiscard]] int width() const { return cairo_image_surface_get_width(s_); }
  [[nodiscard]] int height() const { return cairo_image_surface_get_height(s_); }
  /// Channel values 0..255 of pixel (x, y).
  [[nodiscard]] std::array<int, 3> rgb(int x, int y) const {
    const unsigned char* d = cairo_image_surface_get_data(s_);
    const int stride = cairo_image_surface_get_stride(s_);
    std::uint32_t px = 0;
    std::memcpy(&px, d + static_cast<std::ptrdiff_t>(y) * stride + 4 * x, 4);
    return {static_cast<int>((px >> 16) & 0xFFU), static_cast<int>((px >> 8) & 0xFFU),
            static_cast<int>(px & 0xFFU)};
  }
  /// Rec. 709 luma of pixel (x, y), 0..255.
  [[nodiscard]] double luma(int x, int y) const {
    const auto c = rgb(x, y);
    return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
  }
  /// Variance of the luma over a rectangle.
  [[nodiscard]] double variance(const plot::Rect& r) const {
    double sum = 0.0, sum2 = 0.0, n = 0.0;
    for (int y = static_cast<int>(r.y); y < static_cast<int>(r.y + r.h); ++y) {
      for (int x = static_cast<int>(r.x); x < static_cast<int>(r.x + r.w); ++x) {
        const double v = luma(x, y);
        sum += v;
        sum2 += v * v;
        n += 1.0;
      }
    }
    const double mean = sum / n;
    return sum2 / n - mean * mean;
  }

 private:
  cairo_surface_t* s_;
};

/// Magnitude STFT of a steady tone, naive DFT with a Hann window: rows = bins, cols = frames.
plot::Heatmap tone_spectrogram(double tone_hz, double fs, int n, int hop, int frames) {
  plot::Heatmap h;
  const int bins = n / 2 + 1;
  h.z.resize(bins, frames);
  for (int k = 0; k < bins; ++k) h.y.push_back(k * fs / n);
  for (int f = 0; f < frames; ++f) {
    h.x.push_back((f * hop + n / 2) / fs);
    for (int k = 0; k < bins; ++k) {
      std::complex<double> acc = 0.0;
      for (int i = 0; i < n; ++i) {
        const double t = (f * hop + i) / fs;
        const double w = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * i / n);
        acc += w * std::sin(2.0 * std::numbers::pi * tone_hz * t) *
               std::polar(1.0, -2.0 * std::numbers::pi * k * i / n);
      }
      h.z(k, f) = std::abs(acc) + 1e-9;
    }
  }
  h.color = {.scale = plot::ZScale::amplitude_db, .db_range = 60.0, .label = "magnitude (dB)"};
  return h;
}

plot::Figure tone_figure(plot::AxisScale yscale = plot::AxisScale::linear) {
  plot::Panel p{.x = {.label = "time (s)"},
                .y = {.label = "frequency (Hz)", .scale = yscale},
                .heatmap = tone_spectrogram(250.0, 1000.0, 64, 16, 48)};
  return {.title = "steady 250 Hz tone", .panels = {p}};
}

plot::Figure line_figure() {
  plot::Panel p{.x = {.label = "time (s)"}, .y = {.label = "amplitude"}};
  std::vector<double> t, y;
  for (int i = 0; i <= 400; ++i) {
    t.push_back(i / 400.0);
    y.push_back(std::sin(2.0 * std::numbers::pi * 3.0 * t.back()));
  }
  p.lines.push_back({.x = t, .y = y, .label = "3 Hz"});
  return {.panels = {p}};
}

/// A minimal XML well-formedness check: one root element, tags nested and closed in order,
/// quoted attributes, comments / processing instructions / CDATA skipped, '&' only in
/// entities. Returns an empty string when well-formed, else what is wrong.
std::string xml_problem(const std::string& s) {
  std::vector<std::string> stack;
  std::size_t roots = 0;
  std::size_t i = 0;
  auto is_name = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == ':' || c == '_' || c == '-' ||
           c == '.';
  };
  auto check_text = [&](std::size_t from, std::size_t to) -> std::string {
    for (std::size_t k = from; k < to; ++k) {
      if (s[k] == '&') {
        const std::size_t semi = s.find(';', k);
        if (semi == std::string::npos || semi - k > 10) return "bare '&' in text";
      }
    }
    return {};
  };
  while (i < s.size()) {
    const std::size_t lt = s.find('<', i);
    const std::size_t end_text = lt == std::string::npos ? s.size() : lt;
    if (auto p = check_text(i, end_text); !p.empty()) return p;
    if (stack.empty()) {
      for (std::size_t k = i; k < end_text; ++k) {
        if (!std::isspace(static_cast<unsigned char>(s[k]))) return "text outside the root";
      }
    }
    if (lt == std::string::npos) break;
    auto skip_to = [&](const char* close) -> bool {
      const std::size_t e = s.find(close, lt);
      if (e == std::string::npos) return false;
      i = e + std::strlen(close);
      return true;
    };
    // Comments, CDATA, processing instructions and declarations are skipped whole.
    struct Skip {
      const char* open;
      const char* close;
      const char* problem;
    };
    static constexpr Skip kSkips[] = {{"<!--", "-->", "unclosed comment"},
                                      {"<![CDATA[", "]]>", "unclosed CDATA"},
                                      {"<?", "?>", "unclosed processing instruction"},
                                      {"<!", ">", "unclosed declaration"}};
    const Skip* skip = nullptr;
    for (const Skip& sk : kSkips) {
      if (s.compare(lt, std::strlen(sk.open), sk.open) == 0) {
        skip = &sk;
        break;
      }
    }
    if (skip != nullptr) {
      if (!skip_to(skip->close)) return skip->problem;
      continue;
    }
    std::size_t k = lt + 1;
    const bool closing = k < s.size() && s[k] == '/';
    if (closing) ++k;
    const std::size_t name_start = k;
    while (k < s.size() && is_name(s[k])) ++k;
    const std::string name = s.substr(name_start, k - name_start);
    if (name.empty()) return "tag without a name at offset " + std::to_string(lt);
    if (closing) {
      while (k < s.size() && std::isspace(static_cast<unsigned char>(s[k]))) ++k;
      if (k >= s.size() || s[k] != '>') return "bad closing tag </" + name;
      if (stack.empty() || stack.back() != name) return "</" + name + "> closes the wrong element";
      stack.pop_back();
      i = k + 1;
      continue;
    }
    // attributes
    bool self_closing = false;
    while (true) {
      while (k < s.size() && std::isspace(static_cast<unsigned char>(s[k]))) ++k;
      if (k >= s.size()) return "unclosed tag <" + name;
      if (s[k] == '>') break;
      if (s.compare(k, 2, "/>") == 0) {
        self_closing = true;
        ++k;
        break;
      }
      const std::size_t a0 = k;
      while (k < s.size() && is_name(s[k])) ++k;
      if (k == a0) return "bad attribute in <" + name;
      while (k < s.size() && std::isspace(static_cast<unsigned char>(s[k]))) ++k;
      if (k >= s.size() || s[k] != '=') return "attribute without '=' in <" + name;
      ++k;
      while (k < s.size() && std::isspace(static_cast<unsigned char>(s[k]))) ++k;
      if (k >= s.size() || (s[k] != '"' && s[k] != '\'')) return "unquoted attribute in <" + name;
      const char q = s[k];
      const std::size_t close = s.find(q, k + 1);
      if (close == std::string::npos) return "unterminated attribute in <" + name;
      if (s.substr(k + 1, close - k - 1).find('<') != std::string::npos) return "'<' in attribute";
      k = close + 1;
    }
    if (stack.empty()) ++roots;
    if (roots > 1) return "more than one root element";
    if (!self_closing) stack.push_back(name);
    i = k + 1;
  }
  if (!stack.empty()) return "<" + stack.back() + "> is never closed";
  if (roots != 1) return "no root element";
  return {};
}

/// A figure rendered to PNG in a fresh folder, read back, with its layout.
struct Rendered {
  TempDir dir;
  std::string path;
  std::unique_ptr<Image> image;
  plot::FigureLayout layout;

  Rendered(const plot::Figure& fig, int w, int h) : path(dir / "figure.png") {
    plot::render_png(fig, path, w, h);
    image = std::make_unique<Image>(path);
    layout = plot::compute_layout(fig, w, h);
  }
};

std::string read_text(const std::string& path) { return sift::test::slurp(path); }

std::size_t files_in(const std::filesystem::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}

// ---- colour maps -------------------------------------------------------------------------------

TEST(ColormapTest, EndsAreThePublishedAnchors) {
  const auto& v = plot::colormap_table(plot::ColorMap::viridis);
  EXPECT_EQ(v[0].r, 0x44);
  EXPECT_EQ(v[0].g, 0x01);
  EXPECT_EQ(v[0].b, 0x54);
  EXPECT_EQ(v[255].r, 0xFD);
  EXPECT_EQ(v[255].g, 0xE7);
  EXPECT_EQ(v[255].b, 0x25);
  const auto& m = plot::colormap_table(plot::ColorMap::magma);
  EXPECT_EQ(m[0].r, 0x00);
  EXPECT_EQ(m[0].b, 0x04);
  EXPECT_EQ(m[255].r, 0xFC);
  EXPECT_EQ(m[255].g, 0xFD);
  EXPECT_EQ(m[255].b, 0xBF);
  // The middle anchor (t = 0.5 is entry 127.5): viridis #21908C lies between entries 127, 128.
  EXPECT_NEAR(0.5 * (v[127].g + v[128].g), 0x90, 2.0);
}

TEST(ColormapTest, LightnessRisesMonotonicallyAndEvenly) {
  auto lab_of = [](const plot::Rgb8& c) {
    return plot::srgb_to_lab({c.r / 255.0, c.g / 255.0, c.b / 255.0, 1.0});
  };
  for (auto map : {plot::ColorMap::viridis, plot::ColorMap::magma, plot::ColorMap::grey}) {
    const auto& t = plot::colormap_table(map);
    for (std::size_t k = 1; k < t.size(); ++k) {
      EXPECT_GT(lab_of(t[k]).l, lab_of(t[k - 1]).l - 0.35)  // 8-bit rounding
          << plot::colormap_name(map) << " entry " << k;
    }
    EXPECT_GT(lab_of(t[255]).l - lab_of(t[0]).l, 60.0) << plot::colormap_name(map);
    // Perceptually even: lightness climbs at a steady rate (the maps were designed for a
    // linear lightness ramp; CIELAB L* follows it closely).
    double lo = 1e9, hi = 0.0;
    for (std::size_t k = 0; k + 15 < t.size(); k += 15) {
      const double dl = lab_of(t[k + 15]).l - lab_of(t[k]).l;
      lo = std::min(lo, dl);
      hi = std::max(hi, dl);
    }
    EXPECT_LT(hi / lo, 1.8) << plot::colormap_name(map) << ": " << lo << " .. " << hi;
  }
}

TEST(ColormapTest, LabRoundTripAndParsing) {
  const plot::Color c{0.2, 0.5, 0.7, 1.0};
  const plot::Color back = plot::lab_to_srgb(plot::srgb_to_lab(c));
  EXPECT_NEAR(back.r, c.r, 1e-6);
  EXPECT_NEAR(back.g, c.g, 1e-6);
  EXPECT_NEAR(back.b, c.b, 1e-6);
  EXPECT_NEAR(plot::srgb_to_lab({1.0, 1.0, 1.0, 1.0}).l, 100.0, 1e-3);
  EXPECT_EQ(plot::parse_colormap("gray"), plot::ColorMap::grey);
  EXPECT_THAT([] { (void)plot::parse_colormap("jet"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("viridis, magma or grey")));
  const plot::Color red = plot::parse_color("#ff8000");
  EXPECT_DOUBLE_EQ(red.r, 1.0);
  EXPECT_NEAR(red.g, 128.0 / 255.0, 1e-12);
  EXPECT_THROW((void)plot::parse_color("ff8000"), std::invalid_argument);
  EXPECT_THROW((void)plot::parse_color("#ff80zz"), std::invalid_argument);
}

// ---- ticks ---------------------------------------------------------------------------------

TEST(TicksTest, NiceStepsAreOneTwoFive) {
  EXPECT_DOUBLE_EQ(plot::nice_step(0.2), 0.2);
  EXPECT_DOUBLE_EQ(plot::nice_step(0.23), 0.5);
  EXPECT_DOUBLE_EQ(plot::nice_step(1.1), 2.0);
  EXPECT_DOUBLE_EQ(plot::nice_step(7.0), 10.0);
  EXPECT_DOUBLE_EQ(plot::nice_step(4200.0), 5000.0);
  EXPECT_THROW((void)plot::nice_step(0.0), std::invalid_argument);
}

TEST(TicksTest, LinearTicksCoverTheRange) {
  const auto t = plot::linear_ticks(0.0, 1.0, 5.0);
  ASSERT_EQ(t.size(), 6U);
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(t[i], 0.2 * static_cast<double>(i), 1e-12);
  EXPECT_THAT(plot::linear_ticks(-3.7, 23.7, 3.0), ElementsAre(0.0, 10.0, 20.0));
  EXPECT_THAT(plot::tick_labels(plot::linear_ticks(0.0, 1.0, 2.0)),
              ElementsAre("0.0", "0.5", "1.0"));
  EXPECT_THAT(plot::tick_labels({-10.0, 0.0, 10.0}), ElementsAre("\u221210", "0", "10"));
  EXPECT_THAT(plot::tick_labels({1e6, 2e6}), ElementsAre("1e+06", "2e+06"));
  EXPECT_THROW((void)plot::linear_ticks(1.0, 1.0, 5.0), std::invalid_argument);
}

TEST(TicksTest, LogTicksAreDecadesWithTwoAndFiveWhenFew) {
  EXPECT_THAT(plot::log_ticks(10.0, 10000.0, 6.0), ElementsAre(10.0, 100.0, 1000.0, 10000.0));
  EXPECT_THAT(plot::log_ticks(20.0, 500.0, 10.0), ElementsAre(20.0, 50.0, 100.0, 200.0, 500.0));
  // Many decades, few ticks wanted: every other decade.
  const auto sparse = plot::log_ticks(1e-3, 1e5, 5.0);
  EXPECT_THAT(sparse, ElementsAre(1e-3, 1e-1, 1e1, 1e3, 1e5));
  const auto minor = plot::log_minor_ticks(10.0, 100.0, {10.0, 100.0});
  EXPECT_EQ(minor.size(), 8U);
  EXPECT_THROW((void)plot::log_ticks(0.0, 10.0, 5.0), std::invalid_argument);
}

// ---- figure contracts -------------------------------------------------------------------------

TEST(FigureTest, ValidateNamesTheBadField) {
  plot::Figure f = tone_figure();
  f.panels[0].heatmap->y.pop_back();
  EXPECT_THAT([&] { f.validate(); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("panels[0].heatmap")));
  plot::Figure g = tone_figure();
  std::swap(g.panels[0].heatmap->x[2], g.panels[0].heatmap->x[3]);
  EXPECT_THAT([&] { g.validate(); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("not strictly increasing")));
  plot::Figure h = line_figure();
  h.columns = 2;
  EXPECT_THAT([&] { h.validate(); }, ThrowsMessage<std::invalid_argument>(HasSubstr("columns")));
  plot::Figure e;
  EXPECT_THROW(e.validate(), std::invalid_argument);
  plot::Figure l = line_figure();
  l.panels[0].lines[0].y.pop_back();
  EXPECT_THAT([&] { l.validate(); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("panels[0].lines[0]")));
}

TEST(FigureTest, DecibelLimits) {
  plot::Heatmap h{.x = {0.0, 1.0}, .y = {10.0, 20.0}, .z = Eigen::MatrixXd(2, 2)};
  h.z << 1.0, 1e-3, 1e-6, 0.0;
  h.color.scale = plot::ZScale::amplitude_db;
  const Eigen::MatrixXd lv = plot::displayed_levels(h);
  EXPECT_NEAR(lv(0, 1), -60.0, 1e-9);
  EXPECT_TRUE(std::isinf(lv(1, 1)));
  h.color.db_range = 50.0;
  const plot::Heatmap* one = &h;
  plot::Range r = plot::color_limits(std::span(&one, 1));
  EXPECT_DOUBLE_EQ(r.hi, 0.0);
  EXPECT_DOUBLE_EQ(r.lo, -50.0);
  h.color.scale = plot::ZScale::power_db;
  h.color.db_range.reset();
  r = plot::color_limits(std::span(&one, 1));
  EXPECT_DOUBLE_EQ(r.hi, 0.0);
  EXPECT_DOUBLE_EQ(r.lo, -60.0);  // automatic: the 5th percentile of {0, -30, -60}
}

TEST(FigureTest, EngineOrderLinesFollowOrderTimesSpeed) {
  const std::vector<double> orders = {1.0, 2.5};
  const auto lines = plot::engine_order_lines(orders, 600.0, 6000.0);
  ASSERT_EQ(lines.size(), 2U);
  EXPECT_DOUBLE_EQ(lines[1].y[0], 25.0);
  EXPECT_DOUBLE_EQ(lines[1].y[1], 250.0);
  EXPECT_EQ(lines[1].label, "2.5\u00d7");
  EXPECT_THROW((void)plot::engine_order_lines(orders, 600.0, 600.0), std::invalid_argument);
}

// ---- layout ---------------------------------------------------------------------------------

TEST(LayoutTest, LogAxisMapsDecadesEvenly) {
  const auto L = plot::compute_layout(tone_figure(plot::AxisScale::log), 800, 500);
  const auto& p = L.panels.at(0);
  EXPECT_EQ(p.y.scale, plot::AxisScale::log);
  EXPECT_GT(p.y.lo, 0.0);
  const double y30 = p.y_to_px(30.0), y100 = p.y_to_px(100.0), y300 = p.y_to_px(300.0);
  EXPECT_NEAR(y30 - y100, (y100 - y300) * std::log10(100.0 / 30.0) / std::log10(3.0), 1e-9);
  EXPECT_NEAR(p.y_to_px(p.y.lo), p.plot.y + p.plot.h, 1e-9);
  EXPECT_NEAR(p.y_to_px(p.y.hi), p.plot.y, 1e-9);
}

TEST(LayoutTest, SideBySideSharesAxesAndColourScale) {
  plot::Panel a = tone_figure().panels[0];
  plot::Panel b = a;
  b.heatmap->z *= 0.1;  // 20 dB lower: on a shared scale it must look darker
  const plot::Figure f = plot::side_by_side(a, b, "STFT against HHT");
  const auto L = plot::compute_layout(f, 1200, 500);
  ASSERT_EQ(L.panels.size(), 2U);
  ASSERT_TRUE(L.shared_colorbar.has_value());
  EXPECT_FALSE(L.panels[0].colorbar.has_value());
  EXPECT_EQ(L.panels[0].plot.y, L.panels[1].plot.y);
  EXPECT_EQ(L.panels[0].plot.h, L.panels[1].plot.h);
  EXPECT_EQ(L.panels[0].plot.w, L.panels[1].plot.w);
  EXPECT_LT(L.panels[0].plot.x + L.panels[0].plot.w, L.panels[1].plot.x);
  EXPECT_DOUBLE_EQ(L.panels[0].y.lo, L.panels[1].y.lo);
  EXPECT_DOUBLE_EQ(L.panels[0].x.hi, L.panels[1].x.hi);
  EXPECT_TRUE(L.panels[0].y.show_labels);
  EXPECT_FALSE(L.panels[1].y.show_labels);
  EXPECT_GT(L.shared_colorbar->x, L.panels[1].plot.x + L.panels[1].plot.w);

  TempDir dir;
  const std::string out = dir / "compare.png";
  plot::render_png(f, out, 1200, 500);
  Image img(out);
  ASSERT_TRUE(img.ok());
  // The tone row: same place in both panels, the quieter one darker on the shared scale.
  const int yl = static_cast<int>(L.panels[0].y_to_px(250.0));
  const int xa = static_cast<int>(L.panels[0].plot.x + L.panels[0].plot.w / 2);
  const int xb = static_cast<int>(L.panels[1].plot.x + L.panels[1].plot.w / 2);
  EXPECT_GT(img.luma(xa, yl), img.luma(xb, yl) + 20.0);
}

TEST(LayoutTest, StackSharesTheTimeAxis) {
  std::vector<plot::Panel> panels;
  for (int k = 0; k < 4; ++k) panels.push_back(line_figure().panels[0]);
  panels[2].lines[0].y[10] = 7.0;  // one panel with a larger range
  const auto L = plot::compute_layout(plot::stacked(panels, "IMFs"), 900, 800);
  ASSERT_EQ(L.panels.size(), 4U);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(L.panels[k].plot.x, L.panels[0].plot.x);
    EXPECT_EQ(L.panels[k].plot.w, L.panels[0].plot.w);
    EXPECT_DOUBLE_EQ(L.panels[k].x.hi, L.panels[0].x.hi);
    EXPECT_EQ(L.panels[k].x.show_labels, k == 3);
    EXPECT_GE(L.panels[k].y.ticks.size(), 3U);
    if (k > 0) {
      EXPECT_GT(L.panels[k].plot.y, L.panels[k - 1].plot.y + L.panels[k - 1].plot.h);
    }
  }
  EXPECT_GT(L.panels[2].y.hi, 7.0);
  EXPECT_LT(L.panels[1].y.hi, 1.2);
}

TEST(LayoutTest, TooSmallIsRefused) {
  std::vector<plot::Panel> panels(12, line_figure().panels[0]);
  EXPECT_THAT([&] { (void)plot::compute_layout(plot::stacked(panels), 400, 200); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("too small")));
  EXPECT_THROW((void)plot::compute_layout(line_figure(), 20, 400), std::invalid_argument);
}

// ---- rendering ------------------------------------------------------------------------------

TEST(RenderTest, FontIsDejaVuSans) { EXPECT_EQ(plot::resolved_font_family(), "DejaVu Sans"); }

TEST(RenderTest, PngDecodesAtTheRequestedSize) {
  TempDir dir;
  const std::string out = dir / "tone.png";
  plot::render_png(tone_figure(), out, 640, 410);
  Image img(out);
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img.width(), 640);
  EXPECT_EQ(img.height(), 410);
  EXPECT_EQ(files_in(dir.path()), 1U);  // no temporary left beside it
}

TEST(RenderTest, PlotAreaIsNotBlank) {
  for (const auto& fig : {tone_figure(), line_figure()}) {
    const Rendered r(fig, 800, 500);
    ASSERT_TRUE(r.image->ok());
    EXPECT_GT(r.image->variance(r.layout.panels[0].plot), 100.0);
  }
}

TEST(RenderTest, ToneRowIsBrighterThanTheBackground) {
  const Rendered r(tone_figure(), 800, 500);
  ASSERT_TRUE(r.image->ok());
  const Image& img = *r.image;
  const auto& p = r.layout.panels[0];
  const int row = static_cast<int>(p.y_to_px(250.0));
  double tone = 0.0, background = 0.0;
  int n = 0;
  for (int x = static_cast<int>(p.plot.x) + 5; x < static_cast<int>(p.plot.x + p.plot.w) - 5;
       x += 7) {
    tone += img.luma(x, row);
    background += img.luma(x, static_cast<int>(p.y_to_px(100.0)));
    ++n;
  }
  tone /= n;
  background /= n;
  EXPECT_GT(tone, 180.0);       // viridis top: yellow
  EXPECT_LT(background, 80.0);  // 60 dB down: dark purple
  // Same on a log frequency axis.
  const Rendered logf(tone_figure(plot::AxisScale::log), 800, 500);
  const auto& lp = logf.layout.panels[0];
  const int xc = static_cast<int>(lp.plot.x + lp.plot.w / 2);
  EXPECT_GT(logf.image->luma(xc, static_cast<int>(lp.y_to_px(250.0))),
            logf.image->luma(xc, static_cast<int>(lp.y_to_px(60.0))) + 100.0);
}

TEST(RenderTest, TicksLandWhereTheAxisMappingSays) {
  const Rendered r(tone_figure(), 800, 500);
  ASSERT_TRUE(r.image->ok());
  const Image& img = *r.image;
  const auto& p = r.layout.panels[0];
  ASSERT_GE(p.x.ticks.size(), 3U);
  ASSERT_GE(p.y.ticks.size(), 3U);
  // Just outside the frame, half-way along the tick marks.
  const int below = static_cast<int>(p.plot.y + p.plot.h) + 3;
  for (std::size_t i = 0; i < p.x.ticks.size(); ++i) {
    const int x = static_cast<int>(std::round(p.x_to_px(p.x.ticks[i])));
    EXPECT_LT(img.luma(x, below), 110.0) << "x tick " << p.x.ticks[i];
    if (i + 1 < p.x.ticks.size()) {
      const int mid =
          static_cast<int>(0.5 * (p.x_to_px(p.x.ticks[i]) + p.x_to_px(p.x.ticks[i + 1])));
      EXPECT_GT(img.luma(mid, below), 245.0) << "between x ticks " << p.x.ticks[i];
    }
  }
  const int left = static_cast<int>(p.plot.x) - 4;
  for (std::size_t i = 0; i < p.y.ticks.size(); ++i) {
    const int y = static_cast<int>(std::round(p.y_to_px(p.y.ticks[i]))) - 1;
    EXPECT_LT(img.luma(left, y), 110.0) << "y tick " << p.y.ticks[i];
    if (i + 1 < p.y.ticks.size()) {
      const int mid =
          static_cast<int>(0.5 * (p.y_to_px(p.y.ticks[i]) + p.y_to_px(p.y.ticks[i + 1])));
      EXPECT_GT(img.luma(left, mid), 245.0) << "between y ticks " << p.y.ticks[i];
    }
  }
}

TEST(RenderTest, OverlaysAreDrawnWhereTheirDataIs) {
  plot::Panel p{.x = {.label = "speed (rpm)"}, .y = {.label = "frequency (Hz)"}};
  plot::Heatmap h{.x = {}, .y = {}, .z = Eigen::MatrixXd::Constant(50, 60, 1e-4)};
  for (int j = 0; j < 60; ++j) h.x.push_back(1000.0 + 100.0 * j);
  for (int i = 0; i < 50; ++i) h.y.push_back(4.0 * i);
  h.color = {.map = plot::ColorMap::magma, .scale = plot::ZScale::amplitude_db, .db_range = 40.0};
  h.z(0, 0) = 1.0;
  p.heatmap = h;
  const std::vector<double> orders = {2.0};
  p.lines = plot::engine_order_lines(orders, 1000.0, 6900.0);
  p.lines[0].dashed = false;
  p.lines[0].width = 3.0;
  p.markers.push_back({.x = {5000.0}, .y = {60.0}, .size = 12.0, .label = "resonance"});
  const plot::Figure fig{.panels = {p}};
  const Rendered r(fig, 800, 500);
  ASSERT_TRUE(r.image->ok());
  const Image& img = *r.image;
  const auto& pl = r.layout.panels[0];
  // On the 2x line at 3000 rpm (100 Hz): white-ish; beside it: magma black.
  const int lx = static_cast<int>(pl.x_to_px(3000.0));
  EXPECT_GT(img.luma(lx, static_cast<int>(pl.y_to_px(100.0))), 180.0);
  EXPECT_LT(img.luma(lx, static_cast<int>(pl.y_to_px(150.0))), 30.0);
  // The resonance marker is red: strong red, weak green.
  const auto c = img.rgb(static_cast<int>(pl.x_to_px(5000.0)), static_cast<int>(pl.y_to_px(60.0)));
  EXPECT_GT(c[0], 200);
  EXPECT_LT(c[1], 100);
}

TEST(RenderTest, DenseTracesKeepTheirEnvelope) {
  // 200 000 samples of a 1 kHz tone in 700 px: every column must still reach +-1.
  plot::Panel p{.x = {.label = "time (s)"}, .y = {.label = "x"}};
  plot::Line l;
  for (int i = 0; i < 200000; ++i) {
    l.x.push_back(i / 50000.0);
    l.y.push_back(std::sin(2.0 * std::numbers::pi * 1000.0 * l.x.back()));
  }
  p.lines.push_back(l);
  const plot::Figure fig{.panels = {p}};
  const Rendered r(fig, 800, 400);
  ASSERT_TRUE(r.image->ok());
  const Image& img = *r.image;
  const auto& pl = r.layout.panels[0];
  int dark_top = 0, dark_bottom = 0, cols = 0;
  for (int x = static_cast<int>(pl.plot.x) + 3; x < static_cast<int>(pl.plot.x + pl.plot.w) - 3;
       x += 5) {
    dark_top += img.luma(x, static_cast<int>(pl.y_to_px(0.97))) < 200.0 ? 1 : 0;
    dark_bottom += img.luma(x, static_cast<int>(pl.y_to_px(-0.97))) < 200.0 ? 1 : 0;
    ++cols;
  }
  EXPECT_EQ(dark_top, cols);
  EXPECT_EQ(dark_bottom, cols);
}

TEST(RenderTest, SvgIsWellFormedXml) {
  // The checker itself must reject broken documents.
  EXPECT_NE(xml_problem("<a><b></a></b>"), "");
  EXPECT_NE(xml_problem("<a x=1/>"), "");
  EXPECT_NE(xml_problem("<a/><b/>"), "");
  EXPECT_NE(xml_problem("<a>fish & chips</a>"), "");
  EXPECT_EQ(xml_problem("<?xml version=\"1.0\"?><!-- c --><a x='1'><b/>t &amp; u</a>"), "");
  TempDir dir;
  const std::string out = dir / "tone.svg";
  plot::Figure fig = tone_figure();
  fig.panels[0].lines.push_back({.x = {0.1, 0.5}, .y = {100.0, 400.0}, .label = "a & b <c>"});
  plot::render_svg(fig, out, 720, 450);
  const std::string svg = read_text(out);
  EXPECT_EQ(xml_problem(svg), "");
  EXPECT_THAT(svg, HasSubstr("<svg"));
  EXPECT_THAT(svg, HasSubstr("width=\"720"));
  EXPECT_THAT(svg, HasSubstr("<image"));  // the heat map raster
  EXPECT_EQ(files_in(dir.path()), 1U);
}

TEST(RenderTest, FailedRenderLeavesNoFile) {
  TempDir dir;
  const std::string missing = dir / "no/such/folder/out.png";
  EXPECT_THROW(plot::render_png(tone_figure(), missing, 400, 300), sift::io::Error);
  EXPECT_THROW(plot::render_svg(tone_figure(), dir / "no/out.svg", 400, 300), sift::io::Error);
  // A figure that fails validation writes nothing either.
  plot::Figure bad = tone_figure();
  bad.panels[0].heatmap->x.clear();
  EXPECT_THROW(plot::render_png(bad, dir / "bad.png", 400, 300), std::invalid_argument);
  EXPECT_THROW(plot::render_svg(bad, dir / "bad.svg", 400, 300), std::invalid_argument);
  EXPECT_EQ(files_in(dir.path()), 0U);
  // An existing picture survives a failed re-render untouched.
  const std::string keep = dir / "keep.png";
  plot::render_png(line_figure(), keep, 300, 200);
  const std::string before = read_text(keep);
  EXPECT_THROW(plot::render_png(bad, keep, 300, 200), std::invalid_argument);
  EXPECT_EQ(read_text(keep), before);
  EXPECT_EQ(files_in(dir.path()), 1U);
}

// ---- sift plot --------------------------------------------------------------------------------

void write_file(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

TEST(PlotCommandTest, SpectrogramCsvBecomesAHeatMap) {
  TempDir dir;
  // 20 frames x 5 bins, a steady peak in the 300 Hz bin.
  std::string csv = "# sift stft\ntime_s,0,100,200,300,400\n";
  for (int f = 0; f < 20; ++f) {
    csv += fmt::format("{},{},{},{},{},{}\n", 0.01 * f, 1e-3, 1e-3, 2e-3, 1.0, 1e-3);
  }
  write_file(dir / "spec.csv", csv);
  const auto r = sift::test::run_sift({"plot", dir / "spec.csv", "--png", dir / "spec.png", "--svg",
                                       dir / "spec.svg", "--width", "700", "--height", "420",
                                       "--db-range", "60", "--title", "test"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  Image img(dir / "spec.png");
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img.width(), 700);
  EXPECT_EQ(img.height(), 420);
  EXPECT_EQ(xml_problem(read_text(dir / "spec.svg")), "");
  // Find the brightest and darkest rows in the middle column of the picture: the 300 Hz row
  // is yellow (luma > 180) and 60 dB below it is dark.
  double hi = 0.0, lo = 255.0;
  for (int y = 60; y < 340; ++y) {
    hi = std::max(hi, img.luma(300, y));
    lo = std::min(lo, img.luma(300, y));
  }
  EXPECT_GT(hi, 180.0);
  EXPECT_LT(lo, 80.0);
}

TEST(PlotCommandTest, ImfStackTrackAndLines) {
  TempDir dir;
  std::string imf = "time_s,imf_1,imf_2,residue\n";
  std::string track = "time_s,freq_hz,amplitude\n";
  std::string spectrum = "freq_hz,amplitude\n";
  for (int i = 0; i < 200; ++i) {
    const double t = i / 100.0;
    imf += fmt::format("{},{},{},{}\n", t, std::sin(40.0 * t), std::sin(5.0 * t), 0.1 * t);
    track += fmt::format("{},{},{}\n", t, 50.0 + 10.0 * t, 1.0 + 0.1 * t);
    spectrum += fmt::format("{},{}\n", 2.0 * i, 1.0 / (1.0 + i));
  }
  write_file(dir / "imf.csv", imf);
  write_file(dir / "track.csv", track);
  write_file(dir / "spectrum.csv", spectrum);
  for (const char* name : {"imf", "track", "spectrum"}) {
    const auto r = sift::test::run_sift({"plot", dir / (std::string(name) + ".csv"), "--png",
                                         dir / (std::string(name) + ".png"), "--log-y"});
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.err;
    Image img(dir / (std::string(name) + ".png"));
    ASSERT_TRUE(img.ok()) << name;
    EXPECT_EQ(img.width(), 1000) << name;
  }
}

TEST(PlotCommandTest, BadInputsExitTwo) {
  TempDir dir;
  write_file(dir / "a.csv", "time_s,x\n0,1\n0.1,2\n0.2,3\n");
  auto r = sift::test::run_sift({"plot", dir / "a.csv"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--png"));
  r = sift::test::run_sift({"plot", dir / "a.csv", "--png", dir / "missing/a.png"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("does not exist"));
  r = sift::test::run_sift({"plot", dir / "a.csv", "--png", dir / "a.png", "--cmap", "jet"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("viridis"));
  write_file(dir / "b.csv", "time_s,300,200\n0,1,2\n0.1,2,3\n");  // decreasing frequencies
  r = sift::test::run_sift({"plot", dir / "b.csv", "--png", dir / "b.png"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("increasing"));
  EXPECT_FALSE(std::filesystem::exists(dir / "a.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "b.png"));
}

}  // namespace
