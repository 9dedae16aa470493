// SPDX-License-Identifier: GPL-2.0-or-later
// `sift hht IN`: the Hilbert spectrum of one channel (EMD family + instantaneous frequency),
// written as a time x frequency map in the layout of `sift stft`: a header time_s,<f0>,<f1>,...
// (bin centres, Hz) and one row per time step. With --rpm-column the map is the engine-order
// view instead: rpm,<order0>,<order1>,... with one row per rpm bin. Scaling:
// docs/conventions-hht.md.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/command.hpp"
#include "app/option_groups.hpp"
#include "pipeline/budget.hpp"
#include "pipeline/decompose.hpp"
#include "pipeline/errors.hpp"
#include "pipeline/figures.hpp"
#include "pipeline/inputs.hpp"
#include "sift/io/quote.hpp"
#include "sift/io/writers.hpp"

namespace {

namespace hht = sift::hht;
using sift::cli::InputError;

struct Args {
  sift::cli::InputArgs in;
  sift::cli::EmdArgs emd;
  sift::cli::SpectrumArgs spectrum;
  sift::cli::SmoothArgs smooth;
  bool rpm_manifest = false;
  std::string view;  // time | orders; empty: orders when a shaft speed is given
  double order_max = 20.0;
  std::size_t order_bins = 200;
  std::size_t rpm_bins = 50;
  std::string output;
  sift::cli::PlotArgs plot;
};

// A map (rows x columns) as a Table: first column `axis_name` = axis, then one column per
// centre named by its value.
sift::io::Table map_table(const std::string& axis_name, const std::vector<double>& axis,
                          const std::vector<double>& centres,
                          const sift::fft::RowMatrix<double>& m) {
  sift::io::Table t;
  t.names.push_back(axis_name);
  t.columns.push_back(axis);
  for (std::size_t b = 0; b < centres.size(); ++b) {
    t.names.push_back(fmt::format("{:.10g}", centres[b]));
    std::vector<double> col(axis.size());
    for (std::size_t r = 0; r < axis.size(); ++r) {
      col[r] = m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(b));
    }
    t.columns.push_back(std::move(col));
  }
  return t;
}

// The rpm track from the simulator's manifest beside the trace (`<IN>.manifest.json`, written
// by `sift simulate`): its "rpm_track" names a column of the trace, or describes a constant
// speed {"mode": "constant", "rpm"} or a ramp {"mode": "ramp", "rpm_start", "rpm_end",
// "t_start_s", "t_end_s"} (held at the end values outside [t_start_s, t_end_s]).
std::vector<double> rpm_from_manifest(const std::string& trace, const sift::io::Signal& sig,
                                      const sift::io::Channel& ch) {
  const std::string path = trace + ".manifest.json";
  std::ifstream in(path);
  if (!in) throw InputError(path + ": no manifest beside the trace (--rpm-from-manifest)");
  nlohmann::json m;
  try {
    m = nlohmann::json::parse(in);
    // The manifest must describe this trace: simulate records the rows and the rate it wrote.
    const auto rows = m.at("rows").get<double>();
    const auto rate = m.at("sample_rate").get<double>();
    if (rows != static_cast<double>(sig.frames()) ||
        !(std::abs(rate - ch.sample_rate) <= 1e-9 * ch.sample_rate)) {
      throw InputError(fmt::format(
          "{}: describes {} ({:g} samples at {:g} Hz), not {} ({} samples at {:g} Hz); give the "
          "manifest `sift simulate` wrote beside this trace, or --rpm-column",
          path, sift::io::quoted(m.value("trace", std::string("another trace"))), rows, rate, trace,
          sig.frames(), ch.sample_rate));
    }
    const auto& track = m.at("rpm_track");
    if (track.contains("column") && track["column"].is_string()) {
      return sift::io::select_channel(sig, track["column"].get<std::string>()).samples;
    }
    const std::string mode = track.at("mode").get<std::string>();
    std::vector<double> rpm(ch.samples.size());
    const double t0 = ch.start_time.value_or(0.0);
    for (std::size_t i = 0; i < rpm.size(); ++i) {
      const double t = t0 + static_cast<double>(i) / ch.sample_rate;
      if (mode == "constant") {
        rpm[i] = track.at("rpm").get<double>();
      } else if (mode == "ramp") {
        const double ta = track.at("t_start_s").get<double>(),
                     tb = track.at("t_end_s").get<double>();
        const double u = tb > ta ? std::clamp((t - ta) / (tb - ta), 0.0, 1.0) : 1.0;
        rpm[i] =
            (1.0 - u) * track.at("rpm_start").get<double>() + u * track.at("rpm_end").get<double>();
      } else {
        throw InputError(path + ": rpm_track mode '" + mode + "' is neither ramp nor constant");
      }
    }
    return rpm;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not a sift manifest (" + e.what() + ")");
  }
}

void summary_line(const hht::HilbertSpectrum& s, std::size_t imfs, bool blockwise,
                  const sift::cli::Globals& g) {
  if (g.quiet) return;
  fmt::print(stderr, "hht: {} IMFs{}, {} time steps of {} samples, {} bins ({} .. {} Hz)\n", imfs,
             blockwise ? " per block" : "", s.steps(), s.decimation, s.grid.bins, s.grid.fmin,
             s.grid.fmax);
}

// The time x frequency map: the table and the picture.
void write_time_view(const sift::cli::Command* cmd, const Args& a, const sift::cli::Globals& g,
                     const hht::HilbertSpectrum& spectrum, std::size_t imfs,
                     const std::string& channel, std::optional<double> start) {
  namespace plot = sift::plot;
  const bool energy = a.spectrum.value != "amplitude";
  const plot::ZScale zscale = energy ? plot::ZScale::power_db : plot::ZScale::amplitude_db;
  const std::string zlabel = energy ? "energy (dB)" : "amplitude (dB)";
  std::vector<double> times = spectrum.times;
  for (double& t : times) t += start.value_or(0.0);
  const auto m = sift::cli::smoothed(spectrum.dense(), a.smooth);
  if (!a.output.empty()) {
    sift::io::write_table(a.output, map_table("time_s", times, spectrum.grid.centres(), m),
                          sift::cli::provenance(cmd, g));
  }
  if (a.plot.wanted()) {
    plot::Panel p = sift::cli::time_frequency_panel(
        sift::cli::time_frequency_map(m, times, spectrum.grid.centres(), zscale, a.plot, zlabel),
        fmt::format("{}, {} IMFs, IF by {}", a.emd.method, imfs, a.spectrum.if_method),
        a.spectrum.log);
    sift::cli::write_plot(
        {.title = a.plot.title.empty() ? "Hilbert spectrum of " + channel : a.plot.title,
         .panels = {std::move(p)}},
        a.plot);
  }
}

// The time view without a shaft speed: block-wise for a long signal (spectrum_run).
void run_time_view(const sift::cli::Command* cmd, const Args& a, const sift::cli::Globals& g) {
  const auto r = sift::cli::spectrum_run(a.in, a.emd, a.spectrum, g, 4.0);
  write_time_view(cmd, a, g, r.spectrum, r.imfs, r.channel, r.start_time);
  summary_line(r.spectrum, r.imfs, r.blockwise, g);
}

void run(const sift::cli::Command* cmd, const Args& a, const sift::cli::Globals& g) {
  if (a.output.empty() && !a.plot.wanted()) {
    throw InputError("nothing to write: give -o spectrum.csv|.npy and/or --png/--svg");
  }
  if (!a.output.empty()) sift::io::check_writable(a.output);
  sift::cli::check_plot_outputs(a.plot);
  namespace plot = sift::plot;
  const bool energy = a.spectrum.value != "amplitude";
  const plot::ZScale zscale = energy ? plot::ZScale::power_db : plot::ZScale::amplitude_db;
  const std::string zlabel = energy ? "energy (dB)" : "amplitude (dB)";
  if (!a.rpm_manifest && a.emd.rpm_column.empty() && a.view != "orders") {
    run_time_view(cmd, a, g);
    return;
  }
  sift::io::ReadOptions ro;
  ro.sample_rate = a.in.sample_rate;
  ro.allow_nonfinite = a.in.allow_nonfinite;
  const sift::io::Signal sig = sift::io::read_signal(a.in.path, ro);
  const sift::io::Channel ch = sift::io::select_channel(sig, a.in.channel);
  // The shaft speed, for order masks and the engine-order view.
  std::vector<double> rpm;
  if (a.rpm_manifest) {
    rpm = rpm_from_manifest(a.in.path, sig, ch);
  } else if (!a.emd.rpm_column.empty()) {
    rpm = sift::cli::shaft_speed(a.emd, sig, ch);
  }
  if (a.view == "orders" && rpm.empty()) {
    throw InputError(
        "--view orders needs the shaft speed: --rpm-column NAME or --rpm-from-manifest");
  }
  const bool orders_view = a.view == "orders" || (a.view.empty() && !rpm.empty());
  if (orders_view) {
    // The rpm x order map, its smoothing, the table and the picture.
    sift::cli::check_table_memory(
        static_cast<double>(a.rpm_bins), static_cast<double>(a.order_bins), 4.0,
        fmt::format("the engine-order map (--rpm-bins {} x --order-bins {})", a.rpm_bins,
                    a.order_bins),
        "give fewer --rpm-bins or --order-bins");
  }
  // Refuses a forced --block: the shaft speed is read whole.
  (void)sift::cli::block_plan(ch.samples.size(), ch.sample_rate, a.emd, a.spectrum,
                              "the shaft speed (--rpm-column, --rpm-from-manifest)");
  // The time view's dense map, its smoothing, the table and the picture.
  const auto r = sift::cli::run_hht(ch, a.emd, a.spectrum, g, rpm, orders_view ? 0.0 : 4.0);
  const sift::io::Provenance prov = sift::cli::provenance(cmd, g);

  if (orders_view) {
    hht::OrderSpectrumOptions oo;
    oo.orders = {0.0, a.order_max, a.order_bins, hht::FrequencyScale::linear};
    oo.rpm_bins = a.rpm_bins;
    oo.value = r.spectrum.value;
    oo.exclude = a.spectrum.keep_unreliable ? std::uint8_t{0} : hht::kUnreliable;
    const auto o = hht::order_spectrum(r.instantaneous, rpm, oo);
    const auto m = sift::cli::smoothed(o.values, a.smooth);
    if (!a.output.empty()) {
      sift::io::write_table(a.output, map_table("rpm", o.rpm, o.orders, m), prov);
    }
    if (a.plot.wanted()) {
      plot::Panel p = sift::cli::time_frequency_panel(
          sift::cli::time_frequency_map(m, o.rpm, o.orders, zscale, a.plot, zlabel), "");
      p.x.label = "speed (rpm)";
      p.y.label = "engine order";
      sift::cli::write_plot(
          {.title = a.plot.title.empty() ? "Hilbert spectrum, engine orders of " + ch.name
                                         : a.plot.title,
           .panels = {std::move(p)}},
          a.plot);
    }
  } else {
    write_time_view(cmd, a, g, r.spectrum, r.decomposition.size(), ch.name, ch.start_time);
    return;
  }
  summary_line(r.spectrum, r.decomposition.size(), false, g);
}

void setup(sift::cli::Command& app, sift::cli::Globals& g) {
  auto* cmd = app.add_subcommand(
      "hht", "Hilbert spectrum: EMD + instantaneous frequency on a time x frequency grid");
  auto a = std::make_shared<Args>();
  sift::cli::add_input_options(cmd, a->in);
  sift::cli::add_emd_options(cmd, a->emd);
  sift::cli::add_spectrum_options(cmd, a->spectrum);
  sift::cli::add_smooth_options(cmd, a->smooth, "time steps (rpm bins)", "frequency (order) bins");
  cmd->add_flag("--rpm-from-manifest", a->rpm_manifest,
                "The shaft speed from IN.manifest.json (sift simulate) instead of --rpm-column")
      ->excludes("--rpm-column");
  cmd->add_option("--view", a->view,
                  "time (time x frequency) or orders (rpm x engine order); default: orders when "
                  "a shaft speed is given (--rpm-column, --rpm-from-manifest), time otherwise")
      ->check(sift::cli::IsMember({"time", "orders"}));
  cmd->add_option("--order-max", a->order_max, "Engine-order view: highest order")
      ->check(sift::cli::PositiveUpTo(1000.0));
  cmd->add_option("--order-bins", a->order_bins, "Engine-order view: order bins")
      ->check(sift::cli::Range(std::size_t{1}, sift::cli::kMaxBins));
  cmd->add_option("--rpm-bins", a->rpm_bins, "Engine-order view: rpm bins")
      ->check(sift::cli::Range(std::size_t{1}, sift::cli::kMaxBins));
  cmd->add_option("-o,--output", a->output, "spectrum.csv | spectrum.npy");
  sift::cli::add_plot_options(cmd, a->plot);
  cmd->callback([cmd, a, &g] { run(cmd, *a, g); });
}

const sift::cli::Registrar reg{"hht", 31, &setup};

}  // namespace
