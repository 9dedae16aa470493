// SPDX-License-Identifier: GPL-2.0-or-later
// Drawing a Figure with cairo: PNG (image surface) or SVG (vector; heat maps embedded as
// images). Text uses cairo's toy API with the "DejaVu Sans" family (Debian package
// fonts-dejavu-core). Every file is written atomically: rendered into a temporary file beside
// the target and renamed into place, so a failure never leaves a partial picture.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sift/plot/figure.hpp"

namespace sift::plot {

/// The font family every text is set in.
inline constexpr const char* kFontFamily = "DejaVu Sans";

/// A rectangle in device units (px for PNG, pt for SVG), y down.
struct Rect {
  double x = 0.0;
  double y = 0.0;
  double w = 0.0;
  double h = 0.0;
};

/// One laid-out axis: its range, scale and major ticks.
struct AxisLayout {
  AxisScale scale = AxisScale::linear;
  double lo = 0.0;
  double hi = 1.0;
  std::vector<double> ticks{};
  std::vector<std::string> labels{};
  bool show_labels = true;  ///< false on inner panels of a shared axis
};

struct PanelLayout {
  Rect plot{};  ///< the data area (integer-aligned)
  AxisLayout x{};
  AxisLayout y{};
  std::optional<Rect> colorbar{};  ///< this panel's own colour bar
  AxisLayout color{};              ///< colour-bar axis (when the panel has a heat map)
  double y_label_x = 0.0;          ///< baseline x of the rotated y label, aligned per column

  /// Device x of data value v (log axes: v > 0).
  [[nodiscard]] double x_to_px(double v) const;
  /// Device y of data value v (up in data = down in device units).
  [[nodiscard]] double y_to_px(double v) const;
};

struct FigureLayout {
  double width = 0.0;
  double height = 0.0;
  double font_size = 0.0;  ///< tick-label size actually used
  std::vector<PanelLayout> panels{};
  std::optional<Rect> shared_colorbar{};
  AxisLayout shared_color{};  ///< when shared_colorbar is set
};

/// Where everything goes for a figure of width x height device units (validates `fig`).
[[nodiscard]] FigureLayout compute_layout(const Figure& fig, double width, double height);

/// Bytes rendering a width x height picture takes at most: the image (4 bytes a pixel) and the
/// heat maps' rasters; SVG rasterises heat maps at twice the resolution and embeds them again
/// as PNG data.
[[nodiscard]] double render_bytes(double width, double height, bool svg) noexcept;
/// Throws io::Error when render_bytes exceeds the memory limit (io::check_memory), naming the
/// picture's size and `path`.
void check_render_memory(const std::string& path, double width, double height, bool svg);

/// The smallest and largest side of a picture, pixels (PNG) or points (SVG). 8192 keeps the
/// largest PNG (67 Mpixel, 256 MiB) to a few seconds: cairo's PNG encoder takes 13-18 s at 16384.
inline constexpr int kMinPictureSide = 64;
inline constexpr int kMaxPictureSide = 8192;

/// Renders to PNG, width x height pixels, each in [kMinPictureSide, kMaxPictureSide]. Throws
/// std::invalid_argument for a bad figure or size, io::Error when the picture would exceed the
/// memory limit or the file cannot be written (naming the path and the reason).
void render_png(const Figure& fig, const std::string& path, int width = 1000, int height = 600);

/// Renders to SVG, width x height points, each in [kMinPictureSide, kMaxPictureSide]; same errors
/// as render_png.
void render_svg(const Figure& fig, const std::string& path, double width = 1000.0,
                double height = 600.0);

/// The family name of the font cairo actually uses for kFontFamily (from FreeType), so that
/// a missing font package is noticed instead of silently replaced.
[[nodiscard]] std::string resolved_font_family();

}  // namespace sift::plot
