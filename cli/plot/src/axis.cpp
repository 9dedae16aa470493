// SPDX-License-Identifier: GPL-2.0-or-later
// Data to device coordinates on a laid-out axis: used by sift::plot's callers (overlays placed
// on a laid-out figure) and by the cairo backend that draws it, so compiled into both.
#include <cmath>

#include "sift/plot/render.hpp"

namespace sift::plot {
namespace {

double transform(AxisScale s, double v) { return s == AxisScale::log ? std::log10(v) : v; }

double axis_px(const AxisLayout& a, double origin, double length, double v, bool flip) {
  const double t0 = transform(a.scale, a.lo);
  const double t1 = transform(a.scale, a.hi);
  const double f = (transform(a.scale, v) - t0) / (t1 - t0);
  return flip ? origin + length - f * length : origin + f * length;
}

}  // namespace

double PanelLayout::x_to_px(double v) const { return axis_px(x, plot.x, plot.w, v, false); }

double PanelLayout::y_to_px(double v) const { return axis_px(y, plot.y, plot.h, v, true); }

}  // namespace sift::plot
