// SPDX-License-Identifier: GPL-2.0-or-later
// `sift dominant IN --method hht|stft`: the dominant-frequency track, time_s,freq_hz,energy
// per time step (and imf, 1-based, with --imf-column and --method hht). hht: the Viterbi ridge
// of the Hilbert spectrum (hht::dominant_track); stft: the power spectrogram's largest bin or,
// with --jump-penalty, fft::track_ridge. Steps with nothing in --band have freq_hz = nan.
// --tracks K: the K strongest ridges (time_s,freq_hz_1,energy_1,...), each found after clearing
// --ridge-gap around the ones before (pipeline/tracks.hpp). --orders O1,O2 --rpm-column NAME: the
// amplitude of each engine order along the run (time_s,rpm,order_O1,...).
#include <fmt/core.h>

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/command.hpp"
#include "app/option_groups.hpp"
#include "pipeline/budget.hpp"
#include "pipeline/decompose.hpp"
#include "pipeline/errors.hpp"
#include "pipeline/fft_settings.hpp"
#include "pipeline/figures.hpp"
#include "pipeline/inputs.hpp"
#include "pipeline/tracks.hpp"
#include "sift/fft/peaks.hpp"
#include "sift/fft/stft.hpp"
#include "sift/io/writers.hpp"
#include "sift/plot/colormap.hpp"

namespace {

namespace hht = sift::hht;
namespace fft = sift::fft;
using sift::cli::InputError;

constexpr long long kMaxTracks = 1000;

struct Args {
  sift::cli::InputArgs in;
  std::string method = "hht";
  std::string band;
  double jump_penalty = 0.0;
  std::size_t max_jump = 0;
  bool imf_column = false;
  std::optional<long long> tracks;
  double ridge_gap = 0.0;
  std::string orders;
  double order_width = 0.0;
  sift::cli::EmdArgs emd;
  sift::cli::SpectrumArgs spectrum;
  sift::cli::SmoothArgs smooth;      // the HHT picture's map only; the tracks see the spectrum
  std::optional<std::size_t> frame;  // stft; 1024 when not given
  std::size_t hop = 256;
  std::string output;
  sift::cli::PlotArgs plot;
};

namespace plot = sift::plot;

// What the command computes, with the lines to draw over the map.
struct Result {
  sift::io::Table table;
  std::vector<plot::Markers> markers;
  std::vector<plot::Line> lines;
};

plot::Markers track_markers(const std::vector<double>& times, const std::vector<double>& freqs,
                            std::string label) {
  // Steps with nothing in the band are left out.
  plot::Markers m;
  m.size = 3.0;
  m.label = std::move(label);
  for (std::size_t j = 0; j < times.size(); ++j) {
    if (std::isfinite(freqs[j])) {
      m.x.push_back(times[j]);
      m.y.push_back(freqs[j]);
    }
  }
  return m;
}

// Ridge k's colour: red (the single track's) first, then colours that stand out on viridis.
plot::Color ridge_color(std::size_t k) {
  static constexpr std::array<const char*, 6> kColors = {"#ff0000", "#ffffff", "#ff9900",
                                                         "#00e5ff", "#ff66cc", "#aaff00"};
  return plot::parse_color(kColors[k % kColors.size()]);
}

Result ridges_result(const sift::cli::Ridges& r, bool imf_column) {
  Result out;
  out.table.names.push_back("time_s");
  out.table.columns.push_back(r.times);
  for (std::size_t k = 0; k < r.freqs.size(); ++k) {
    out.table.names.push_back(fmt::format("freq_hz_{}", k + 1));
    out.table.columns.push_back(r.freqs[k]);
    out.table.names.push_back(fmt::format("energy_{}", k + 1));
    out.table.columns.push_back(r.energy[k]);
    plot::Markers m = track_markers(r.times, r.freqs[k], fmt::format("ridge {}", k + 1));
    m.color = ridge_color(k);
    out.markers.push_back(std::move(m));
  }
  if (imf_column) {
    for (std::size_t k = 0; k < r.imf.size(); ++k) {
      std::vector<double> imf(r.imf[k].size());
      for (std::size_t j = 0; j < imf.size(); ++j) {
        imf[j] = r.imf[k][j] < 0 ? std::nan("") : static_cast<double>(r.imf[k][j] + 1);
      }
      out.table.names.push_back(fmt::format("imf_{}", k + 1));
      out.table.columns.push_back(std::move(imf));
    }
  }
  return out;
}

Result orders_result(const sift::cli::OrderCut& c, const std::vector<sift::cli::Order>& orders) {
  Result out;
  out.table = {{"time_s", "rpm"}, {c.times, c.rpm}};
  for (std::size_t i = 0; i < orders.size(); ++i) {
    out.table.names.push_back("order_" + orders[i].name);
    out.table.columns.push_back(c.amplitude[i]);
    // The order's frequency over the map.
    plot::Line line;
    line.label = orders[i].name + "x";
    line.dashed = true;
    for (std::size_t j = 0; j < c.times.size(); ++j) {
      line.x.push_back(c.times[j]);
      line.y.push_back(std::isfinite(c.amplitude[i][j]) ? orders[i].value * c.rpm[j] / 60.0
                                                        : std::nan(""));
    }
    out.lines.push_back(std::move(line));
  }
  return out;
}

// The HHT's track of a spectrum (of the whole channel, or block-wise); rpm for --orders.
Result hht_track(const hht::HilbertSpectrum& spectrum, std::span<const double> rpm, const Args& a,
                 double lo, double hi, std::optional<plot::Heatmap>& map) {
  if (a.plot.wanted()) {
    const bool energy = spectrum.value == hht::SpectrumValue::energy;
    map = sift::cli::time_frequency_map(
        sift::cli::smoothed(spectrum.dense(), a.smooth), spectrum.times, spectrum.grid.centres(),
        energy ? plot::ZScale::power_db : plot::ZScale::amplitude_db, a.plot,
        energy ? "energy (dB)" : "amplitude (dB)");
  }
  if (!a.orders.empty()) {
    const auto orders = sift::cli::parse_orders(a.orders, "--orders");
    return orders_result(sift::cli::hht_order_cut(spectrum, rpm, orders, a.order_width), orders);
  }
  hht::DominantTrackOptions o;
  o.band.fmin = lo;
  o.band.fmax = hi;
  o.jump_penalty = a.jump_penalty;
  o.max_jump = a.max_jump;
  if (a.tracks) {
    return ridges_result(
        sift::cli::hht_ridges(spectrum, o, static_cast<std::size_t>(*a.tracks), a.ridge_gap),
        a.imf_column);
  }
  const auto t = hht::dominant_track(spectrum, o);
  Result out;
  out.table = {{"time_s", "freq_hz", "energy"}, {t.times, t.freqs, t.values}};
  if (a.imf_column) {
    out.table.names.push_back("imf");
    std::vector<double> imf(t.imf.size());
    for (std::size_t j = 0; j < imf.size(); ++j) {
      imf[j] = t.imf[j] < 0 ? std::nan("") : static_cast<double>(t.imf[j] + 1);
    }
    out.table.columns.push_back(std::move(imf));
  }
  out.markers.push_back(track_markers(t.times, t.freqs, "dominant frequency"));
  return out;
}

Result stft_track(const sift::io::Channel& ch, std::span<const double> rpm, const Args& a,
                  double lo, double hi, std::optional<plot::Heatmap>& map) {
  if (a.imf_column) throw InputError("--imf-column needs --method hht");
  fft::StftOptions so;
  so.frame_size = a.frame.value_or(1024);
  so.hop_size = a.hop;
  so.sample_rate = ch.sample_rate;
  // A frame given longer than the signal is refused; the default one is zero-padded.
  if (a.frame) sift::cli::check_frame(*a.frame, ch.samples.size(), "--frame", ch.path);
  // The spectrogram, its magnitudes, the picture's copy and the ridge search's.
  sift::cli::check_stft_memory(ch.samples.size(), so, 3.0,
                               fmt::format("--frame {} --hop {}", so.frame_size, a.hop));
  if (!a.orders.empty()) {
    // Peak scaling: a sinusoid of amplitude A reads A.
    const auto s = fft::spectrogram(ch.samples, so, fft::SpectrumScaling::peak);
    if (a.plot.wanted()) {
      map = sift::cli::time_frequency_map(s.values, s.times, s.freqs, plot::ZScale::amplitude_db,
                                          a.plot, "amplitude (dB)");
    }
    const auto orders = sift::cli::parse_orders(a.orders, "--orders");
    return orders_result(sift::cli::stft_order_cut(s, so, rpm, orders, a.order_width), orders);
  }
  const auto s = fft::spectrogram(ch.samples, so, fft::SpectrumScaling::power);
  if (a.plot.wanted()) {
    map = sift::cli::time_frequency_map(s.values, s.times, s.freqs, plot::ZScale::power_db, a.plot,
                                        "power (dB)");
  }
  // Any jump is allowed; the penalty alone keeps the ridge continuous.
  const double max_rate = 0.5 * ch.sample_rate * ch.sample_rate / static_cast<double>(so.hop());
  if (a.tracks) {
    sift::cli::StftRidgeOptions ro;
    ro.band = {lo, hi};
    ro.jump_penalty = a.jump_penalty;
    ro.max_rate = max_rate;
    return ridges_result(
        sift::cli::stft_ridges(s, ro, static_cast<std::size_t>(*a.tracks), a.ridge_gap), false);
  }
  fft::RidgeTrack t;
  if (a.jump_penalty > 0.0) {
    fft::RidgeOptions ro;
    ro.band = {lo, hi};
    ro.jump_penalty = a.jump_penalty;
    ro.max_rate = max_rate;
    t = fft::track_ridge(s, ro);
  } else {
    fft::DominantTrackOptions d;
    d.band = {lo, hi};
    t = fft::dominant_track(s, d);
  }
  Result out;
  out.table = {{"time_s", "freq_hz", "energy"}, {t.times, t.freqs, t.values}};
  out.markers.push_back(track_markers(t.times, t.freqs, "dominant frequency"));
  return out;
}

// Everything about --tracks and --orders that can be refused before the input is read.
void check_track_options(const Args& a) {
  // --tracks, --ridge-gap and --order-width are range-checked as they are parsed.
  if (a.ridge_gap > 0.0 && !a.tracks) throw InputError("--ridge-gap needs --tracks K");
  if (a.orders.empty()) {
    if (a.order_width > 0.0) throw InputError("--order-width needs --orders O1,O2,...");
    return;
  }
  (void)sift::cli::parse_orders(a.orders, "--orders");
  if (a.emd.rpm_column.empty()) {
    throw InputError(
        "--orders follows the shaft speed: name its column with --rpm-column NAME (a column of "
        "IN, or of --rpm-file FILE)");
  }
  if (a.tracks || !a.band.empty() || a.jump_penalty > 0.0 || a.max_jump > 0 || a.imf_column) {
    throw InputError(
        "--orders gives each order's amplitude, not ridges: drop --tracks, --band, "
        "--jump-penalty, --max-jump and --imf-column");
  }
}

// The channel and, for --orders or order masks, the shaft speed beside it.
sift::cli::DecompositionInput load(const Args& a) {
  if (a.orders.empty()) return sift::cli::load_decomposition_input(a.in, a.emd);
  sift::io::ReadOptions ro;
  ro.sample_rate = a.in.sample_rate;
  ro.allow_nonfinite = a.in.allow_nonfinite;
  const sift::io::Signal sig = sift::io::read_signal(a.in.path, ro);
  sift::cli::DecompositionInput d{sift::io::select_channel(sig, a.in.channel), {}};
  d.rpm = sift::cli::shaft_speed(a.emd, sig, d.channel);
  return d;
}

void run(const sift::cli::Command* cmd, const Args& a, const sift::cli::Globals& g) {
  if (a.method != "hht" && a.method != "stft") {
    throw InputError("--method '" + a.method + "': use hht or stft");
  }
  check_track_options(a);
  if (a.in.allow_nonfinite && a.method == "hht") {
    throw InputError(
        "--allow-nonfinite: --method hht cannot decompose NaN/Inf samples; use --method stft, "
        "or clean the signal");
  }
  if (a.output.empty() && !a.plot.wanted()) {
    throw InputError("nothing to write: give -o track.csv and/or --png/--svg");
  }
  if (!a.output.empty()) sift::io::check_writable(a.output);
  sift::cli::check_plot_outputs(a.plot);
  double lo = 0.0, hi = std::numeric_limits<double>::infinity();
  if (!a.band.empty()) {
    const auto b = sift::cli::parse_band(a.band, "--band");
    lo = b.fmin;
    if (std::isfinite(b.fmax)) hi = b.fmax;
  }
  std::optional<plot::Heatmap> map;
  Result res;
  std::optional<double> start;
  std::string name;
  const double dense = a.plot.wanted() ? 1.0 : 0.0;
  if (a.method == "hht" && a.orders.empty()) {
    // The spectrum alone (block-wise for a long signal).
    const auto r = sift::cli::spectrum_run(a.in, a.emd, a.spectrum, g, dense);
    res = hht_track(r.spectrum, {}, a, lo, hi, map);
    start = r.start_time;
    name = r.channel;
  } else {
    const auto [ch, rpm] = load(a);
    if (a.method == "hht") {
      // Refuses a forced --block: the order cut needs the shaft speed of every sample.
      (void)sift::cli::block_plan(ch.samples.size(), ch.sample_rate, a.emd, a.spectrum, "--orders");
      const auto r = sift::cli::run_hht(ch, a.emd, a.spectrum, g, rpm, dense);
      res = hht_track(r.spectrum, rpm, a, lo, hi, map);
    } else {
      res = stft_track(ch, rpm, a, lo, hi, map);
    }
    start = ch.start_time;
    name = ch.name;
  }
  if (!a.output.empty()) {
    sift::io::Table shifted = res.table;
    for (double& v : shifted.columns[0]) v += start.value_or(0.0);
    shifted.nan_is_missing = true;  // a step without a ridge, an order outside the run's speeds
    sift::io::write_table(a.output, shifted, sift::cli::provenance(cmd, g));
  }
  if (map) {
    const char* what = a.method == "hht"  ? "Hilbert spectrum"
                       : a.orders.empty() ? "STFT power"
                                          : "STFT amplitude";
    plot::Panel p = sift::cli::time_frequency_panel(std::move(*map), what);
    p.markers = std::move(res.markers);
    p.lines = std::move(res.lines);
    const std::string shown = !a.orders.empty() ? "Orders"
                              : a.tracks        ? "Ridges"
                                                : "Dominant frequency";
    sift::cli::write_plot(
        {.title = a.plot.title.empty() ? shown + " of " + name + " by " + a.method : a.plot.title,
         .panels = {std::move(p)}},
        a.plot);
  }
}

void setup(sift::cli::Command& app, sift::cli::Globals& g) {
  auto* cmd = app.add_subcommand(
      "dominant",
      "Dominant-frequency track, the K strongest ridges or engine-order cuts by HHT or STFT");
  auto a = std::make_shared<Args>();
  sift::cli::add_input_options(cmd, a->in, sift::cli::NonFinite::allowed);
  cmd->add_option("--method", a->method, "hht | stft");
  cmd->add_option("--band", a->band, "LO:HI in Hz: look only inside this band");
  cmd->add_option("--jump-penalty", a->jump_penalty,
                  "Ridge continuity: cost per squared bin of jump, in ln(energy) (0 = none)")
      ->check(sift::cli::NonNegativeNumber);
  cmd->add_option("--max-jump", a->max_jump,
                  "hht: jumps beyond this many bins cost no more than this one (0 = no cap)")
      ->check(sift::cli::Range(std::size_t{0}, sift::cli::kMaxBins));
  cmd->add_flag("--imf-column", a->imf_column, "hht: add the 1-based IMF of each point");
  cmd->add_option("--tracks", a->tracks,
                  "The K strongest ridges, K in [1, 1000]: time_s,freq_hz_1,energy_1,...; each is "
                  "tracked after clearing --ridge-gap around those before, then all are sorted "
                  "by summed energy")
      ->check(sift::cli::Range(1LL, kMaxTracks));
  cmd->add_option("--ridge-gap", a->ridge_gap,
                  "--tracks: Hz cleared on each side of a ridge before the next is tracked (0 = "
                  "3 widths of the ridge's bin; stft: 3 fs/frame)")
      ->check(sift::cli::NonNegativeNumber);
  cmd->add_option("--orders", a->orders,
                  "Engine orders O1,O2,... (with --rpm-column): time_s,rpm,order_O1,... the "
                  "amplitude of each order along the run, nan above Nyquist");
  cmd->add_option("--order-width", a->order_width,
                  "--orders: full width in Hz summed around each order's frequency (0 = stft: "
                  "4 fs/frame, the Hann main lobe, plus the order's sweep during the frame; hht: "
                  "one order, rpm/60, or 4 bins if wider)")
      ->check(sift::cli::NonNegativeNumber);
  sift::cli::add_emd_options(cmd, a->emd, "--emd-method");
  sift::cli::add_spectrum_options(cmd, a->spectrum);
  cmd->add_option("--frame", a->frame, "stft: frame length, samples [1024]")
      ->check(sift::cli::Range(2, 1 << 24));
  cmd->add_option("--hop", a->hop, "stft: hop, samples")->check(sift::cli::Range(1, 1 << 24));
  cmd->add_option("-o,--output", a->output, "track.csv | track.npy");
  sift::cli::add_smooth_options(cmd, a->smooth, "time steps (the HHT picture's map)");
  sift::cli::add_plot_options(cmd, a->plot);
  cmd->callback([cmd, a, &g] { run(cmd, *a, g); });
}

const sift::cli::Registrar reg{"dominant", 33, &setup};

}  // namespace
