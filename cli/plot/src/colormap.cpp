// SPDX-License-Identifier: GPL-2.0-or-later
#include "sift/plot/colormap.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sift::plot {
namespace {

// Nine evenly spaced anchor colours of each map (t = 0, 1/8, ..., 1), as published for
// matplotlib's viridis and magma (viridisLite's viridis(9) / magma(9)).
constexpr std::array<std::uint32_t, 9> kViridisAnchors = {
    0x440154, 0x472D7B, 0x3B528B, 0x2C728E, 0x21908C, 0x27AD81, 0x5DC863, 0xAADC32, 0xFDE725};
constexpr std::array<std::uint32_t, 9> kMagmaAnchors = {
    0x000004, 0x1D1147, 0x51127C, 0x822681, 0xB63679, 0xE65164, 0xFB8861, 0xFEC287, 0xFCFDBF};

// D65 white point.
constexpr double kXn = 0.95047;
constexpr double kYn = 1.0;
constexpr double kZn = 1.08883;

double to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
double to_gamma(double c) {
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}
double lab_f(double t) {
  constexpr double d = 6.0 / 29.0;
  return t > d * d * d ? std::cbrt(t) : t / (3.0 * d * d) + 4.0 / 29.0;
}
double lab_finv(double t) {
  constexpr double d = 6.0 / 29.0;
  return t > d ? t * t * t : 3.0 * d * d * (t - 4.0 / 29.0);
}

Color from_hex(std::uint32_t v) {
  return {static_cast<double>((v >> 16) & 0xFFU) / 255.0,
          static_cast<double>((v >> 8) & 0xFFU) / 255.0, static_cast<double>(v & 0xFFU) / 255.0,
          1.0};
}

std::uint8_t to_byte(double c) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0));
}

std::array<Rgb8, 256> build_from_anchors(const std::array<std::uint32_t, 9>& anchors) {
  std::array<Lab, 9> lab{};
  for (std::size_t i = 0; i < anchors.size(); ++i) lab[i] = srgb_to_lab(from_hex(anchors[i]));
  std::array<Rgb8, 256> table{};
  for (std::size_t k = 0; k < table.size(); ++k) {
    const double pos = static_cast<double>(k) / 255.0 * 8.0;  // in anchor intervals
    const auto seg = std::min<std::size_t>(static_cast<std::size_t>(pos), 7);
    const double f = pos - static_cast<double>(seg);
    const Lab& p = lab[seg];
    const Lab& q = lab[seg + 1];
    const Color c =
        lab_to_srgb({p.l + f * (q.l - p.l), p.a + f * (q.a - p.a), p.b + f * (q.b - p.b)});
    table[k] = {to_byte(c.r), to_byte(c.g), to_byte(c.b)};
  }
  return table;
}

// Grey with lightness L* rising linearly from 0 to 100, so equal steps in value look equal.
std::array<Rgb8, 256> build_grey() {
  std::array<Rgb8, 256> table{};
  for (std::size_t k = 0; k < table.size(); ++k) {
    const Color c = lab_to_srgb({100.0 * static_cast<double>(k) / 255.0, 0.0, 0.0});
    const std::uint8_t v = to_byte(c.g);
    table[k] = {v, v, v};
  }
  return table;
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

Lab srgb_to_lab(const Color& c) noexcept {
  const double r = to_linear(c.r);
  const double g = to_linear(c.g);
  const double b = to_linear(c.b);
  const double x = 0.4124564 * r + 0.3575761 * g + 0.1804375 * b;
  const double y = 0.2126729 * r + 0.7151522 * g + 0.0721750 * b;
  const double z = 0.0193339 * r + 0.1191920 * g + 0.9503041 * b;
  const double fx = lab_f(x / kXn);
  const double fy = lab_f(y / kYn);
  const double fz = lab_f(z / kZn);
  return {116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)};
}

Color lab_to_srgb(const Lab& lab) noexcept {
  const double fy = (lab.l + 16.0) / 116.0;
  const double fx = fy + lab.a / 500.0;
  const double fz = fy - lab.b / 200.0;
  const double x = kXn * lab_finv(fx);
  const double y = kYn * lab_finv(fy);
  const double z = kZn * lab_finv(fz);
  const double r = 3.2404542 * x - 1.5371385 * y - 0.4985314 * z;
  const double g = -0.9692660 * x + 1.8760108 * y + 0.0415560 * z;
  const double b = 0.0556434 * x - 0.2040259 * y + 1.0572252 * z;
  return {std::clamp(to_gamma(std::max(r, 0.0)), 0.0, 1.0),
          std::clamp(to_gamma(std::max(g, 0.0)), 0.0, 1.0),
          std::clamp(to_gamma(std::max(b, 0.0)), 0.0, 1.0), 1.0};
}

Color parse_color(std::string_view hex) {
  const bool ok_len = hex.size() == 7 || hex.size() == 9;
  if (!ok_len || hex[0] != '#') {
    throw std::invalid_argument(
        fmt::format("plot::parse_color: '{}' is not #rrggbb or #rrggbbaa", hex));
  }
  std::array<double, 4> ch = {0.0, 0.0, 0.0, 1.0};
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
    const int hi = hex_digit(hex[i + 1]);
    const int lo = i + 2 < hex.size() ? hex_digit(hex[i + 2]) : -1;
    if (hi < 0 || lo < 0) {
      throw std::invalid_argument(
          fmt::format("plot::parse_color: '{}' has a character that is not hexadecimal", hex));
    }
    ch[i / 2] = static_cast<double>(hi * 16 + lo) / 255.0;
  }
  return {ch[0], ch[1], ch[2], ch[3]};
}

ColorMap parse_colormap(std::string_view name) {
  if (name == "viridis") return ColorMap::viridis;
  if (name == "magma") return ColorMap::magma;
  if (name == "grey" || name == "gray") return ColorMap::grey;
  throw std::invalid_argument(
      fmt::format("plot: colour map '{}' unknown; choose viridis, magma or grey", name));
}

std::string_view colormap_name(ColorMap map) noexcept {
  switch (map) {
    case ColorMap::viridis:
      return "viridis";
    case ColorMap::magma:
      return "magma";
    case ColorMap::grey:
      return "grey";
  }
  return "viridis";
}

const std::array<Rgb8, 256>& colormap_table(ColorMap map) {
  static const std::array<Rgb8, 256> viridis = build_from_anchors(kViridisAnchors);
  static const std::array<Rgb8, 256> magma = build_from_anchors(kMagmaAnchors);
  static const std::array<Rgb8, 256> grey = build_grey();
  switch (map) {
    case ColorMap::magma:
      return magma;
    case ColorMap::grey:
      return grey;
    case ColorMap::viridis:
      break;
  }
  return viridis;
}

Color colormap_color(ColorMap map, double t) {
  const auto& table = colormap_table(map);
  const double u = std::isnan(t) ? 0.0 : std::clamp(t, 0.0, 1.0);
  const auto k = static_cast<std::size_t>(std::lround(u * 255.0));
  return {table[k].r / 255.0, table[k].g / 255.0, table[k].b / 255.0, 1.0};
}

}  // namespace sift::plot
