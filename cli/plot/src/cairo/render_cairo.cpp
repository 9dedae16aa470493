// SPDX-License-Identifier: GPL-2.0-or-later
// The picture backend: layout and drawing of a Figure with cairo, built as a module of its own
// (libsift_plot_cairo.so) that sift::plot loads the first time a figure is laid out or drawn
// (src/backend.cpp), so that a program which draws nothing never loads cairo, fontconfig,
// freetype and the X11 stack beneath them (19 of the 37 libraries `sift` loaded at start-up).
//
// The layout is computed first, from measured text (so the margins fit the tick labels), then
// drawn the same way on an image (PNG) or SVG surface. Heat maps are rasterised at the device
// resolution of their data area by looking up, for every pixel centre, the cell that contains
// it: this handles log axes and uneven grids alike and never blurs cells.
#include <cairo-ft.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <fmt/core.h>
#include <fontconfig/fontconfig.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "backend.hpp"
#include "sift/plot/render.hpp"

namespace sift::plot {
namespace {

// ---- cairo handles -------------------------------------------------------------------------

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const noexcept { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const noexcept { cairo_destroy(c); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

void check_surface(cairo_surface_t* s, const std::string& what) {
  const cairo_status_t st = cairo_surface_status(s);
  if (st != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(fmt::format("plot: {}: {}", what, cairo_status_to_string(st)));
  }
}

// cairo writes PNG and SVG data through the caller's sink (the shim's AtomicFile), so that a
// failed write is reported with the OS's reason and the path, not "error while writing to output
// stream".
cairo_status_t write_sink(void* closure, const unsigned char* data, unsigned int length) {
  const auto* sink = static_cast<const detail::ByteSink*>(closure);
  return sink->write(sink->context, data, length) ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

void check_context(cairo_t* cr) {
  const cairo_status_t st = cairo_status(cr);
  if (st != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(fmt::format("plot: drawing failed: {}", cairo_status_to_string(st)));
  }
}

// cairo and fontconfig keep font caches for the life of the process, which leak checkers
// (LeakSanitizer in the asan preset) report at exit. Once the first figure is laid out, an
// exit handler releases them; at that point no cairo object of ours is alive (all are RAII).
void release_font_caches() {
  cairo_debug_reset_static_data();
  FcFini();
}

void release_font_caches_at_exit() {
  static const bool registered = std::atexit(&release_font_caches) == 0;
  static_cast<void>(registered);
}

// ---- style ---------------------------------------------------------------------------------

constexpr Color kInk{0.13, 0.13, 0.13, 1.0};
constexpr Color kFrame{0.25, 0.25, 0.25, 1.0};
constexpr Color kGrid{0.88, 0.88, 0.88, 1.0};
constexpr Color kNanCell{0.82, 0.82, 0.82, 1.0};
constexpr Color kWhite{1.0, 1.0, 1.0, 1.0};
constexpr Color kOverlayMarker{0.95, 0.22, 0.18, 1.0};

// Okabe-Ito palette: distinguishable by colour-blind readers and in print.
constexpr std::array<Color, 7> kPalette = {{
    {0.000, 0.447, 0.698, 1.0},  // blue
    {0.835, 0.369, 0.000, 1.0},  // vermillion
    {0.000, 0.620, 0.451, 1.0},  // bluish green
    {0.800, 0.475, 0.655, 1.0},  // reddish purple
    {0.902, 0.624, 0.000, 1.0},  // orange
    {0.337, 0.706, 0.914, 1.0},  // sky blue
    {0.0, 0.0, 0.0, 1.0},        // black
}};

/// Sizes derived from the tick-label font size `fs`.
struct Style {
  double fs = 12.0;      // tick labels
  double label_fs = 0;   // axis and colour-bar labels
  double title_fs = 0;   // figure title
  double ptitle_fs = 0;  // panel titles
  double pad = 0;        // outer padding
  double tick = 0;       // major tick length
  double gap = 0;        // tick-to-label and label-to-label gap
  double cb_gap = 0;     // plot-to-colour-bar gap
  double cb_w = 0;       // colour-bar width

  explicit Style(double f)
      : fs(f),
        label_fs(f * 1.1),
        title_fs(f * 1.35),
        ptitle_fs(f * 1.1),
        pad(f * 0.9),
        tick(std::max(3.0, f * 0.4)),
        gap(f * 0.35),
        cb_gap(f * 1.0),
        cb_w(f * 1.3) {}
};

/// Tick-label size from the size of one grid cell (so side-by-side figures do not shout).
double auto_font_size(double w, double h, std::size_t cols, std::size_t rows) {
  const double cw = w / std::sqrt(static_cast<double>(cols));
  const double rh = h / std::sqrt(static_cast<double>(rows));
  return std::clamp(std::min(cw / 82.0, rh / 33.0), 9.0, 16.0);
}

void set_source(cairo_t* cr, const Color& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

void set_font(cairo_t* cr, double size, bool bold = false) {
  cairo_select_font_face(cr, kFontFamily, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double text_width(cairo_t* cr, const std::string& s, double size, bool bold = false) {
  set_font(cr, size, bold);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, s.c_str(), &ext);
  return ext.x_advance;
}

enum class HAlign { left, center, right };
enum class VAlign { top, middle, bottom };

/// Cap height of the font (for centring digits and capitals).
double cap_height(cairo_t* cr, double size) {
  set_font(cr, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, "0", &ext);
  return -ext.y_bearing;
}

/// Text whose alignment box is [advance width] x [cap height], at (x, y) after rotating by
/// `angle` (radians, counter-clockwise on screen for negative values). With `halo`, a wide
/// outline in `halo_color` is drawn under the glyphs so they stay readable over a heat map.
void draw_text(cairo_t* cr, double x, double y, const std::string& s, double size, HAlign ha,
               VAlign va, const Color& color, double angle = 0.0, bool bold = false,
               const Color* halo = nullptr) {
  if (s.empty()) return;
  const double cap = cap_height(cr, size);
  set_font(cr, size, bold);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, s.c_str(), &ext);
  double dx = 0.0;
  if (ha == HAlign::center) dx = -ext.x_advance / 2.0;
  if (ha == HAlign::right) dx = -ext.x_advance;
  double dy = 0.0;  // baseline offset from the anchor
  if (va == VAlign::top) dy = cap;
  if (va == VAlign::middle) dy = cap / 2.0;
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, angle);
  cairo_move_to(cr, dx, dy);
  if (halo != nullptr) {
    cairo_text_path(cr, s.c_str());
    set_source(cr, *halo);
    cairo_set_line_width(cr, size * 0.22);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_stroke(cr);
    cairo_move_to(cr, dx, dy);
  }
  set_source(cr, color);
  cairo_show_text(cr, s.c_str());
  cairo_restore(cr);
}

// ---- data extents ------------------------------------------------------------------------

double transform(AxisScale s, double v) { return s == AxisScale::log ? std::log10(v) : v; }

bool usable(AxisScale s, double v) {
  return std::isfinite(v) && (s == AxisScale::linear || v > 0.0);
}

/// Cell edges around strictly increasing centres: half-way between neighbours (geometric
/// mean on a log axis, where non-positive centres are dropped: `first` is the first kept).
std::vector<double> cell_edges(const std::vector<double>& c, AxisScale s, std::size_t& first) {
  first = 0;
  if (s == AxisScale::log) {
    while (first < c.size() && !(c[first] > 0.0)) ++first;
  }
  const std::size_t n = c.size() - first;
  std::vector<double> e(n + 1);
  if (n == 0) return {};
  auto mid = [s](double a, double b) {
    return s == AxisScale::log ? std::sqrt(a * b) : 0.5 * (a + b);
  };
  for (std::size_t i = 1; i < n; ++i) e[i] = mid(c[first + i - 1], c[first + i]);
  if (n == 1) {
    const double v = c[first];
    if (s == AxisScale::log) {
      e[0] = v / std::sqrt(10.0);
      e[1] = v * std::sqrt(10.0);
    } else {
      const double half = v != 0.0 ? 0.5 * std::abs(v) : 0.5;
      e[0] = v - half;
      e[1] = v + half;
    }
  } else if (s == AxisScale::log) {
    e[0] = c[first] * c[first] / e[1];
    e[n] = c[first + n - 1] * c[first + n - 1] / e[n - 1];
  } else {
    e[0] = c[first] - (e[1] - c[first]);
    e[n] = c[first + n - 1] + (c[first + n - 1] - e[n - 1]);
  }
  return e;
}

struct Extent {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  [[nodiscard]] bool empty() const { return !(hi >= lo); }
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void add(const Extent& o) {
    if (!o.empty()) {
      add(o.lo);
      add(o.hi);
    }
  }
};

/// The data extent of a panel along x (`along_x`) or y; heat maps decide alone when present.
/// `padded` says whether the extent came from lines or markers (then y gets a margin).
Extent data_extent(const Panel& p, bool along_x, bool& padded) {
  const AxisScale s = along_x ? p.x.scale : p.y.scale;
  Extent e;
  padded = false;
  if (p.heatmap) {
    std::size_t first = 0;
    const auto edges = cell_edges(along_x ? p.heatmap->x : p.heatmap->y, s, first);
    if (!edges.empty()) {
      e.add(edges.front());
      e.add(edges.back());
    }
    return e;
  }
  padded = !along_x;
  for (const Line& l : p.lines) {
    for (double v : along_x ? l.x : l.y) {
      if (usable(s, v)) e.add(v);
    }
  }
  for (const Markers& m : p.markers) {
    for (double v : along_x ? m.x : m.y) {
      if (usable(s, v)) e.add(v);
    }
  }
  return e;
}

/// Final axis range from a data extent and the user's limits.
void finish_range(const Axis& a, Extent e, bool pad, double& lo, double& hi) {
  if (e.empty()) {
    e.lo = a.scale == AxisScale::log ? 1.0 : 0.0;
    e.hi = a.scale == AxisScale::log ? 10.0 : 1.0;
  }
  if (!(e.hi > e.lo)) {  // one value
    if (a.scale == AxisScale::log) {
      e.lo /= 2.0;
      e.hi *= 2.0;
    } else {
      const double half = e.lo != 0.0 ? 0.1 * std::abs(e.lo) : 0.5;
      e.lo -= half;
      e.hi += half;
    }
  } else if (pad) {
    if (a.scale == AxisScale::log) {
      const double f = std::pow(e.hi / e.lo, 0.05);
      e.lo /= f;
      e.hi *= f;
    } else {
      const double m = 0.05 * (e.hi - e.lo);
      e.lo -= m;
      e.hi += m;
    }
  }
  lo = a.min.value_or(e.lo);
  hi = a.max.value_or(e.hi);
  if (!(hi > lo)) {
    throw std::invalid_argument(fmt::format(
        "plot::Figure: axis '{}' range [{}, {}] is empty; check its min and max", a.label, lo, hi));
  }
}

// ---- ticks that fit --------------------------------------------------------------------------

/// Ticks for an axis of `length` device units, thinned until neighbouring labels no longer
/// touch. `horizontal` axes compare label widths, vertical ones label heights.
void fit_ticks(cairo_t* cr, const Style& st, AxisLayout& ax, double length, bool horizontal) {
  const double span = transform(ax.scale, ax.hi) - transform(ax.scale, ax.lo);
  auto crowded = [&](const std::vector<double>& ticks, const std::vector<std::string>& labels) {
    for (std::size_t i = 1; i < ticks.size(); ++i) {
      const double d =
          (transform(ax.scale, ticks[i]) - transform(ax.scale, ticks[i - 1])) / span * length;
      const double need =
          horizontal
              ? 0.5 * (text_width(cr, labels[i], st.fs) + text_width(cr, labels[i - 1], st.fs)) +
                    st.fs
              : st.fs * 1.6;
      if (d < need) return true;
    }
    return false;
  };
  const double base = std::max(2.0, length / (horizontal ? st.fs * 6.5 : st.fs * 4.0));
  // From the preferred density downwards until the labels fit ...
  double target = base;
  for (int attempt = 0; attempt < 10; ++attempt) {
    ax.ticks = axis_ticks(ax.scale, ax.lo, ax.hi, target);
    ax.labels = tick_labels(ax.ticks);
    if (!crowded(ax.ticks, ax.labels)) break;
    target = std::max(1.0, target * 0.7);
  }
  // ... then denser if that left fewer than three ticks and more still fit.
  for (double t = target * 1.5; ax.ticks.size() < 3 && t <= target * 8.0; t *= 1.5) {
    auto ticks = axis_ticks(ax.scale, ax.lo, ax.hi, t);
    auto labels = tick_labels(ticks);
    if (ticks.size() > ax.ticks.size() && !crowded(ticks, labels)) {
      ax.ticks = std::move(ticks);
      ax.labels = std::move(labels);
    }
  }
}

double max_label_width(cairo_t* cr, const Style& st, const AxisLayout& ax) {
  double w = 0.0;
  for (const auto& s : ax.labels) w = std::max(w, text_width(cr, s, st.fs));
  return w;
}

std::string colorbar_label(const ColorScale& cs) {
  if (!cs.label.empty()) return cs.label;
  return cs.scale == ZScale::linear ? std::string("value") : std::string("level (dB)");
}

/// Width a colour bar needs beside its panel, for a given tick labelling.
double colorbar_room(cairo_t* cr, const Style& st, const AxisLayout& ax, bool has_label) {
  return st.cb_gap + st.cb_w + st.tick + st.gap + max_label_width(cr, st, ax) +
         (has_label ? st.gap + st.label_fs * 1.2 : 0.0);
}

ContextPtr measuring_context(SurfacePtr& holder) {
  release_font_caches_at_exit();
  holder.reset(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 8, 8));
  check_surface(holder.get(), "cannot create a measuring surface");
  ContextPtr cr(cairo_create(holder.get()));
  check_context(cr.get());
  return cr;
}

/// The size of each data area when `count` of them share `total` less `margins`.
double cell_extent(double total, double margins, std::size_t count, const char* dimension,
                   const char* what) {
  const double e = std::floor((total - margins) / static_cast<double>(count));
  if (e < 24.0) {
    throw std::invalid_argument(
        fmt::format("plot::render: {} {} too small for {} {} of panels; make it larger", dimension,
                    total, count, what));
  }
  return e;
}

/// The panels' axis ranges (shared axes take the union of the panels' data) and which axes show
/// their tick labels.
void layout_ranges(const Figure& fig, std::size_t cols, std::size_t rows, FigureLayout& L) {
  const std::size_t n = fig.panels.size();
  std::vector<Extent> ex(n), ey(n);
  std::vector<bool> pad_x(n), pad_y(n);
  Extent all_x, all_y;
  bool any_pad_x = false, any_pad_y = false;
  for (std::size_t p = 0; p < n; ++p) {
    bool px = false, py = false;
    ex[p] = data_extent(fig.panels[p], true, px);
    ey[p] = data_extent(fig.panels[p], false, py);
    pad_x[p] = px;
    pad_y[p] = py;
    all_x.add(ex[p]);
    all_y.add(ey[p]);
    any_pad_x = any_pad_x || px;
    any_pad_y = any_pad_y || py;
  }
  for (std::size_t p = 0; p < n; ++p) {
    const Panel& pan = fig.panels[p];
    PanelLayout& pl = L.panels[p];
    pl.x.scale = pan.x.scale;
    pl.y.scale = pan.y.scale;
    // Shared axes: the first panel's limits, when given, apply to all.
    const Axis& ax = fig.share_x ? fig.panels.front().x : pan.x;
    const Axis& ay = fig.share_y ? fig.panels.front().y : pan.y;
    Axis xa = pan.x;
    Axis ya = pan.y;
    if (fig.share_x) {
      xa.min = ax.min;
      xa.max = ax.max;
    }
    if (fig.share_y) {
      ya.min = ay.min;
      ya.max = ay.max;
    }
    finish_range(xa, fig.share_x ? all_x : ex[p], fig.share_x ? any_pad_x : pad_x[p], pl.x.lo,
                 pl.x.hi);
    finish_range(ya, fig.share_y ? all_y : ey[p], fig.share_y ? any_pad_y : pad_y[p], pl.y.lo,
                 pl.y.hi);
    const std::size_t r = p / cols;
    const std::size_t c = p % cols;
    // A panel shows its x labels when nothing is drawn below it in a shared column.
    pl.x.show_labels = !fig.share_x || r + 1 == rows || p + cols >= n;
    pl.y.show_labels = !fig.share_y || c == 0;
  }
}

/// Room above and below each row's data areas: the heights of text rows do not depend on the
/// tick values.
struct RowMargins {
  std::vector<double> top, bottom;
};

RowMargins row_margins(const Figure& fig, const FigureLayout& L, const Style& st, std::size_t cols,
                       std::size_t rows) {
  const std::size_t n = fig.panels.size();
  const bool any_ptitle = std::any_of(fig.panels.begin(), fig.panels.end(),
                                      [](const Panel& p) { return !p.title.empty(); });
  RowMargins m{std::vector<double>(rows, 0.0), std::vector<double>(rows, 0.0)};
  for (std::size_t r = 0; r < rows; ++r) {
    m.top[r] = any_ptitle ? st.ptitle_fs * 1.7 : (r == 0 ? st.fs * 0.6 : st.fs * 0.5);
    bool labels = false, xlabel = false;
    for (std::size_t c = 0; c < cols && r * cols + c < n; ++c) {
      const std::size_t p = r * cols + c;
      labels = labels || L.panels[p].x.show_labels;
      xlabel = xlabel || (L.panels[p].x.show_labels && !fig.panels[p].x.label.empty());
    }
    m.bottom[r] =
        labels ? st.tick + st.gap + st.fs * 1.25 + (xlabel ? st.gap + st.label_fs * 1.25 : 0.0)
               : st.fs * 0.5;
  }
  return m;
}

/// The y ticks and colour-bar ticks of every panel (their widths set the horizontal margins)
/// and, for a shared colour bar, its ticks over all rows; returns the room the shared bar takes
/// on the right (0 without one).
double fit_vertical_ticks(cairo_t* cr, const Figure& fig, const Style& st, const RowMargins& m,
                          double plot_h, bool shared_bar, const Range& shared_range,
                          FigureLayout& L) {
  const std::size_t n = fig.panels.size();
  const std::size_t rows = m.top.size();
  for (std::size_t p = 0; p < n; ++p) {
    PanelLayout& pl = L.panels[p];
    fit_ticks(cr, st, pl.y, plot_h, false);
    if (fig.panels[p].heatmap) {
      const Heatmap* one = &*fig.panels[p].heatmap;
      const Range cr_range = shared_bar ? shared_range : color_limits(std::span(&one, 1));
      pl.color.lo = cr_range.lo;
      pl.color.hi = cr_range.hi;
      fit_ticks(cr, st, pl.color, plot_h, false);
    }
  }
  if (!shared_bar) return 0.0;
  L.shared_color = L.panels[0].color;
  for (const auto& pl : L.panels) {
    if (pl.color.labels.size() > 0) {
      L.shared_color = pl.color;
      break;
    }
  }
  double gaps = 0.0;  // between the rows, summed first (as the bar's height always was)
  for (std::size_t r = 0; r + 1 < rows; ++r) gaps += m.bottom[r] + m.top[r + 1];
  const double bar_h = plot_h * static_cast<double>(rows) + gaps;
  fit_ticks(cr, st, L.shared_color, bar_h, false);
  return colorbar_room(cr, st, L.shared_color, true);
}

/// Room left and right of each column's data areas, and the widest y tick label of each.
struct ColumnMargins {
  std::vector<double> left, right, label_w;
};

ColumnMargins column_margins(cairo_t* cr, const Figure& fig, const FigureLayout& L, const Style& st,
                             std::size_t cols, std::size_t rows, bool shared_bar) {
  const std::size_t n = fig.panels.size();
  ColumnMargins m{std::vector<double>(cols, 0.0), std::vector<double>(cols, 0.0),
                  std::vector<double>(cols, 0.0)};
  for (std::size_t c = 0; c < cols; ++c) {
    double lw = 0.0, rw = 0.0;
    bool ylabel = false, ylabels = false;
    for (std::size_t r = 0; r < rows && r * cols + c < n; ++r) {
      const std::size_t p = r * cols + c;
      const PanelLayout& pl = L.panels[p];
      if (pl.y.show_labels) {
        ylabels = true;
        lw = std::max(lw, max_label_width(cr, st, pl.y));
        ylabel = ylabel || !fig.panels[p].y.label.empty();
      }
      if (fig.panels[p].heatmap && !shared_bar) {
        rw = std::max(rw, colorbar_room(cr, st, pl.color, true));
      }
    }
    m.label_w[c] = lw;
    m.left[c] =
        ylabels ? st.tick + st.gap + lw + (ylabel ? st.gap + st.label_fs * 1.3 : 0.0) : st.fs * 0.9;
    // Room for half of the last x tick label, which may stick out to the right.
    m.right[c] = std::max(rw, st.fs * 1.6);
  }
  return m;
}

FigureLayout layout_with(cairo_t* cr, const Figure& fig, double width, double height) {
  fig.validate();
  const double lo = kMinPictureSide, hi = kMaxPictureSide;
  if (!(width >= lo && width <= hi && height >= lo && height <= hi)) {
    throw std::invalid_argument(fmt::format("plot::render: size {} x {} not in [{}, {}] x [{}, {}]",
                                            width, height, lo, hi, lo, hi));
  }
  FigureLayout L;
  L.width = width;
  L.height = height;
  const std::size_t n = fig.panels.size();
  const std::size_t cols = fig.columns;
  const std::size_t rows = (n + cols - 1) / cols;
  L.font_size = fig.font_size > 0.0 ? fig.font_size : auto_font_size(width, height, cols, rows);
  const Style st(L.font_size);
  L.panels.resize(n);
  layout_ranges(fig, cols, rows, L);

  // Colour scales.
  std::vector<const Heatmap*> maps;
  for (const Panel& pan : fig.panels) {
    if (pan.heatmap) maps.push_back(&*pan.heatmap);
  }
  const bool shared_bar = fig.shared_colorbar && !maps.empty();
  Range shared_range;
  if (shared_bar) shared_range = color_limits(maps);

  // Heights first (they do not depend on the ticks), then the ticks, then the widths.
  const double fig_title_h = fig.title.empty() ? 0.0 : st.title_fs * 1.5;
  const RowMargins rm = row_margins(fig, L, st, cols, rows);
  double sum_v = 2.0 * st.pad + fig_title_h;
  for (std::size_t r = 0; r < rows; ++r) sum_v += rm.top[r] + rm.bottom[r];
  const double plot_h = cell_extent(height, sum_v, rows, "height", "rows");
  const double shared_room =
      fit_vertical_ticks(cr, fig, st, rm, plot_h, shared_bar, shared_range, L);
  const ColumnMargins cm = column_margins(cr, fig, L, st, cols, rows, shared_bar);
  double sum_h = 2.0 * st.pad + shared_room;
  for (std::size_t c = 0; c < cols; ++c) sum_h += cm.left[c] + cm.right[c];
  const double plot_w = cell_extent(width, sum_h, cols, "width", "columns");

  // Place the data areas on whole device units.
  std::vector<double> col_x(cols), row_y(rows);
  double x = st.pad;
  for (std::size_t c = 0; c < cols; ++c) {
    col_x[c] = std::round(x + cm.left[c]);
    x += cm.left[c] + plot_w + cm.right[c];
  }
  double y = st.pad + fig_title_h;
  for (std::size_t r = 0; r < rows; ++r) {
    row_y[r] = std::round(y + rm.top[r]);
    y += rm.top[r] + plot_h + rm.bottom[r];
  }
  for (std::size_t p = 0; p < n; ++p) {
    PanelLayout& pl = L.panels[p];
    pl.plot = {col_x[p % cols], row_y[p / cols], plot_w, plot_h};
    pl.y_label_x = pl.plot.x - st.tick - st.gap - cm.label_w[p % cols] - st.gap;
    fit_ticks(cr, st, pl.x, plot_w, true);
    if (fig.panels[p].heatmap && !shared_bar) {
      pl.colorbar = Rect{std::round(pl.plot.x + pl.plot.w + st.cb_gap), pl.plot.y,
                         std::round(st.cb_w), pl.plot.h};
    }
  }
  if (shared_bar) {
    const PanelLayout& first = L.panels.front();
    const PanelLayout& last_row = L.panels[(rows - 1) * cols];
    const double right_edge = col_x[cols - 1] + plot_w;
    L.shared_colorbar = Rect{std::round(right_edge + st.cb_gap), first.plot.y, std::round(st.cb_w),
                             last_row.plot.y + last_row.plot.h - first.plot.y};
  }
  return L;
}

// ---- drawing -------------------------------------------------------------------------------

double axis_value(const AxisLayout& a, double origin, double length, double px, bool flip) {
  const double f = flip ? (origin + length - px) / length : (px - origin) / length;
  const double t =
      transform(a.scale, a.lo) + f * (transform(a.scale, a.hi) - transform(a.scale, a.lo));
  return a.scale == AxisScale::log ? std::pow(10.0, t) : t;
}

/// For each device pixel along an axis, the index of the heat-map cell under its centre
/// (or -1 outside the grid).
std::vector<long> pixel_cells(const AxisLayout& a, double origin, double length, int pixels,
                              double scale, const std::vector<double>& centres, bool flip) {
  std::size_t first = 0;
  const std::vector<double> edges = cell_edges(centres, a.scale, first);
  std::vector<long> idx(static_cast<std::size_t>(pixels), -1);
  if (edges.empty()) return idx;
  for (int k = 0; k < pixels; ++k) {
    const double px = origin + (static_cast<double>(k) + 0.5) / scale;
    const double v = axis_value(a, origin, length, px, flip);
    if (!(v >= edges.front() && v < edges.back())) continue;
    const auto it = std::upper_bound(edges.begin(), edges.end(), v);
    const auto cell = static_cast<long>(it - edges.begin()) - 1;
    idx[static_cast<std::size_t>(k)] = cell + static_cast<long>(first);
  }
  return idx;
}

std::uint32_t pack(const Rgb8& c) {
  return 0xFF000000U | (static_cast<std::uint32_t>(c.r) << 16) |
         (static_cast<std::uint32_t>(c.g) << 8) | static_cast<std::uint32_t>(c.b);
}

std::uint32_t pack(const Color& c) {
  return pack(Rgb8{static_cast<std::uint8_t>(std::lround(c.r * 255.0)),
                   static_cast<std::uint8_t>(std::lround(c.g * 255.0)),
                   static_cast<std::uint8_t>(std::lround(c.b * 255.0))});
}

std::size_t level_index(double v, const AxisLayout& color) {
  if (std::isnan(v)) return 0;
  const double t = (v - color.lo) / (color.hi - color.lo);
  return static_cast<std::size_t>(std::lround(std::clamp(t, 0.0, 1.0) * 255.0));
}

/// Paints an image whose pixels were filled by hand at (x, y), `scale` pixels per device unit,
/// without smoothing.
void paint_raster(cairo_t* cr, cairo_surface_t* img, double x, double y, double scale) {
  cairo_surface_mark_dirty(img);
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_scale(cr, 1.0 / scale, 1.0 / scale);
  cairo_set_source_surface(cr, img, 0.0, 0.0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_rectangle(cr, 0.0, 0.0, cairo_image_surface_get_width(img),
                  cairo_image_surface_get_height(img));
  cairo_fill(cr);
  cairo_restore(cr);
}

/// Heat map raster: `scale` device pixels per unit (2 for SVG, so the embedded image is sharp).
void draw_heatmap(cairo_t* cr, const Heatmap& h, const PanelLayout& pl, const AxisLayout& color,
                  double scale) {
  const int w = static_cast<int>(std::lround(pl.plot.w * scale));
  const int ht = static_cast<int>(std::lround(pl.plot.h * scale));
  SurfacePtr img(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, ht));
  check_surface(img.get(), "cannot create the heat-map image");
  const auto cx = pixel_cells(pl.x, pl.plot.x, pl.plot.w, w, scale, h.x, false);
  const auto cy = pixel_cells(pl.y, pl.plot.y, pl.plot.h, ht, scale, h.y, true);
  const Eigen::MatrixXd lv = displayed_levels(h);
  const auto& table = colormap_table(h.color.map);
  cairo_surface_flush(img.get());
  unsigned char* data = cairo_image_surface_get_data(img.get());
  const auto stride = static_cast<std::size_t>(cairo_image_surface_get_stride(img.get()));
  const std::uint32_t nan_px = pack(kNanCell);
  for (int r = 0; r < ht; ++r) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::size_t>(r) * stride);
    const long i = cy[static_cast<std::size_t>(r)];
    for (int c = 0; c < w; ++c) {
      const long j = cx[static_cast<std::size_t>(c)];
      if (i < 0 || j < 0) {
        row[c] = 0;  // transparent: outside the grid
        continue;
      }
      const double v = lv(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
      row[c] = std::isnan(v) ? nan_px : pack(table[level_index(v, color)]);
    }
  }
  paint_raster(cr, img.get(), pl.plot.x, pl.plot.y, scale);
}

void draw_grid(cairo_t* cr, const PanelLayout& pl) {
  cairo_save(cr);
  set_source(cr, kGrid);
  cairo_set_line_width(cr, 1.0);
  for (double t : pl.x.ticks) {
    const double px = std::round(pl.x_to_px(t)) + 0.5;
    cairo_move_to(cr, px, pl.plot.y);
    cairo_line_to(cr, px, pl.plot.y + pl.plot.h);
  }
  for (double t : pl.y.ticks) {
    const double py = std::round(pl.y_to_px(t)) - 0.5;
    cairo_move_to(cr, pl.plot.x, py);
    cairo_line_to(cr, pl.plot.x + pl.plot.w, py);
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

struct Point {
  double x = 0.0;
  double y = 0.0;
};

/// Device points of a line, split at gaps; dense monotonic data is reduced to the first,
/// lowest, highest and last point of each device column, which draws the same picture.
std::vector<std::vector<Point>> line_runs(const Line& l, const PanelLayout& pl) {
  std::vector<std::vector<Point>> runs(1);
  const bool dense = l.x.size() > static_cast<std::size_t>(4.0 * pl.plot.w) &&
                     std::is_sorted(l.x.begin(), l.x.end());
  struct Bucket {
    long col = std::numeric_limits<long>::min();
    Point first, low, high, last;
    std::size_t i_low = 0, i_high = 0;
  } b;
  auto flush = [&](std::vector<Point>& run) {
    if (b.col == std::numeric_limits<long>::min()) return;
    run.push_back(b.first);
    if (b.i_low < b.i_high) {
      run.push_back(b.low);
      run.push_back(b.high);
    } else {
      run.push_back(b.high);
      run.push_back(b.low);
    }
    run.push_back(b.last);
    b.col = std::numeric_limits<long>::min();
  };
  for (std::size_t i = 0; i < l.x.size(); ++i) {
    if (!usable(pl.x.scale, l.x[i]) || !usable(pl.y.scale, l.y[i])) {
      if (dense) flush(runs.back());
      if (!runs.back().empty()) runs.emplace_back();
      continue;
    }
    const Point p{pl.x_to_px(l.x[i]), pl.y_to_px(l.y[i])};
    if (!dense) {
      runs.back().push_back(p);
      continue;
    }
    const auto col = static_cast<long>(std::floor(p.x));
    if (col != b.col) {
      flush(runs.back());
      b.col = col;
      b.first = b.low = b.high = b.last = p;
      b.i_low = b.i_high = i;
      continue;
    }
    b.last = p;
    if (p.y > b.low.y) {  // device y grows downwards: "low" is the largest y
      b.low = p;
      b.i_low = i;
    }
    if (p.y < b.high.y) {
      b.high = p;
      b.i_high = i;
    }
  }
  if (dense) flush(runs.back());
  return runs;
}

/// The last point of a polyline that lies inside rectangle `r` (clipping segments to it).
std::optional<Point> last_visible(const std::vector<std::vector<Point>>& runs, const Rect& r) {
  std::optional<Point> best;
  auto inside = [&](const Point& p) {
    return p.x >= r.x && p.x <= r.x + r.w && p.y >= r.y && p.y <= r.y + r.h;
  };
  for (const auto& run : runs) {
    for (std::size_t i = 0; i < run.size(); ++i) {
      if (inside(run[i])) best = run[i];
      if (i == 0) continue;
      // Liang-Barsky: the far end of segment (run[i-1], run[i]) clipped to r.
      const Point a = run[i - 1];
      const Point d{run[i].x - a.x, run[i].y - a.y};
      double t0 = 0.0, t1 = 1.0;
      const std::array<double, 4> p = {-d.x, d.x, -d.y, d.y};
      const std::array<double, 4> q = {a.x - r.x, r.x + r.w - a.x, a.y - r.y, r.y + r.h - a.y};
      bool visible = true;
      for (std::size_t k = 0; k < 4 && visible; ++k) {
        if (p[k] == 0.0) {
          visible = q[k] >= 0.0;
        } else {
          const double t = q[k] / p[k];
          if (p[k] < 0.0)
            t0 = std::max(t0, t);
          else
            t1 = std::min(t1, t);
        }
      }
      if (visible && t0 <= t1) best = Point{a.x + t1 * d.x, a.y + t1 * d.y};
    }
  }
  return best;
}

void draw_lines(cairo_t* cr, const Panel& pan, const PanelLayout& pl, const Style& st,
                std::size_t& palette_next) {
  const bool over_map = pan.heatmap.has_value();
  for (const Line& l : pan.lines) {
    const Color c =
        l.color ? *l.color : (over_map ? kWhite : kPalette[palette_next++ % kPalette.size()]);
    const auto runs = line_runs(l, pl);
    cairo_save(cr);
    cairo_rectangle(cr, pl.plot.x, pl.plot.y, pl.plot.w, pl.plot.h);
    cairo_clip(cr);
    set_source(cr, c);
    cairo_set_line_width(cr, l.width);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    if (l.dashed) {
      const std::array<double, 2> dash = {4.0 * l.width + 2.0, 2.5 * l.width + 1.5};
      cairo_set_dash(cr, dash.data(), 2, 0.0);
    }
    for (const auto& run : runs) {
      if (run.size() < 2) continue;
      cairo_move_to(cr, run.front().x, run.front().y);
      for (std::size_t i = 1; i < run.size(); ++i) cairo_line_to(cr, run[i].x, run[i].y);
    }
    cairo_stroke(cr);
    cairo_restore(cr);
    if (over_map && !l.label.empty()) {
      if (const auto end = last_visible(runs, pl.plot)) {
        const double tw = text_width(cr, l.label, st.fs * 0.95);
        const bool near_right = end->x > pl.plot.x + pl.plot.w - tw - st.fs * 0.6;
        const bool near_top = end->y < pl.plot.y + st.fs * 1.6;
        const double ox = near_right ? end->x - st.fs * 0.3 : end->x + st.fs * 0.3;
        const double oy = near_top ? end->y + st.fs * 0.4 : end->y - st.fs * 0.4;
        constexpr Color halo{0.0, 0.0, 0.0, 0.55};
        draw_text(cr, ox, oy, l.label, st.fs * 0.95, near_right ? HAlign::right : HAlign::left,
                  near_top ? VAlign::top : VAlign::bottom, kWhite, 0.0, false, &halo);
      }
    }
  }
}

void marker_path(cairo_t* cr, double x, double y, double size) {
  cairo_new_sub_path(cr);
  cairo_arc(cr, x, y, size / 2.0, 0.0, 2.0 * std::numbers::pi);
}

void draw_markers(cairo_t* cr, const Panel& pan, const PanelLayout& pl, const Style& st,
                  std::size_t& palette_next) {
  const bool over_map = pan.heatmap.has_value();
  for (const Markers& m : pan.markers) {
    const Color c = m.color
                        ? *m.color
                        : (over_map ? kOverlayMarker : kPalette[palette_next++ % kPalette.size()]);
    cairo_save(cr);
    cairo_rectangle(cr, pl.plot.x, pl.plot.y, pl.plot.w, pl.plot.h);
    cairo_clip(cr);
    for (std::size_t i = 0; i < m.x.size(); ++i) {
      if (!usable(pl.x.scale, m.x[i]) || !usable(pl.y.scale, m.y[i])) continue;
      const double px = pl.x_to_px(m.x[i]);
      const double py = pl.y_to_px(m.y[i]);
      marker_path(cr, px, py, m.size);
      set_source(cr, c);
      cairo_fill_preserve(cr);
      set_source(cr, over_map ? kWhite : kInk);
      cairo_set_line_width(cr, std::max(1.0, m.size * 0.15));
      cairo_stroke(cr);
      if (!m.texts.empty() && !m.texts[i].empty()) {
        const Color halo_c = over_map ? Color{0.0, 0.0, 0.0, 0.55} : kWhite;
        const bool near_right = px > pl.plot.x + pl.plot.w * 0.8;
        draw_text(cr, near_right ? px - m.size : px + m.size, py - m.size * 0.6, m.texts[i],
                  st.fs * 0.9, near_right ? HAlign::right : HAlign::left, VAlign::bottom,
                  over_map ? kWhite : kInk, 0.0, false, &halo_c);
      }
    }
    cairo_restore(cr);
  }
}

void draw_legend(cairo_t* cr, const Panel& pan, const PanelLayout& pl, const Style& st) {
  struct Entry {
    std::string text;
    Color color;
    bool marker = false;
    bool dashed = false;
    double width = 1.5;
  };
  std::vector<Entry> entries;
  std::size_t next = 0;
  const bool over_map = pan.heatmap.has_value();
  for (const Line& l : pan.lines) {
    const Color c = l.color ? *l.color : (over_map ? kWhite : kPalette[next++ % kPalette.size()]);
    if (!over_map && !l.label.empty()) entries.push_back({l.label, c, false, l.dashed, l.width});
  }
  for (const Markers& m : pan.markers) {
    const Color c =
        m.color ? *m.color : (over_map ? kOverlayMarker : kPalette[next++ % kPalette.size()]);
    if (!m.label.empty()) entries.push_back({m.label, c, true, false, m.size});
  }
  if (entries.empty() || !pan.legend) return;
  const double fs = st.fs * 0.95;
  const double sample = fs * 2.2;
  const double line_h = fs * 1.45;
  double tw = 0.0;
  for (const auto& e : entries) tw = std::max(tw, text_width(cr, e.text, fs));
  const double bw = fs * 0.6 + sample + fs * 0.5 + tw + fs * 0.6;
  const double bh = line_h * static_cast<double>(entries.size()) + fs * 0.5;
  // The corner that hides the fewest drawn points (sampled every few device units).
  std::vector<Point> drawn;
  for (const Line& l : pan.lines) {
    for (const auto& run : line_runs(l, pl)) {
      for (std::size_t i = 0; i < run.size(); ++i) {
        drawn.push_back(run[i]);
        if (i == 0) continue;
        const double len = std::hypot(run[i].x - run[i - 1].x, run[i].y - run[i - 1].y);
        const int steps = std::min(2000, static_cast<int>(len / 3.0));
        for (int k = 1; k < steps; ++k) {
          const double f = static_cast<double>(k) / static_cast<double>(steps);
          drawn.push_back({run[i - 1].x + f * (run[i].x - run[i - 1].x),
                           run[i - 1].y + f * (run[i].y - run[i - 1].y)});
        }
      }
    }
  }
  for (const Markers& m : pan.markers) {
    for (std::size_t i = 0; i < m.x.size(); ++i) {
      if (usable(pl.x.scale, m.x[i]) && usable(pl.y.scale, m.y[i])) {
        drawn.push_back({pl.x_to_px(m.x[i]), pl.y_to_px(m.y[i])});
      }
    }
  }
  const double inset = fs * 0.5;
  const std::array<Point, 4> corners = {{
      {pl.plot.x + pl.plot.w - bw - inset, pl.plot.y + inset},
      {pl.plot.x + inset, pl.plot.y + inset},
      {pl.plot.x + pl.plot.w - bw - inset, pl.plot.y + pl.plot.h - bh - inset},
      {pl.plot.x + inset, pl.plot.y + pl.plot.h - bh - inset},
  }};
  std::size_t best = 0;
  std::size_t best_hits = std::numeric_limits<std::size_t>::max();
  for (std::size_t k = 0; k < corners.size(); ++k) {
    const auto hits =
        static_cast<std::size_t>(std::count_if(drawn.begin(), drawn.end(), [&](const Point& q) {
          return q.x >= corners[k].x - inset && q.x <= corners[k].x + bw + inset &&
                 q.y >= corners[k].y - inset && q.y <= corners[k].y + bh + inset;
        }));
    if (hits < best_hits) {
      best = k;
      best_hits = hits;
    }
  }
  const double bx = corners[best].x;
  const double by = corners[best].y;
  cairo_save(cr);
  cairo_rectangle(cr, bx, by, bw, bh);
  set_source(cr, {1.0, 1.0, 1.0, 0.88});
  cairo_fill_preserve(cr);
  set_source(cr, {0.7, 0.7, 0.7, 1.0});
  cairo_set_line_width(cr, 0.8);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const Entry& e = entries[i];
    const double cy = by + fs * 0.25 + line_h * (static_cast<double>(i) + 0.5);
    const double sx = bx + fs * 0.6;
    set_source(cr, e.color);
    if (e.marker) {
      marker_path(cr, sx + sample / 2.0, cy, std::min(e.width, fs));
      cairo_fill_preserve(cr);
      set_source(cr, over_map ? kFrame : kInk);
      cairo_set_line_width(cr, 1.0);
      cairo_stroke(cr);
    } else {
      cairo_set_line_width(cr, std::max(e.width, 1.5));
      if (e.dashed) {
        const std::array<double, 2> dash = {4.0, 2.5};
        cairo_set_dash(cr, dash.data(), 2, 0.0);
      }
      cairo_move_to(cr, sx, cy);
      cairo_line_to(cr, sx + sample, cy);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0.0);
    }
    draw_text(cr, sx + sample + fs * 0.5, cy, e.text, fs, HAlign::left, VAlign::middle, kInk);
  }
  cairo_restore(cr);
}

void draw_frame_and_ticks(cairo_t* cr, const Panel& pan, const PanelLayout& pl, const Style& st) {
  const Rect& r = pl.plot;
  cairo_save(cr);
  set_source(cr, kFrame);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, r.x - 0.5, r.y - 0.5, r.w + 1.0, r.h + 1.0);
  cairo_stroke(cr);
  // Major ticks point outwards; minor ticks on log axes are shorter.
  auto x_tick = [&](double v, double len) {
    const double px = std::round(pl.x_to_px(v)) + 0.5;
    cairo_move_to(cr, px, r.y + r.h + 0.5);
    cairo_line_to(cr, px, r.y + r.h + 0.5 + len);
  };
  auto y_tick = [&](double v, double len) {
    const double py = std::round(pl.y_to_px(v)) - 0.5;
    cairo_move_to(cr, r.x - 0.5, py);
    cairo_line_to(cr, r.x - 0.5 - len, py);
  };
  for (double t : pl.x.ticks) x_tick(t, st.tick);
  for (double t : pl.y.ticks) y_tick(t, st.tick);
  if (pl.x.scale == AxisScale::log) {
    for (double t : log_minor_ticks(pl.x.lo, pl.x.hi, pl.x.ticks)) x_tick(t, st.tick * 0.55);
  }
  if (pl.y.scale == AxisScale::log) {
    for (double t : log_minor_ticks(pl.y.lo, pl.y.hi, pl.y.ticks)) y_tick(t, st.tick * 0.55);
  }
  cairo_stroke(cr);
  cairo_restore(cr);

  double x_label_top = r.y + r.h + st.tick + st.gap;
  if (pl.x.show_labels) {
    for (std::size_t i = 0; i < pl.x.ticks.size(); ++i) {
      draw_text(cr, std::round(pl.x_to_px(pl.x.ticks[i])) + 0.5, x_label_top, pl.x.labels[i], st.fs,
                HAlign::center, VAlign::top, kInk);
    }
    if (!pan.x.label.empty()) {
      draw_text(cr, r.x + r.w / 2.0, x_label_top + st.fs * 1.25 + st.gap, pan.x.label, st.label_fs,
                HAlign::center, VAlign::top, kInk);
    }
  }
  if (pl.y.show_labels) {
    for (std::size_t i = 0; i < pl.y.ticks.size(); ++i) {
      draw_text(cr, r.x - st.tick - st.gap, std::round(pl.y_to_px(pl.y.ticks[i])) - 0.5,
                pl.y.labels[i], st.fs, HAlign::right, VAlign::middle, kInk);
    }
    if (!pan.y.label.empty()) {
      draw_text(cr, pl.y_label_x, r.y + r.h / 2.0, pan.y.label, st.label_fs, HAlign::center,
                VAlign::bottom, kInk, -std::numbers::pi / 2.0);
    }
  }
  if (!pan.title.empty()) {
    draw_text(cr, r.x + r.w / 2.0, r.y - st.ptitle_fs * 0.55, pan.title, st.ptitle_fs,
              HAlign::center, VAlign::bottom, kInk);
  }
}

void draw_colorbar(cairo_t* cr, const Rect& bar, const AxisLayout& ax, ColorMap map,
                   const std::string& label, const Style& st, double scale) {
  const int w = std::max(1, static_cast<int>(std::lround(bar.w * scale)));
  const int h = std::max(1, static_cast<int>(std::lround(bar.h * scale)));
  SurfacePtr img(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h));
  check_surface(img.get(), "cannot create the colour-bar image");
  cairo_surface_flush(img.get());
  unsigned char* data = cairo_image_surface_get_data(img.get());
  const auto stride = static_cast<std::size_t>(cairo_image_surface_get_stride(img.get()));
  const auto& table = colormap_table(map);
  for (int r = 0; r < h; ++r) {
    // Row centre -> level, with the same mapping as the heat map pixels.
    const double f = 1.0 - (static_cast<double>(r) + 0.5) / static_cast<double>(h);
    const double v = ax.lo + f * (ax.hi - ax.lo);
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::size_t>(r) * stride);
    const std::uint32_t px = pack(table[level_index(v, ax)]);
    for (int c = 0; c < w; ++c) row[c] = px;
  }
  paint_raster(cr, img.get(), bar.x, bar.y, scale);

  cairo_save(cr);
  set_source(cr, kFrame);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, bar.x - 0.5, bar.y - 0.5, bar.w + 1.0, bar.h + 1.0);
  double widest = 0.0;
  auto to_px = [&](double v) { return bar.y + bar.h - (v - ax.lo) / (ax.hi - ax.lo) * bar.h; };
  for (double t : ax.ticks) {
    const double py = std::round(to_px(t)) - 0.5;
    cairo_move_to(cr, bar.x + bar.w + 0.5, py);
    cairo_line_to(cr, bar.x + bar.w + 0.5 + st.tick, py);
  }
  cairo_stroke(cr);
  cairo_restore(cr);
  for (std::size_t i = 0; i < ax.ticks.size(); ++i) {
    widest = std::max(widest, text_width(cr, ax.labels[i], st.fs));
    draw_text(cr, bar.x + bar.w + st.tick + st.gap, std::round(to_px(ax.ticks[i])) - 0.5,
              ax.labels[i], st.fs, HAlign::left, VAlign::middle, kInk);
  }
  draw_text(cr, bar.x + bar.w + st.tick + st.gap + widest + st.gap, bar.y + bar.h / 2.0, label,
            st.label_fs, HAlign::center, VAlign::top, kInk, -std::numbers::pi / 2.0);
}

void draw_figure(cairo_t* cr, const Figure& fig, const FigureLayout& L, double raster_scale) {
  const Style st(L.font_size);
  cairo_save(cr);
  set_source(cr, kWhite);
  cairo_paint(cr);
  cairo_restore(cr);
  if (!fig.title.empty()) {
    draw_text(cr, L.width / 2.0, st.pad, fig.title, st.title_fs, HAlign::center, VAlign::top, kInk,
              0.0, true);
  }
  for (std::size_t p = 0; p < fig.panels.size(); ++p) {
    const Panel& pan = fig.panels[p];
    const PanelLayout& pl = L.panels[p];
    const AxisLayout& color = L.shared_colorbar ? L.shared_color : pl.color;
    if (pan.heatmap) {
      draw_heatmap(cr, *pan.heatmap, pl, color, raster_scale);
    } else if (pan.grid) {
      draw_grid(cr, pl);
    }
    std::size_t palette_next = 0;
    draw_lines(cr, pan, pl, st, palette_next);
    draw_markers(cr, pan, pl, st, palette_next);
    draw_frame_and_ticks(cr, pan, pl, st);
    draw_legend(cr, pan, pl, st);
    if (pl.colorbar) {
      draw_colorbar(cr, *pl.colorbar, pl.color, pan.heatmap->color.map,
                    colorbar_label(pan.heatmap->color), st, raster_scale);
    }
  }
  if (L.shared_colorbar) {
    const Heatmap* first = nullptr;
    for (const Panel& pan : fig.panels) {
      if (pan.heatmap) {
        first = &*pan.heatmap;
        break;
      }
    }
    if (first != nullptr) {  // the layout makes a shared bar only for heat maps
      draw_colorbar(cr, *L.shared_colorbar, L.shared_color, first->color.map,
                    colorbar_label(first->color), st, raster_scale);
    }
  }
  check_context(cr);
}

FigureLayout backend_layout(const Figure& fig, double width, double height) {
  SurfacePtr holder;
  ContextPtr cr = measuring_context(holder);
  return layout_with(cr.get(), fig, width, height);
}

std::string backend_png(const Figure& fig, const FigureLayout& L, int width, int height,
                        const std::string& path, const detail::ByteSink& sink) {
  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height));
  check_surface(surface.get(),
                fmt::format("{}: cannot create the {} x {} image", path, width, height));
  {
    ContextPtr cr(cairo_create(surface.get()));
    draw_figure(cr.get(), fig, L, 1.0);
  }
  cairo_surface_flush(surface.get());
  const cairo_status_t st = cairo_surface_write_to_png_stream(surface.get(), &write_sink,
                                                              const_cast<detail::ByteSink*>(&sink));
  return st == CAIRO_STATUS_SUCCESS ? std::string() : std::string(cairo_status_to_string(st));
}

std::string backend_svg(const Figure& fig, const FigureLayout& L, double width, double height,
                        const std::string& path, const detail::ByteSink& sink) {
  SurfacePtr surface(cairo_svg_surface_create_for_stream(
      &write_sink, const_cast<detail::ByteSink*>(&sink), width, height));
  check_surface(surface.get(), fmt::format("{}: cannot start the SVG", path));
  cairo_svg_surface_restrict_to_version(surface.get(), CAIRO_SVG_VERSION_1_1);
  {
    ContextPtr cr(cairo_create(surface.get()));
    draw_figure(cr.get(), fig, L, 2.0);
  }
  cairo_surface_finish(surface.get());
  const cairo_status_t st = cairo_surface_status(surface.get());
  return st == CAIRO_STATUS_SUCCESS ? std::string() : std::string(cairo_status_to_string(st));
}

std::string backend_font_family() {
  SurfacePtr holder;
  ContextPtr cr = measuring_context(holder);
  set_font(cr.get(), 12.0);
  cairo_scaled_font_t* sf = cairo_get_scaled_font(cr.get());
  if (cairo_scaled_font_get_type(sf) != CAIRO_FONT_TYPE_FT) return {};
  FT_Face face = cairo_ft_scaled_font_lock_face(sf);
  std::string family = face != nullptr && face->family_name != nullptr ? face->family_name : "";
  cairo_ft_scaled_font_unlock_face(sf);
  return family;
}

}  // namespace
}  // namespace sift::plot

extern "C" SIFT_PLOT_BACKEND_EXPORT const sift::plot::detail::Backend* sift_plot_cairo_backend() {
  static constexpr sift::plot::detail::Backend backend{
      sift::plot::detail::kBackendAbi, &sift::plot::backend_layout, &sift::plot::backend_png,
      &sift::plot::backend_svg, &sift::plot::backend_font_family};
  return &backend;
}
