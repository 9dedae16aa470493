// SPDX-License-Identifier: GPL-2.0-or-later
// What a figure is made of: panels holding an optional heat map with line and marker
// overlays, arranged in a grid that may share axes and one colour scale. The types are plain
// aggregates, so callers build them with designated initialisers:
//
//   plot::Figure fig{.title = "STFT of accel_J2"};
//   fig.panels.push_back({.x = {.label = "time (s)"}, .y = {.label = "frequency (Hz)"},
//                         .heatmap = plot::Heatmap{.x = s.times, .y = s.freqs, .z = mag,
//                                                  .color = {.scale = plot::ZScale::amplitude_db,
//                                                            .db_range = 60.0}}});
//   plot::render_png(fig, "stft.png", 1000, 600);
//
// Nothing here reads files: the plotting layer draws what it is given (render.hpp).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "sift/plot/colormap.hpp"
#include "sift/plot/ticks.hpp"

namespace sift::plot {

/// One axis of a panel.
struct Axis {
  std::string label{};                  ///< with its unit: "frequency (Hz)"
  AxisScale scale = AxisScale::linear;  ///< log needs a positive range (non-positive data is cut)
  std::optional<double> min{};          ///< data units; default: fit the data
  std::optional<double> max{};          ///< data units; default: fit the data
};

/// How heat-map values become colours.
enum class ZScale {
  linear,        ///< values as they are
  amplitude_db,  ///< 20 log10(v): magnitudes, Hilbert amplitudes
  power_db,      ///< 10 log10(v): power, energy
};

struct ColorScale {
  ColorMap map = ColorMap::viridis;
  ZScale scale = ZScale::linear;
  /// dB scales only, (0, inf): show [max - db_range, max]. Empty = automatic: from the 5th
  /// percentile of the finite levels to the maximum, at most 120 dB.
  std::optional<double> db_range{};
  std::optional<double> min{};  ///< explicit lower limit in displayed units (dB on a dB scale)
  std::optional<double> max{};  ///< explicit upper limit in displayed units
  std::string label{};          ///< colour-bar label; default "level (dB)" or "value"
};

/// A field sampled on a grid: z(i, j) is the value at (x[j], y[i]). Rows are y, as in
/// fft::Spectrogram::bins (rows = frequency, columns = frames). Each value fills the cell
/// around its centre, whose edges lie half-way to the neighbours.
struct Heatmap {
  std::vector<double> x{};  ///< cell centres, strictly increasing, size = z.cols() >= 1
  std::vector<double> y{};  ///< cell centres, strictly increasing, size = z.rows() >= 1
  Eigen::MatrixXd z{};      ///< NaN cells are drawn in light grey
  ColorScale color{};
};

/// A polyline in data coordinates; NaN (or a non-positive value on a log axis) breaks it.
struct Line {
  std::vector<double> x{};
  std::vector<double> y{};
  std::optional<Color> color{};  ///< default: white over a heat map, else the palette in order
  double width = 1.5;            ///< px in PNG, pt in SVG
  bool dashed = false;
  /// Line plots: a legend entry. Over a heat map: written at the line's last visible point
  /// (engine orders "2x", "track").
  std::string label{};
};

/// Points drawn as circles (resonances on a Campbell map, peaks of a spectrum).
struct Markers {
  std::vector<double> x{};
  std::vector<double> y{};
  std::optional<Color> color{};      ///< default: red over a heat map, else the palette
  double size = 8.0;                 ///< diameter, px/pt
  std::string label{};               ///< legend entry
  std::vector<std::string> texts{};  ///< optional note beside each point; empty or one per point
};

struct Panel {
  std::string title{};
  Axis x{};
  Axis y{};
  std::optional<Heatmap> heatmap{};
  std::vector<Line> lines{};
  std::vector<Markers> markers{};
  bool grid = true;    ///< light grid at the major ticks (not over a heat map)
  bool legend = true;  ///< legend box when any line or marker set has a label
};

struct Figure {
  std::string title{};
  std::vector<Panel> panels{};  ///< >= 1
  std::size_t columns = 1;      ///< [1, panels]; panels fill the grid row by row
  bool share_x = false;         ///< one x range; x tick labels and label on the bottom row only
  bool share_y = false;         ///< one y range; y tick labels and label on the left column only
  /// One colour range for all heat maps and a single colour bar at the right.
  bool shared_colorbar = false;
  double font_size = 0.0;  ///< tick-label size in px/pt, [0, 200]; 0 = from the figure size

  /// Throws std::invalid_argument naming the panel and field (sizes, orders, ranges).
  void validate() const;
};

// ---- Building blocks for the commands ----

/// Panels stacked in one column sharing the x axis (IMFs, a track and its amplitude).
[[nodiscard]] Figure stacked(std::vector<Panel> panels, std::string title = {});

/// Two panels side by side sharing both axes and, when both hold heat maps, the colour scale
/// (for `sift compare`: STFT against Hilbert spectrum of one signal).
[[nodiscard]] Figure side_by_side(Panel left, Panel right, std::string title = {});

/// Engine-order lines for a Campbell map with x = speed in rpm and y = frequency in Hz:
/// f = order * rpm / 60 from rpm_lo to rpm_hi, dashed white, labelled "1x", "2.5x", ...
[[nodiscard]] std::vector<Line> engine_order_lines(std::span<const double> orders, double rpm_lo,
                                                   double rpm_hi);

// ---- What the renderer computes (exposed so that commands and tests can check it) ----

/// The displayed levels of a heat map (dB applied; -inf for zeros on a dB scale).
[[nodiscard]] Eigen::MatrixXd displayed_levels(const Heatmap& h);

/// The colour-bar limits [lo, hi] of the heat maps given (one, or all of a shared scale).
struct Range {
  double lo = 0.0;
  double hi = 1.0;
};
[[nodiscard]] Range color_limits(std::span<const Heatmap* const> maps);

}  // namespace sift::plot
