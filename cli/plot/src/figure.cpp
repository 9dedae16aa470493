// SPDX-License-Identifier: GPL-2.0-or-later
#include "sift/plot/figure.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace sift::plot {
namespace {

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument(fmt::format("plot::Figure: {}: {}", where, what));
}

void check_increasing(const std::vector<double>& v, const std::string& where) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) fail(where, fmt::format("value {} is {}", i, v[i]));
    if (i > 0 && !(v[i] > v[i - 1])) {
      fail(where,
           fmt::format("not strictly increasing at index {} ({} after {})", i, v[i], v[i - 1]));
    }
  }
}

void check_axis(const Axis& a, const std::string& where) {
  if (a.min && !std::isfinite(*a.min)) fail(where, "min is not finite");
  if (a.max && !std::isfinite(*a.max)) fail(where, "max is not finite");
  if (a.min && a.max && !(*a.max > *a.min)) {
    fail(where, fmt::format("max = {} must exceed min = {}", *a.max, *a.min));
  }
  if (a.scale == AxisScale::log && a.min && !(*a.min > 0.0)) {
    fail(where, fmt::format("min = {} must be > 0 on a log axis", *a.min));
  }
  if (a.scale == AxisScale::log && a.max && !(*a.max > 0.0)) {
    fail(where, fmt::format("max = {} must be > 0 on a log axis", *a.max));
  }
}

double percentile_of(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

std::string order_label(double order) {
  std::string s = fmt::format("{:g}", order);
  return s + "\u00d7";  // multiplication sign: "2x" as engineers write it
}

}  // namespace

void Figure::validate() const {
  if (panels.empty()) fail("panels", "a figure needs at least one panel");
  if (columns < 1 || columns > panels.size()) {
    fail("columns", fmt::format("columns = {} not in [1, {}]", columns, panels.size()));
  }
  if (!(font_size >= 0.0 && font_size <= 200.0)) {
    fail("font_size", fmt::format("font_size = {} not in [0, 200]", font_size));
  }
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const Panel& pan = panels[p];
    const std::string at = fmt::format("panels[{}]", p);
    check_axis(pan.x, at + ".x");
    check_axis(pan.y, at + ".y");
    if (pan.heatmap) {
      const Heatmap& h = *pan.heatmap;
      const std::string hat = at + ".heatmap";
      if (h.z.rows() == 0 || h.z.cols() == 0) fail(hat, "z is empty");
      if (static_cast<std::size_t>(h.z.cols()) != h.x.size() ||
          static_cast<std::size_t>(h.z.rows()) != h.y.size()) {
        fail(hat, fmt::format("z is {} x {} (rows = y, columns = x) but y has {} and x has {} "
                              "values",
                              h.z.rows(), h.z.cols(), h.y.size(), h.x.size()));
      }
      check_increasing(h.x, hat + ".x");
      check_increasing(h.y, hat + ".y");
      if (h.color.db_range && !(*h.color.db_range > 0.0 && std::isfinite(*h.color.db_range))) {
        fail(hat, fmt::format("db_range = {} not in (0, inf)", *h.color.db_range));
      }
      if (h.color.min && h.color.max && !(*h.color.max > *h.color.min)) {
        fail(hat, fmt::format("color max = {} must exceed min = {}", *h.color.max, *h.color.min));
      }
      if (pan.y.scale == AxisScale::log && h.y.back() <= 0.0) {
        fail(hat, "a log y axis needs some positive y values");
      }
      if (pan.x.scale == AxisScale::log && h.x.back() <= 0.0) {
        fail(hat, "a log x axis needs some positive x values");
      }
    }
    for (std::size_t i = 0; i < pan.lines.size(); ++i) {
      const Line& l = pan.lines[i];
      if (l.x.size() != l.y.size()) {
        fail(fmt::format("{}.lines[{}]", at, i),
             fmt::format("x has {} values but y has {}", l.x.size(), l.y.size()));
      }
      if (!(l.width > 0.0 && l.width <= 100.0)) {
        fail(fmt::format("{}.lines[{}]", at, i),
             fmt::format("width = {} not in (0, 100]", l.width));
      }
    }
    for (std::size_t i = 0; i < pan.markers.size(); ++i) {
      const Markers& m = pan.markers[i];
      const std::string mat = fmt::format("{}.markers[{}]", at, i);
      if (m.x.size() != m.y.size()) {
        fail(mat, fmt::format("x has {} values but y has {}", m.x.size(), m.y.size()));
      }
      if (!m.texts.empty() && m.texts.size() != m.x.size()) {
        fail(mat, fmt::format("texts has {} entries for {} points", m.texts.size(), m.x.size()));
      }
      if (!(m.size > 0.0 && m.size <= 200.0)) {
        fail(mat, fmt::format("size = {} not in (0, 200]", m.size));
      }
    }
  }
}

Figure stacked(std::vector<Panel> panels, std::string title) {
  Figure f;
  f.title = std::move(title);
  f.panels = std::move(panels);
  f.columns = 1;
  f.share_x = true;
  return f;
}

Figure side_by_side(Panel left, Panel right, std::string title) {
  Figure f;
  f.title = std::move(title);
  f.columns = 2;
  f.share_x = true;
  f.share_y = true;
  f.shared_colorbar = left.heatmap.has_value() && right.heatmap.has_value();
  f.panels.push_back(std::move(left));
  f.panels.push_back(std::move(right));
  return f;
}

std::vector<Line> engine_order_lines(std::span<const double> orders, double rpm_lo, double rpm_hi) {
  if (!(rpm_hi > rpm_lo)) {
    throw std::invalid_argument(fmt::format(
        "plot::engine_order_lines: rpm_hi = {} must exceed rpm_lo = {}", rpm_hi, rpm_lo));
  }
  std::vector<Line> lines;
  for (double k : orders) {
    if (!(k > 0.0) || !std::isfinite(k)) {
      throw std::invalid_argument(
          fmt::format("plot::engine_order_lines: order = {} not in (0, inf)", k));
    }
    lines.push_back({.x = {rpm_lo, rpm_hi},
                     .y = {k * rpm_lo / 60.0, k * rpm_hi / 60.0},
                     .color = Color{1.0, 1.0, 1.0, 0.85},
                     .width = 1.2,
                     .dashed = true,
                     .label = order_label(k)});
  }
  return lines;
}

Eigen::MatrixXd displayed_levels(const Heatmap& h) {
  switch (h.color.scale) {
    case ZScale::linear:
      return h.z;
    case ZScale::amplitude_db:
      return h.z.unaryExpr([](double v) { return 20.0 * std::log10(std::abs(v)); });
    case ZScale::power_db:
      return h.z.unaryExpr([](double v) { return 10.0 * std::log10(std::abs(v)); });
  }
  return h.z;
}

Range color_limits(std::span<const Heatmap* const> maps) {
  if (maps.empty()) return {};
  const ColorScale& cs = maps.front()->color;
  double hi = -std::numeric_limits<double>::infinity();
  double lo = std::numeric_limits<double>::infinity();
  std::vector<double> finite;
  for (const Heatmap* h : maps) {
    const Eigen::MatrixXd lv = displayed_levels(*h);
    for (Eigen::Index j = 0; j < lv.cols(); ++j) {
      for (Eigen::Index i = 0; i < lv.rows(); ++i) {
        const double v = lv(i, j);
        if (!std::isfinite(v)) continue;
        hi = std::max(hi, v);
        lo = std::min(lo, v);
        finite.push_back(v);
      }
    }
  }
  if (finite.empty()) {  // nothing to show: any range will do
    lo = 0.0;
    hi = 1.0;
  }
  if (cs.scale != ZScale::linear && !finite.empty()) {
    if (cs.db_range) {
      lo = hi - *cs.db_range;
    } else {
      constexpr double kMaxAutoRange = 120.0;
      lo = std::max(percentile_of(std::move(finite), 0.05), hi - kMaxAutoRange);
    }
  }
  if (cs.max) hi = *cs.max;
  if (cs.min) lo = *cs.min;
  if (!(hi > lo)) {  // a constant field: centre it in a unit range
    const double mid = std::isfinite(lo) ? lo : 0.0;
    lo = mid - 0.5;
    hi = mid + 0.5;
  }
  return {lo, hi};
}

}  // namespace sift::plot
