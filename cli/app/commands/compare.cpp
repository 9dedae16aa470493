// SPDX-License-Identifier: GPL-2.0-or-later
// `sift compare IN --png OUT`: the picture of "EMD against FFT". The STFT (peak-amplitude
// scaling) and the Hilbert spectrum (amplitude) of one channel, side by side on the same
// time-frequency grid and one colour scale: the STFT's frames every `hop` samples and bins of
// fs/nfft, the Hilbert spectrum decimated to the same hop on nfft/2 bins of the same width.
// For a tone of amplitude A both maps read A at its frequency.
#include <fmt/core.h>

#include <memory>

#include "app/command.hpp"
#include "app/option_groups.hpp"
#include "pipeline/budget.hpp"
#include "pipeline/decompose.hpp"
#include "pipeline/errors.hpp"
#include "pipeline/figures.hpp"
#include "pipeline/inputs.hpp"
#include "sift/fft/stft.hpp"

namespace {

namespace fft = sift::fft;
namespace hht = sift::hht;
namespace plot = sift::plot;

struct Args {
  sift::cli::InputArgs in;
  sift::cli::EmdArgs emd;
  std::string if_method = "analytic";
  std::size_t frame = 512;
  std::size_t hop = 128;
  double fmax = 0.0;
  bool log_frequency = false;
  sift::cli::SmoothArgs smooth;
  sift::cli::PlotArgs plot;
};

void run(const Args& a, const sift::cli::Globals& g) {
  if (!a.plot.wanted()) {
    throw sift::cli::InputError("sift compare draws a picture: give --png FILE or --svg FILE");
  }
  sift::cli::check_plot_outputs(a.plot);
  const auto [ch, rpm] = sift::cli::load_decomposition_input(a.in, a.emd);
  const double fs = ch.sample_rate;
  if (ch.samples.size() < 2 * a.frame) {
    throw sift::cli::InputError(
        fmt::format("{}: {} samples is too short for --frame {}; give a "
                    "shorter frame or a longer signal",
                    ch.path, ch.samples.size(), a.frame));
  }
  const double fmax = a.fmax > 0.0 ? std::min(a.fmax, fs / 2) : fs / 2;

  fft::StftOptions so;
  so.frame_size = a.frame;
  so.hop_size = a.hop;
  so.sample_rate = fs;
  // The spectrogram, its magnitudes, the kept band and the picture's copy.
  sift::cli::check_stft_memory(ch.samples.size(), so, 3.0,
                               fmt::format("--frame {} --hop {}", a.frame, a.hop));
  const fft::MagnitudeSpectrogram stft =
      fft::spectrogram(ch.samples, so, fft::SpectrumScaling::peak);
  // Keep the STFT bins up to fmax.
  std::size_t keep = 0;
  while (keep < stft.freqs.size() && stft.freqs[keep] <= fmax + 1e-9) ++keep;
  const fft::RowMatrix<double> stft_kept = stft.values.leftCols(static_cast<Eigen::Index>(keep));
  std::vector<double> stft_freqs(stft.freqs.begin(),
                                 stft.freqs.begin() + static_cast<std::ptrdiff_t>(keep));

  sift::cli::SpectrumArgs sa;
  sa.if_method = a.if_method;
  sa.value = "amplitude";
  sa.fmin = 0.0;
  sa.fmax = fmax;
  const double df = fs / static_cast<double>(so.fft_size());
  sa.bins = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(fmax / df)));
  sa.decimate = a.hop;
  const sift::cli::HhtRun h = sift::cli::run_hht(ch, a.emd, sa, g, rpm, 2.0);
  const fft::RowMatrix<double> hmap = sift::cli::smoothed(h.spectrum.dense(), a.smooth);

  const std::string label = "amplitude (dB)";
  plot::Heatmap left = sift::cli::time_frequency_map(stft_kept, stft.times, stft_freqs,
                                                     plot::ZScale::amplitude_db, a.plot, label);
  plot::Heatmap right = sift::cli::time_frequency_map(
      hmap, h.spectrum.times, h.spectrum.grid.centres(), plot::ZScale::amplitude_db, a.plot, label);
  const std::string title =
      a.plot.title.empty() ? fmt::format("{} ({}): STFT against Hilbert spectrum", ch.path, ch.name)
                           : a.plot.title;
  const plot::Figure fig = plot::side_by_side(
      sift::cli::time_frequency_panel(
          std::move(left), fmt::format("STFT, Hann {} / hop {}", a.frame, a.hop), a.log_frequency),
      sift::cli::time_frequency_panel(
          std::move(right),
          fmt::format("Hilbert spectrum, {} ({} IMFs)", a.emd.method, h.decomposition.size()),
          a.log_frequency),
      title);
  sift::cli::write_plot(fig, a.plot);
}

void setup(sift::cli::Command& app, sift::cli::Globals& g) {
  auto args = std::make_shared<Args>();
  args->plot.width = 1400;
  args->plot.height = 560;
  auto* cmd = app.add_subcommand(
      "compare",
      "Draw the STFT and the Hilbert spectrum of a signal side by side on one grid and one "
      "colour scale (EMD against FFT)");
  sift::cli::add_input_options(cmd, args->in);
  sift::cli::add_emd_options(cmd, args->emd);
  cmd->add_option("--if", args->if_method, "Instantaneous frequency: analytic, nht, dq or gzc")
      ->check(sift::cli::IsMember({"analytic", "nht", "dq", "gzc"}));
  cmd->add_option("--frame", args->frame, "STFT frame length in samples (Hann window)")
      ->check(sift::cli::Range(std::size_t{8}, std::size_t{1} << 24));
  cmd->add_option("--hop", args->hop, "Time step of both maps in samples")
      ->check(sift::cli::Range(std::size_t{1}, std::size_t{1} << 24));
  cmd->add_option("--fmax", args->fmax, "Highest frequency shown, Hz (default fs/2)")
      ->check(sift::cli::NonNegativeNumber);
  cmd->add_flag("--log", args->log_frequency, "Logarithmic frequency axis");
  sift::cli::add_smooth_options(cmd, args->smooth);
  sift::cli::add_plot_options(cmd, args->plot);
  cmd->callback([args, &g] {
    if (args->hop > args->frame) {
      throw sift::cli::InputError(
          fmt::format("--hop {} exceeds --frame {}", args->hop, args->frame));
    }
    run(*args, g);
  });
}

const sift::cli::Registrar reg{"compare", 55, &setup};

}  // namespace
