// SPDX-License-Identifier: GPL-2.0-or-later
// `sift psd IN -o OUT.csv`: Welch's averaged periodogram (or the averaged amplitude spectrum)
// of one channel, as `freq_hz,<scaling>` (CSV, NPY + .json, or JSON by extension).
// Defaults are scipy.signal.welch's; conventions in docs/conventions-fft.md.
#include "sift/fft/psd.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include "app/command.hpp"
#include "app/option_groups.hpp"
#include "pipeline/budget.hpp"
#include "pipeline/errors.hpp"
#include "pipeline/fft_settings.hpp"
#include "pipeline/inputs.hpp"
#include "sift/io/writers.hpp"

namespace {

namespace fft = sift::fft;
using sift::cli::InputError;

struct Args {
  sift::cli::InputArgs in;
  std::string output;
  std::size_t segment = 256;
  std::optional<std::size_t> nfft;
  sift::cli::HopArgs hop;
  sift::cli::WindowArgs window;
  std::string detrend = "constant";
  std::string average = "mean";
  std::string scaling = "psd";
  bool db = false;
  std::string band = ":";
};

void run(const sift::cli::Command* cmd, const Args& a, const sift::cli::Globals& g) {
  sift::io::check_writable(a.output);
  const auto ch = sift::cli::load_input(a.in);
  fft::WelchOptions o{.segment_size = a.segment, .sample_rate = ch.sample_rate};
  if (const auto hop = sift::cli::resolve_hop(a.hop, a.segment, "--segment")) o.hop_size = *hop;
  if (a.nfft) o.nfft = *a.nfft;
  sift::cli::check_nfft(o.nfft, a.segment, "--segment");
  sift::cli::apply_window(a.window, o.window);
  o.detrend = a.detrend == "none" ? fft::Detrend::none : fft::Detrend::constant;
  o.average = a.average == "median" ? fft::Average::median : fft::Average::mean;
  o.validate();
  if (ch.samples.size() < a.segment)
    throw InputError(fmt::format("{}: {} samples are fewer than one segment of {} (--segment)",
                                 ch.path, ch.samples.size(), a.segment));
  const fft::SpectrumScaling scaling = fft::parse_spectrum_scaling(a.scaling);
  // Every segment's periodogram (the median keeps them all) and the average.
  sift::cli::check_stft_memory(ch.samples.size(), o.framing(), 2.0,
                               fmt::format("--segment {} --hop {} --nfft {}", a.segment,
                                           o.framing().hop(), o.framing().fft_size()));
  const fft::AveragedSpectrum p = fft::welch(ch.samples, o, scaling);
  const fft::Band band = sift::cli::parse_band(a.band, "--band");
  const double hi = std::isfinite(band.fmax) ? band.fmax : p.freqs.back();

  const bool amplitude = fft::is_amplitude(scaling);
  sift::io::Table t;
  t.names = {"freq_hz", fft::to_string(scaling) + (a.db ? "_db" : "")};
  t.columns.resize(2);
  for (std::size_t b = 0; b < p.freqs.size(); ++b) {
    if (p.freqs[b] < band.fmin || p.freqs[b] > hi) continue;
    t.columns[0].push_back(p.freqs[b]);
    const double v = p.values[b];
    t.columns[1].push_back(a.db ? (amplitude ? 20.0 : 10.0) * std::log10(std::max(v, 1e-30)) : v);
  }
  if (t.rows() == 0) throw InputError(fmt::format("--band {}: no frequency bin inside", a.band));
  sift::io::Provenance prov = sift::cli::provenance(cmd, g);
  prov.parameters.emplace_back("segments_averaged", std::to_string(p.segments));
  t.nan_is_missing = a.in.allow_nonfinite;  // NaN samples, let through, give NaN cells
  sift::io::write_table(a.output, t, prov);
}

void setup(sift::cli::Command& app, sift::cli::Globals& g) {
  auto* cmd = app.add_subcommand(
      "psd", "Welch power spectral density or averaged amplitude spectrum (scipy's defaults)");
  auto a = std::make_shared<Args>();
  sift::cli::add_input_options(cmd, a->in, sift::cli::NonFinite::allowed);
  cmd->add_option("-o,--output", a->output, "OUT.csv | OUT.npy | OUT.json")->required();
  cmd->add_option("--segment", a->segment, "Segment length in samples (nperseg)")
      ->check(sift::cli::Range(std::size_t{1}, sift::cli::kMaxLength));
  sift::cli::add_hop_options(cmd, a->hop, "--segment", "segment/2");
  cmd->add_option("--nfft", a->nfft, "DFT length >= segment [segment]")
      ->check(sift::cli::Range(std::size_t{1}, sift::cli::kMaxLength));
  sift::cli::add_window_options(cmd, a->window);
  cmd->add_option("--detrend", a->detrend, "none | constant")
      ->check(sift::cli::IsMember({"none", "constant"}));
  cmd->add_option("--average", a->average, "mean | median (bias-corrected)")
      ->check(sift::cli::IsMember({"mean", "median"}));
  cmd->add_option("--scaling", a->scaling,
                  "psd (V^2/Hz) | power (V^2) | peak | rms | magnitude (averaged amplitude)")
      ->check(sift::cli::IsMember({"peak", "rms", "power", "psd", "magnitude"}));
  cmd->add_flag("--db", a->db, "Decibels: 10 log10 of psd/power, 20 log10 of amplitudes");
  cmd->add_option("--band", a->band, "LO:HI in Hz, either side may be empty");
  cmd->callback([cmd, a, &g] { run(cmd, *a, g); });
}

const sift::cli::Registrar reg{"psd", 21, &setup};

}  // namespace
