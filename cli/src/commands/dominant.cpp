// SPDX-License-Identifier: GPL-2.0-or-later
// `sift dominant IN --method hht|stft`: the dominant-frequency track, time_s,freq_hz,energy
// per time step (and imf, 1-based, with --imf-column and --method hht). hht: the Viterbi ridge
// of the Hilbert spectrum (hht::dominant_track); stft: the power spectrogram's largest bin or,
// with --jump-penalty, fft::track_ridge. Steps with nothing in --band have freq_hz = nan.
#include <fmt/core.h>

#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/command.hpp"
#include "core/emd_options.hpp"
#include "core/errors.hpp"
#include "core/options.hpp"
#include "core/plot_output.hpp"
#include "io/writers.hpp"
#include "sift/fft/peaks.hpp"
#include "sift/fft/stft.hpp"

namespace {

namespace hht = sift::hht;
namespace fft = sift::fft;
using sift::cli::InputError;

struct Args {
  sift::cli::InputArgs in;
  std::string method = "hht";
  std::string band;
  double jump_penalty = 0.0;
  std::size_t max_jump = 0;
  bool imf_column = false;
  sift::cli::EmdArgs emd;
  sift::cli::SpectrumArgs spectrum;
  std::size_t frame = 1024;
  std::size_t hop = 256;
  std::string output;
  sift::cli::PlotArgs plot;
};

namespace plot = sift::cli::plot;

sift::cli::Table hht_track(const sift::cli::Channel& ch, std::span<const double> rpm, const Args& a,
                           double lo, double hi, const sift::cli::Globals& g,
                           std::optional<plot::Heatmap>& map) {
  const auto r = sift::cli::run_hht(ch, a.emd, a.spectrum, g, rpm);
  if (a.plot.wanted()) {
    const bool energy = r.spectrum.value == hht::SpectrumValue::energy;
    map = sift::cli::time_frequency_map(
        r.spectrum.dense(), r.spectrum.times, r.spectrum.grid.centres(),
        energy ? plot::ZScale::power_db : plot::ZScale::amplitude_db, a.plot,
        energy ? "energy (dB)" : "amplitude (dB)");
  }
  hht::DominantTrackOptions o;
  o.fmin = lo;
  o.fmax = hi;
  o.jump_penalty = a.jump_penalty;
  o.max_jump = a.max_jump;
  const auto t = hht::dominant_track(r.spectrum, o);
  sift::cli::Table out{{"time_s", "freq_hz", "energy"}, {t.times, t.freqs, t.energy}};
  if (a.imf_column) {
    out.names.push_back("imf");
    std::vector<double> imf(t.imf.size());
    for (std::size_t j = 0; j < imf.size(); ++j) {
      imf[j] = t.imf[j] < 0 ? std::nan("") : static_cast<double>(t.imf[j] + 1);
    }
    out.columns.push_back(std::move(imf));
  }
  return out;
}

sift::cli::Table stft_track(const sift::cli::Channel& ch, const Args& a, double lo, double hi,
                            std::optional<plot::Heatmap>& map) {
  if (a.imf_column) throw InputError("--imf-column needs --method hht");
  fft::StftOptions so;
  so.frame_size = a.frame;
  so.hop_size = a.hop;
  so.sample_rate = ch.sample_rate;
  const auto s = fft::spectrogram(ch.samples, so, fft::SpectrumScaling::power);
  if (a.plot.wanted()) {
    map = sift::cli::time_frequency_map(s.values, s.times, s.freqs, plot::ZScale::power_db, a.plot,
                                        "power (dB)");
  }
  fft::Track t;
  if (a.jump_penalty > 0.0) {
    fft::RidgeOptions ro;
    ro.band = {lo, hi};
    ro.jump_penalty = a.jump_penalty;
    // Any jump is allowed; the penalty alone keeps the ridge continuous.
    ro.max_rate = 0.5 * ch.sample_rate * ch.sample_rate / static_cast<double>(so.hop());
    t = fft::track_ridge(s, ro);
  } else {
    fft::DominantOptions d;
    d.band = {lo, hi};
    t = fft::dominant_frequency(s, d);
  }
  return {{"time_s", "freq_hz", "energy"}, {t.times, t.freqs, t.amplitudes}};
}

void run(const CLI::App* cmd, const Args& a, const sift::cli::Globals& g) {
  if (a.method != "hht" && a.method != "stft") {
    throw InputError("--method '" + a.method + "': use hht or stft");
  }
  if (a.output.empty() && !a.plot.wanted()) {
    throw InputError("sift dominant: nothing to write; give -o track.csv and/or --png/--svg");
  }
  if (!a.output.empty()) sift::cli::check_writable(a.output);
  sift::cli::check_plot_outputs(a.plot);
  double lo = 0.0, hi = std::numeric_limits<double>::infinity();
  if (!a.band.empty()) {
    const auto b = sift::cli::parse_band(a.band, "--band");
    lo = b.lo;
    if (b.hi > 0.0) hi = b.hi;
  }
  const auto [ch, rpm] = sift::cli::load_decomposition_input(a.in, a.emd);
  std::optional<plot::Heatmap> map;
  sift::cli::Table t =
      a.method == "hht" ? hht_track(ch, rpm, a, lo, hi, g, map) : stft_track(ch, a, lo, hi, map);
  if (!a.output.empty()) {
    sift::cli::Table shifted = t;
    for (double& v : shifted.columns[0]) v += ch.start_time.value_or(0.0);
    sift::cli::write_table(a.output, shifted, sift::cli::provenance(cmd, g));
  }
  if (map) {
    // The track over its own map, as points (steps with nothing in the band are left out).
    plot::Markers track;
    track.size = 3.0;
    track.label = "dominant frequency";
    for (std::size_t j = 0; j < t.rows(); ++j) {
      if (std::isfinite(t.columns[1][j])) {
        track.x.push_back(t.columns[0][j]);
        track.y.push_back(t.columns[1][j]);
      }
    }
    plot::Panel p = sift::cli::time_frequency_panel(
        std::move(*map), a.method == "hht" ? "Hilbert spectrum" : "STFT power");
    p.markers.push_back(std::move(track));
    sift::cli::write_plot(
        {.title = a.plot.title.empty() ? "Dominant frequency of " + ch.name + " by " + a.method
                                       : a.plot.title,
         .panels = {std::move(p)}},
        a.plot);
  }
}

void setup(CLI::App& app, sift::cli::Globals& g) {
  auto* cmd = app.add_subcommand("dominant", "Dominant-frequency track by HHT or STFT");
  auto a = std::make_shared<Args>();
  sift::cli::add_input_options(cmd, a->in);
  cmd->add_option("--method", a->method, "hht | stft");
  cmd->add_option("--band", a->band, "LO:HI in Hz: look only inside this band");
  cmd->add_option("--jump-penalty", a->jump_penalty,
                  "Ridge continuity: cost per squared bin of jump, in ln(energy) (0 = none)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--max-jump", a->max_jump,
                  "hht: jumps beyond this many bins cost no more than this one (0 = no cap)");
  cmd->add_flag("--imf-column", a->imf_column, "hht: add the 1-based IMF of each point");
  sift::cli::add_emd_options(cmd, a->emd, "--emd-method");
  sift::cli::add_spectrum_options(cmd, a->spectrum);
  cmd->add_option("--frame", a->frame, "stft: frame length, samples")
      ->check(CLI::Range(2, 1 << 24));
  cmd->add_option("--hop", a->hop, "stft: hop, samples")->check(CLI::Range(1, 1 << 24));
  cmd->add_option("-o,--output", a->output, "track.csv | track.npy");
  sift::cli::add_plot_options(cmd, a->plot);
  cmd->callback([cmd, a, &g] { run(cmd, *a, g); });
}

const sift::cli::Registrar reg{"dominant", 33, &setup};

}  // namespace
