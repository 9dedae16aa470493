// SPDX-License-Identifier: GPL-2.0-or-later
// --png/--svg for the analysis commands: one option group and one writer, so that every
// command draws its picture the same way (sift::plot, cli/plot/, does the drawing).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sift/fft/stft.hpp"
#include "sift/io/table.hpp"
#include "sift/plot/figure.hpp"

namespace sift::cli {

struct PlotArgs {
  std::string png;
  std::string svg;
  int width = 1000;
  int height = 600;
  std::string cmap = "viridis";
  std::optional<double> db_range;
  std::string title;
  [[nodiscard]] bool wanted() const noexcept { return !png.empty() || !svg.empty(); }
};

/// Checks the pictures' paths before long work starts: the folder takes a new file (a
/// temporary one is created and removed) and the picture fits the memory limit; io::Error
/// naming the path and the reason otherwise.
void check_plot_outputs(const PlotArgs& a);
/// The same for one picture of width x height (px for PNG, pt for SVG).
void check_picture_output(const std::string& path, double width, double height, bool svg);
/// Writes the figure to the PNG and/or SVG the options ask for (atomic writes).
void write_plot(const plot::Figure& fig, const PlotArgs& a);

/// A time x frequency heat map from a frames x bins matrix (the layout of the STFT and of the
/// Hilbert spectrum's dense view): rows of the plot are frequencies.
[[nodiscard]] plot::Heatmap time_frequency_map(const fft::RowMatrix<double>& frames_by_bins,
                                               std::vector<double> times, std::vector<double> freqs,
                                               plot::ZScale scale, const PlotArgs& a,
                                               std::string label);

/// One heat-map panel with time and frequency axes.
[[nodiscard]] plot::Panel time_frequency_panel(plot::Heatmap map, std::string title,
                                               bool log_frequency = false);

/// A stack of line panels sharing x: column 0 of the table is x (time), every other column
/// gets a panel of its own, labelled with its name (IMFs and residue, simulated channels).
[[nodiscard]] plot::Figure trace_stack(const io::TableView& t, std::string title,
                                       std::size_t max_panels = 12);

}  // namespace sift::cli
