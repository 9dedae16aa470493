// SPDX-License-Identifier: GPL-2.0-or-later
#include "pipeline/figures.hpp"

#include <fmt/core.h>

#include "pipeline/errors.hpp"
#include "sift/io/atomic_file.hpp"
#include "sift/io/writers.hpp"
#include "sift/plot/colormap.hpp"
#include "sift/plot/render.hpp"

namespace sift::cli {

// The folder is writable as far as check_writable can tell (root passes access() everywhere);
// creating (and removing) a temporary file beside the target proves it, or fails naming the
// path and the OS's reason (a read-only or pseudo file system such as /proc).
void check_picture_output(const std::string& path, double width, double height, bool svg) {
  io::check_writable(path);
  plot::check_render_memory(path, width, height, svg);
  io::AtomicFile probe(path);
  (void)probe.stream();
}

void check_plot_outputs(const PlotArgs& a) {
  (void)plot::parse_colormap(a.cmap);  // a bad name fails now, not after the computation
  const auto w = static_cast<double>(a.width), h = static_cast<double>(a.height);
  if (!a.png.empty()) check_picture_output(a.png, w, h, false);
  if (!a.svg.empty()) check_picture_output(a.svg, w, h, true);
}

void write_plot(const plot::Figure& fig, const PlotArgs& a) {
  if (!a.png.empty()) plot::render_png(fig, a.png, a.width, a.height);
  if (!a.svg.empty()) {
    plot::render_svg(fig, a.svg, static_cast<double>(a.width), static_cast<double>(a.height));
  }
}

plot::Heatmap time_frequency_map(const fft::RowMatrix<double>& frames_by_bins,
                                 std::vector<double> times, std::vector<double> freqs,
                                 plot::ZScale scale, const PlotArgs& a, std::string label) {
  plot::Heatmap h;
  h.x = std::move(times);
  h.y = std::move(freqs);
  h.z = frames_by_bins.transpose();
  h.color.map = plot::parse_colormap(a.cmap);
  h.color.scale = scale;
  h.color.db_range = a.db_range;
  h.color.label = std::move(label);
  return h;
}

plot::Panel time_frequency_panel(plot::Heatmap map, std::string title, bool log_frequency) {
  plot::Panel p;
  p.title = std::move(title);
  p.x.label = "time (s)";
  p.y.label = "frequency (Hz)";
  if (log_frequency) p.y.scale = plot::AxisScale::log;
  p.heatmap = std::move(map);
  return p;
}

plot::Figure trace_stack(const io::TableView& t, std::string title, std::size_t max_panels) {
  if (t.columns.size() < 2) throw InputError("nothing to draw: the result has no value column");
  std::vector<plot::Panel> panels;
  const std::size_t n = std::min(t.columns.size() - 1, max_panels);
  for (std::size_t c = 1; c <= n; ++c) {
    plot::Panel p;
    p.x.label = t.names.front() == "time_s" ? "time (s)" : t.names.front();
    p.y.label = t.names[c];
    p.lines.push_back({.x = std::vector<double>(t.columns.front().begin(), t.columns.front().end()),
                       .y = std::vector<double>(t.columns[c].begin(), t.columns[c].end())});
    p.legend = false;
    panels.push_back(std::move(p));
  }
  return plot::stacked(std::move(panels), std::move(title));
}

}  // namespace sift::cli
