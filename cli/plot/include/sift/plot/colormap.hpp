// SPDX-License-Identifier: GPL-2.0-or-later
// Colour maps for heat maps: viridis and magma (perceptually uniform, readable in grey and by
// colour-blind viewers) and grey. Each is a 256-entry table built once from nine published
// anchor colours (van der Walt & Smith's matplotlib maps, as listed by R's viridisLite) by
// piecewise-linear interpolation in CIELAB, so that lightness stays monotonic between anchors.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace sift::plot {

/// An sRGB colour with alpha, each channel in [0, 1].
struct Color {
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;
  double a = 1.0;
};

/// Parses "#rrggbb" or "#rrggbbaa"; throws std::invalid_argument otherwise.
[[nodiscard]] Color parse_color(std::string_view hex);

enum class ColorMap { viridis, magma, grey };

/// "viridis", "magma", "grey" (also "gray"); throws std::invalid_argument naming the choices.
[[nodiscard]] ColorMap parse_colormap(std::string_view name);
[[nodiscard]] std::string_view colormap_name(ColorMap map) noexcept;

/// One table entry: 8-bit sRGB.
struct Rgb8 {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
};

/// The 256-entry table of `map`, index 0 = lowest value.
[[nodiscard]] const std::array<Rgb8, 256>& colormap_table(ColorMap map);

/// The colour at t in [0, 1] (clamped; NaN gives the lowest colour).
[[nodiscard]] Color colormap_color(ColorMap map, double t);

/// CIE 1976 L*a*b* (D65) of an sRGB colour; exposed for tests of perceptual uniformity.
struct Lab {
  double l = 0.0;
  double a = 0.0;
  double b = 0.0;
};
[[nodiscard]] Lab srgb_to_lab(const Color& c) noexcept;
[[nodiscard]] Color lab_to_srgb(const Lab& lab) noexcept;

}  // namespace sift::plot
