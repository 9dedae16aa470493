// SPDX-License-Identifier: GPL-2.0-or-later
// `sift plot FILE.csv|FILE.npy --png OUT | --svg OUT`: draws a saved result. The shape of the
// table decides the picture (docs/plots.md):
//   time_s,<f0>,<f1>,...          every other name a number: a heat map (frames x bins, e.g. an
//                                 STFT or a Hilbert spectrum), frequency up the y axis
//   rpm,<f0>,<f1>,...             the same with another x column (a Campbell map)
//   time_s,freq_hz,amplitude      a track: frequency over time, each other column below it
//   time_s,imf_1,...,residue      one panel per column, sharing the time axis
//   time_s,a,b,...                line plots of the columns on one panel, with a legend
// A table without a time column uses its first column as x (freq_hz,amplitude: a spectrum).
#include "sift/plot/plot.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/command.hpp"
#include "pipeline/errors.hpp"
#include "pipeline/figures.hpp"
#include "sift/io/signal.hpp"
#include "sift/plot/render.hpp"

namespace {

namespace plot = sift::plot;
using sift::cli::InputError;

struct Args {
  std::string input;
  std::string png;
  std::string svg;
  int width = 0;
  int height = 0;
  std::string title;
  std::string kind = "auto";
  std::string cmap = "viridis";
  std::string scale = "auto";
  std::optional<double> db_range;
  bool log_y = false;
  std::string xlim;
  std::string ylim;
};

/// Columns of the input with an x axis.
struct Data {
  std::string x_name;  // column name of x ("time_s", "rpm", "sample")
  std::vector<double> x;
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool parse_double(const std::string& s, double& v) {
  if (s.empty()) return false;
  const char* first = s.data();
  if (*first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, s.data() + s.size(), v);
  return ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(v);
}

bool is_x_name(const std::string& name) {
  const std::string n = lower(name);
  return n == "t" || n == "t_s" || n.rfind("time", 0) == 0;
}

/// A saved result as a table: a time column (any spacing: tracks may be irregular) or, for
/// spectra and Campbell maps, the first column is x; a single column is drawn against its index.
Data load(const std::string& path) {
  std::string ext = lower(path.size() >= 4 ? path.substr(path.size() - 4) : path);
  if (ext != ".csv" && ext != ".npy") {
    throw InputError(fmt::format("{}: sift plot reads .csv or .npy results", path));
  }
  sift::io::Table t = sift::io::read_table(path);  // NaN cells are kept and drawn grey
  if (t.rows() == 0) {
    throw InputError(fmt::format("{}: has no samples to plot (the table has no rows)", path));
  }
  Data d;
  if (t.columns.size() >= 2 || (!t.names.empty() && is_x_name(t.names.front()))) {
    d.x_name = t.names.front();
    d.x = std::move(t.columns.front());
    d.names.assign(t.names.begin() + 1, t.names.end());
    d.columns.assign(std::make_move_iterator(t.columns.begin() + 1),
                     std::make_move_iterator(t.columns.end()));
  } else {
    d.x_name = "sample";
    d.x.resize(t.rows());
    for (std::size_t i = 0; i < d.x.size(); ++i) d.x[i] = static_cast<double>(i);
    d.names = std::move(t.names);
    d.columns = std::move(t.columns);
  }
  if (d.columns.empty())
    throw InputError(fmt::format("{}: only an x column, nothing to draw", path));
  const bool any_value = std::any_of(d.columns.begin(), d.columns.end(), [](const auto& c) {
    return std::any_of(c.begin(), c.end(), [](double v) { return std::isfinite(v); });
  });
  if (!any_value) {
    throw InputError(fmt::format("{}: every value is NaN or infinite; nothing to draw", path));
  }
  return d;
}

/// "freq_hz" -> "frequency (Hz)", "time_s" -> "time (s)", "imf_3" -> "IMF 3", "a_b" -> "a b".
std::string axis_label(const std::string& name) {
  const std::string n = lower(name);
  if (n == "time_s" || n == "time" || n == "t") return "time (s)";
  if (n == "freq_hz" || n == "frequency_hz" || n == "f_hz") return "frequency (Hz)";
  if (n == "rpm" || n == "speed_rpm") return "speed (rpm)";
  if (n == "sample") return "sample";
  if (n.rfind("imf_", 0) == 0 || n.rfind("imf", 0) == 0) {
    const std::string k = name.substr(n[3] == '_' ? 4 : 3);
    return k.empty() ? "IMF" : "IMF " + k;
  }
  struct Unit {
    const char* suffix;
    const char* text;
  };
  static constexpr Unit kUnits[] = {{"_rad_s", "rad/s"}, {"_rad", "rad"},     {"_hz", "Hz"},
                                    {"_rpm", "rpm"},     {"_nm", "N\u00b7m"}, {"_db", "dB"},
                                    {"_ms", "ms"},       {"_s", "s"}};
  for (const Unit& u : kUnits) {
    const std::string suf = u.suffix;
    if (n.size() > suf.size() && n.compare(n.size() - suf.size(), suf.size(), suf) == 0) {
      std::string stem = name.substr(0, n.size() - suf.size());
      std::replace(stem.begin(), stem.end(), '_', ' ');
      return fmt::format("{} ({})", stem, u.text);
    }
  }
  std::string s = name;
  std::replace(s.begin(), s.end(), '_', ' ');
  return s;
}

enum class Kind { heatmap, track, stack, lines };

Kind detect(const Data& d) {
  double v = 0.0;
  if (d.names.size() >= 2 && std::all_of(d.names.begin(), d.names.end(),
                                         [&](const auto& n) { return parse_double(n, v); })) {
    return Kind::heatmap;
  }
  for (const auto& n : d.names) {
    if (lower(n) == "freq_hz") return Kind::track;
  }
  const bool imfs = std::any_of(d.names.begin(), d.names.end(),
                                [](const std::string& n) { return lower(n).rfind("imf", 0) == 0; });
  return imfs ? Kind::stack : Kind::lines;
}

Kind parse_kind(const std::string& k, const Data& d) {
  if (k == "auto") return detect(d);
  if (k == "heatmap") return Kind::heatmap;
  if (k == "track") return Kind::track;
  if (k == "stack") return Kind::stack;
  if (k == "lines") return Kind::lines;
  throw InputError(fmt::format("--kind '{}': choose auto, heatmap, track, stack or lines", k));
}

/// "LO:HI" with either side optional; empty text gives no limits.
void apply_limits(const std::string& text, const char* option, plot::Axis& axis) {
  if (text.empty()) return;
  const auto colon = text.find(':');
  if (colon == std::string::npos) {
    throw InputError(fmt::format("{} '{}': write LO:HI (either side may be empty)", option, text));
  }
  const std::string lo = text.substr(0, colon);
  const std::string hi = text.substr(colon + 1);
  double v = 0.0;
  if (!lo.empty()) {
    if (!parse_double(lo, v))
      throw InputError(fmt::format("{} '{}': '{}' is not a number", option, text, lo));
    axis.min = v;
  }
  if (!hi.empty()) {
    if (!parse_double(hi, v))
      throw InputError(fmt::format("{} '{}': '{}' is not a number", option, text, hi));
    axis.max = v;
  }
  if (axis.min && axis.max && !(*axis.max > *axis.min)) {
    throw InputError(fmt::format("{} '{}': LO must be below HI", option, text));
  }
}

std::optional<plot::ZScale> parse_scale(const std::string& s) {
  if (s == "auto") return std::nullopt;
  if (s == "db") return plot::ZScale::amplitude_db;
  if (s == "power-db") return plot::ZScale::power_db;
  if (s == "linear") return plot::ZScale::linear;
  throw InputError(fmt::format("--scale '{}': choose auto, db, power-db or linear", s));
}

plot::Figure build(const Args& a, const Data& d) {
  // Options are checked whatever the picture, so a typo never passes silently.
  const Kind kind = parse_kind(a.kind, d);
  const plot::ColorMap cmap = plot::parse_colormap(a.cmap);
  const std::optional<plot::ZScale> zscale = parse_scale(a.scale);
  if (d.columns.empty()) throw InputError(fmt::format("{}: no columns to plot", a.input));
  plot::Figure fig;
  fig.title = a.title;
  const plot::AxisScale ys = a.log_y ? plot::AxisScale::log : plot::AxisScale::linear;
  const plot::Axis x_axis{.label = axis_label(d.x_name)};
  switch (kind) {
    case Kind::heatmap: {
      plot::Heatmap h;
      h.x = d.x;
      for (const auto& n : d.names) {
        double f = 0.0;
        if (!parse_double(n, f)) {
          throw InputError(fmt::format(
              "{}: column '{}' is not a frequency; a heat map needs x,<f0>,<f1>,...", a.input, n));
        }
        h.y.push_back(f);
      }
      h.z.resize(static_cast<Eigen::Index>(h.y.size()), static_cast<Eigen::Index>(h.x.size()));
      double lo = 0.0;
      for (std::size_t i = 0; i < d.columns.size(); ++i) {
        for (std::size_t j = 0; j < d.x.size(); ++j) {
          const double v = d.columns[i][j];
          h.z(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = v;
          if (std::isfinite(v)) lo = std::min(lo, v);
        }
      }
      h.color.map = cmap;
      // auto: magnitudes (all >= 0) are shown in dB; signed values (already dB) as they are.
      h.color.scale =
          zscale.value_or(lo >= 0.0 ? plot::ZScale::amplitude_db : plot::ZScale::linear);
      h.color.db_range = a.db_range;
      h.color.label = h.color.scale == plot::ZScale::linear ? "value" : "level (dB)";
      plot::Panel p{.x = x_axis, .y = {.label = "frequency (Hz)", .scale = ys}};
      p.heatmap = std::move(h);
      fig.panels.push_back(std::move(p));
      break;
    }
    case Kind::track: {
      std::size_t fcol = 0;
      for (std::size_t c = 0; c < d.names.size(); ++c) {
        if (lower(d.names[c]) == "freq_hz") fcol = c;
      }
      plot::Panel top{.x = x_axis, .y = {.label = "frequency (Hz)", .scale = ys}};
      top.lines.push_back({.x = d.x, .y = d.columns[fcol], .width = 1.8});
      std::vector<plot::Panel> panels{std::move(top)};
      for (std::size_t c = 0; c < d.names.size(); ++c) {
        if (c == fcol) continue;
        plot::Panel p{.x = x_axis, .y = {.label = axis_label(d.names[c])}};
        p.lines.push_back({.x = d.x, .y = d.columns[c], .width = 1.2});
        panels.push_back(std::move(p));
      }
      fig = plot::stacked(std::move(panels), a.title);
      break;
    }
    case Kind::stack: {
      std::vector<plot::Panel> panels;
      for (std::size_t c = 0; c < d.names.size(); ++c) {
        plot::Panel p{.x = x_axis, .y = {.label = axis_label(d.names[c]), .scale = ys}};
        p.lines.push_back({.x = d.x, .y = d.columns[c], .width = 1.0});
        panels.push_back(std::move(p));
      }
      fig = plot::stacked(std::move(panels), a.title);
      break;
    }
    case Kind::lines: {
      plot::Panel p{
          .x = x_axis,
          .y = {.label = d.names.size() == 1 ? axis_label(d.names.front()) : "value", .scale = ys}};
      for (std::size_t c = 0; c < d.names.size(); ++c) {
        p.lines.push_back({.x = d.x,
                           .y = d.columns[c],
                           .label = d.names.size() > 1 ? axis_label(d.names[c]) : std::string()});
      }
      fig.panels.push_back(std::move(p));
      break;
    }
  }
  for (auto& p : fig.panels) {
    apply_limits(a.xlim, "--xlim", p.x);
    apply_limits(a.ylim, "--ylim", p.y);
  }
  return fig;
}

void run(const Args& a, const sift::cli::Globals& g) {
  if (a.png.empty() && a.svg.empty()) {
    throw InputError("sift plot: give --png FILE or --svg FILE (or both)");
  }
  // The outputs before the input: a folder that takes no file, or a picture over the memory
  // limit at the largest size the defaults may choose (1600 px high for a stack of panels).
  const double w_max = a.width > 0 ? a.width : 1000.0, h_max = a.height > 0 ? a.height : 1600.0;
  if (!a.png.empty()) sift::cli::check_picture_output(a.png, w_max, h_max, false);
  if (!a.svg.empty()) sift::cli::check_picture_output(a.svg, w_max, h_max, true);
  const Data d = load(a.input);
  const plot::Figure fig = build(a, d);
  const int w = a.width > 0 ? a.width : 1000;
  int h = a.height;
  if (h <= 0) {
    h = fig.panels.size() > 2
            ? std::clamp(static_cast<int>(140 * fig.panels.size()) + 80, 600, 1600)
            : 600;
  }
  if (!a.png.empty()) plot::render_png(fig, a.png, w, h);
  if (!a.svg.empty()) plot::render_svg(fig, a.svg, w, h);
  if (!g.quiet) {
    const std::string out = a.png.empty() ? a.svg : a.png + (a.svg.empty() ? "" : " and " + a.svg);
    fmt::print(stderr, "sift plot: wrote {} ({} x {})\n", out, w, h);
  }
}

void setup(sift::cli::Command& app, sift::cli::Globals& g) {
  auto* cmd = app.add_subcommand("plot", "Draw a saved result (CSV/NPY) as PNG or SVG");
  auto a = std::make_shared<Args>();
  cmd->add_option("FILE", a->input,
                  "Result table: time_s,<f0>,<f1>,... (heat map), time_s,freq_hz,amplitude "
                  "(track), time_s,imf_1,...,residue (stack) or any columns (lines)")
      ->required();
  cmd->add_option("--png", a->png, "Write a PNG picture here");
  cmd->add_option("--svg", a->svg, "Write an SVG picture here");
  cmd->add_option("--width", a->width, "Picture width in px (PNG) or pt (SVG); default 1000")
      ->check(sift::cli::Range(plot::kMinPictureSide, plot::kMaxPictureSide));
  cmd->add_option("--height", a->height, "Picture height; default 600, more for stacks of panels")
      ->check(sift::cli::Range(plot::kMinPictureSide, plot::kMaxPictureSide));
  cmd->add_option("--title", a->title, "Title above the figure");
  cmd->add_option("--kind", a->kind, "auto, heatmap, track, stack or lines")->capture_default_str();
  cmd->add_option("--cmap", a->cmap, "Heat-map colour map: viridis, magma or grey")
      ->capture_default_str();
  cmd->add_option("--scale", a->scale,
                  "Heat-map levels: auto (dB for magnitudes), db (20 log10), power-db "
                  "(10 log10) or linear")
      ->capture_default_str();
  cmd->add_option("--db-range", a->db_range,
                  "Show this many dB below the maximum (default: automatic)")
      ->check(sift::cli::PositiveUpTo(1000.0));
  cmd->add_flag("--log-y,--log-freq", a->log_y, "Logarithmic y axis (frequency on heat maps)");
  cmd->add_option("--xlim", a->xlim, "x range LO:HI (either side may be empty)");
  cmd->add_option("--ylim", a->ylim, "y range LO:HI (either side may be empty)");
  cmd->callback([a, &g] { run(*a, g); });
}

const sift::cli::Registrar reg{"plot", 50, &setup};

}  // namespace
