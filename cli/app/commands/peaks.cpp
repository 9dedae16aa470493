// SPDX-License-Identifier: GPL-2.0-or-later
// `sift peaks IN -o OUT.csv [--band LO:HI]`: the dominant-frequency track of one channel, one
// row per STFT frame: `time_s,freq_hz,amplitude` (peak amplitude of the tone, signal units).
// --method ridge follows one continuous ridge instead (docs/conventions-fft.md, "Peaks").
#include "sift/fft/peaks.hpp"

#include <fmt/core.h>

#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "app/command.hpp"
#include "app/option_groups.hpp"
#include "pipeline/budget.hpp"
#include "pipeline/errors.hpp"
#include "pipeline/fft_settings.hpp"
#include "pipeline/inputs.hpp"
#include "sift/fft/stft.hpp"
#include "sift/io/writers.hpp"

namespace {

namespace fft = sift::fft;
using sift::cli::InputError;

struct Args {
  sift::cli::InputArgs in;
  std::string output;
  std::string band = ":";
  std::string method = "dominant";
  std::string interpolation = "gaussian";
  std::size_t frame = 1024;
  sift::cli::HopArgs hop;
  std::optional<std::size_t> nfft;
  sift::cli::WindowArgs window;
  double max_rate = 0.0;
  double jump_penalty = 0.0;
};

fft::PeakInterpolation parse_interpolation(const std::string& s) {
  if (s == "none") return fft::PeakInterpolation::none;
  if (s == "parabolic") return fft::PeakInterpolation::parabolic;
  if (s == "hann") return fft::PeakInterpolation::hann;
  return fft::PeakInterpolation::gaussian;
}

void run(const sift::cli::Command* cmd, const Args& a, const sift::cli::Globals& g) {
  sift::io::check_writable(a.output);
  const auto ch = sift::cli::load_input(a.in);
  fft::StftOptions o{.frame_size = a.frame,
                     .hop_size = sift::cli::resolve_hop(a.hop, a.frame, "--frame")
                                     .value_or(a.frame / 4 > 0 ? a.frame / 4 : 1),
                     .nfft = a.nfft.value_or(2 * a.frame),  // 2x padding: gaussian < 0.004 bin
                     .sample_rate = ch.sample_rate};
  sift::cli::apply_window(a.window, o.window);
  o.validate();
  sift::cli::check_stft_memory(
      ch.samples.size(), o, 2.0,
      fmt::format("--frame {} --hop {} --nfft {}", o.frame_size, o.hop(), o.fft_size()));
  const fft::MagnitudeSpectrogram s = fft::spectrogram(ch.samples, o, fft::SpectrumScaling::peak);
  if (s.frames() == 0)
    throw InputError(fmt::format("{}: {} samples give no frame of {} (--frame)", ch.path,
                                 ch.samples.size(), a.frame));
  const fft::Band band = sift::cli::parse_band(a.band, "--band");
  sift::cli::check_band_bins(band, s.freqs, "--band", a.band);
  const fft::PeakInterpolation interp = parse_interpolation(a.interpolation);
  const fft::RidgeTrack track =
      a.method == "ridge" ? fft::track_ridge(s, {.band = band,
                                                 .max_rate = a.max_rate,
                                                 .jump_penalty = a.jump_penalty,
                                                 .interpolation = interp})
                          : fft::dominant_track(s, {.band = band, .interpolation = interp});
  sift::io::Table t;
  t.names = {"time_s", "freq_hz", "amplitude"};
  t.columns = {track.times, track.freqs, track.values};
  if (ch.start_time) {
    for (double& v : t.columns[0]) v += *ch.start_time;
  }
  t.nan_is_missing = a.in.allow_nonfinite;  // NaN samples, let through, give NaN cells
  sift::io::write_table(a.output, t, sift::cli::provenance(cmd, g));
}

void setup(sift::cli::Command& app, sift::cli::Globals& g) {
  auto* cmd = app.add_subcommand(
      "peaks",
      "Dominant frequency per STFT frame (or a continuous ridge): time_s,freq_hz,amplitude");
  auto a = std::make_shared<Args>();
  sift::cli::add_input_options(cmd, a->in, sift::cli::NonFinite::allowed);
  cmd->add_option("-o,--output", a->output, "OUT.csv | OUT.npy | OUT.json")->required();
  cmd->add_option("--band", a->band, "LO:HI in Hz to search, either side may be empty");
  cmd->add_option("--method", a->method,
                  "dominant (largest bin per frame) | ridge (continuous path, see --max-rate)")
      ->check(sift::cli::IsMember({"dominant", "ridge"}));
  cmd->add_option("--interp", a->interpolation, "none | parabolic | gaussian | hann")
      ->check(sift::cli::IsMember({"none", "parabolic", "gaussian", "hann"}));
  cmd->add_option("--frame", a->frame, "Frame length in samples")
      ->check(sift::cli::Range(std::size_t{1}, sift::cli::kMaxLength));
  sift::cli::add_hop_options(cmd, a->hop, "--frame", "frame/4");
  cmd->add_option("--nfft", a->nfft, "DFT length [2 x frame: halves the interpolation error]")
      ->check(sift::cli::Range(std::size_t{1}, sift::cli::kMaxLength));
  sift::cli::add_window_options(cmd, a->window);
  cmd->add_option("--max-rate", a->max_rate,
                  "ridge: largest |df/dt| followed, Hz/s (0 = one bin per frame)")
      ->check(sift::cli::NonNegativeNumber);
  cmd->add_option("--jump-penalty", a->jump_penalty,
                  "ridge: cost per squared bin of jump, in ln(amplitude)")
      ->check(sift::cli::NonNegativeNumber);
  cmd->callback([cmd, a, &g] { run(cmd, *a, g); });
}

const sift::cli::Registrar reg{"peaks", 22, &setup};

}  // namespace
