// SPDX-License-Identifier: GPL-2.0-or-later
#include "app/option_groups.hpp"

#include <fmt/core.h>

#include "pipeline/budget.hpp"
#include "sift/io/limits.hpp"
#include "sift/plot/render.hpp"

namespace sift::cli {

void add_memory_limit_option(Command& program) {
  program.add_byte_size(
      "--max-memory", [](std::uint64_t bytes) { io::set_memory_limit(bytes); },
      fmt::format("Memory a run may use: work estimated to need more is refused before it "
                  "starts, naming the option to change. 512M, 4G, 8GiB or bytes (binary units) "
                  "[{}G]",
                  io::kDefaultMemoryLimit >> 30));
}

void add_emd_options(Command* cmd, EmdArgs& a, const std::string& method_flag) {
  cmd->add_option(method_flag, a.method, "Decomposition: emd | eemd | ceemdan | iceemdan");
  cmd->add_option("--preset", a.preset,
                  "EMD settings of another tool: default | rilling (emd.m) | pyemd (PyEMD "
                  "1.10.2) | libeemd (1.4.1) | emd (the emd package 0.4) | matlab "
                  "(docs/conventions-emd.md); the options below override it");
  cmd->add_option("--max-imfs", a.max_imfs,
                  "Most IMFs (default: the preset's; 0 = floor(log2 n) - 1)")
      ->check(Range(std::size_t{0}, kMaxImfs));
  cmd->add_option("--stop", a.stop,
                  fmt::format("Sifting stop: fixed:10 | snumber:4 (Huang 2003, libeemd) | fixh:4 "
                              "(emd.m FIX_H) | sd:0.2 | rilling:0.05,0.5,0.05 | pyemd:0.2 (counts "
                              "at most {})",
                              kMaxSiftings));
  cmd->add_option("--max-siftings", a.max_siftings,
                  "Cap on the siftings of one IMF (default: the preset's)")
      ->check(Range(1U, kMaxSiftings));
  cmd->add_option("--spline", a.spline, "Envelope spline: not-a-knot | natural | pchip | akima");
  cmd->add_option("--boundary", a.boundary, "mirror | linear | none | antisymmetric");
  cmd->add_option("--mask", a.mask,
                  "Masking signals, one per IMF (every method): 'auto' (Sift's: spectral peaks, "
                  "iterated to the IMFs' mean frequencies), 'zc' (the emd package's mask_sift), "
                  "frequencies in Hz highest first, on the components (64,32; with "
                  "--mask-rule emd above them), or engine orders that "
                  "the masks follow along the shaft speed (orders:4,2, with --rpm-column)");
  cmd->add_option("--mask-phases", a.mask_phases, "Phases of each mask, averaged")
      ->check(Range(1, 64));
  cmd->add_option("--mask-amplitude", a.mask_amplitude,
                  "Mask amplitude over std(x) for IMF 1, over std(IMF k-1) after it")
      ->check(PositiveUpTo(1000.0));
  cmd->add_option("--mask-rule", a.mask_rule,
                  "adaptive (masks follow the signal's local RMS, refined; order masks always) or "
                  "emd (the emd package's: std of the previous IMF, no refinement); default: emd "
                  "with --preset emd, adaptive otherwise")
      ->check(IsMember({"adaptive", "emd"}));
  cmd->add_option("--mask-refinements", a.mask_refinements,
                  "Adaptive masks: repeat each masked extraction on its own IMF this often")
      ->check(Range(0, 16));
  cmd->add_option("--mask-domain", a.mask_domain,
                  "Order masks: time (masks follow the shaft angle on the samples), angle "
                  "(resample to uniform shaft angle, fixed masks there, map back; --method emd "
                  "only) or auto (angle for emd on a shaft turning throughout, time otherwise)")
      ->check(IsMember({"time", "angle", "auto"}));
  cmd->add_option("--rpm-column", a.rpm_column,
                  "Shaft speed in rpm, a column of IN (or of --rpm-file): what --mask orders:... "
                  "follows");
  cmd->add_option(
      "--rpm-file", a.rpm_file,
      "File holding the --rpm-column (default: IN itself); same samples and rate as IN");
  cmd->add_option("--ensemble", a.ensemble, "Ensemble size (eemd/ceemdan/iceemdan)")
      ->check(Range(std::size_t{1}, kMaxEnsemble));
  cmd->add_option("--noise", a.noise, "Noise std relative to std(x)")->check(Range(0.0, 100.0));
  cmd->add_option("--seed", a.seed, "Noise seed: member i uses stream (seed, i)");
  cmd->add_option("--threads", a.threads, "Worker threads, 0 = all (results do not depend on it)")
      ->check(Range(std::size_t{0}, kMaxThreads));
}

void add_spectrum_options(Command* cmd, SpectrumArgs& a) {
  cmd->add_option("--if", a.if_method,
                  "Instantaneous frequency: analytic | nht | dq | gzc (docs/conventions-hht.md)");
  cmd->add_option("--bins", a.bins, "Frequency bins")->check(Range(std::size_t{1}, kMaxBins));
  cmd->add_option("--fmin", a.fmin, "Lowest bin edge, Hz (> 0 with --log)")
      ->check(NonNegativeNumber);
  cmd->add_option("--fmax", a.fmax, "Highest bin edge, Hz (0 = fs/2)")->check(NonNegativeNumber);
  cmd->add_flag("--log", a.log, "Logarithmic frequency bins");
  cmd->add_option("--value", a.value, "What a cell holds: energy (a^2/2) | amplitude (a)");
  cmd->add_option("--decimate", a.decimate,
                  "Samples per time step, averaged (0 = about 2000 steps)")
      ->check(Range(std::size_t{0}, kMaxLength));
  cmd->add_flag("--keep-unreliable", a.keep_unreliable,
                "Also accumulate samples flagged unreliable (ends, negative frequency, "
                "amplitude near zero)");
  cmd->add_flag("--spread", a.spread,
                "Spread each sample over the bins its instantaneous frequency passes through to "
                "the next sample's: a continuous ridge on bins finer than the frequency's change "
                "per sample (totals unchanged)");
  cmd->add_option("--block", a.block,
                  "Block-wise decomposition of long signals: auto (above 2^21 samples), off, or "
                  "SECONDS of signal kept per block; each block is decomposed with "
                  "--block-overlap on each side into a fixed number of IMFs, bounded by the "
                  "overlap (docs/conventions-hht.md#block-wise-spectrum)");
  cmd->add_option(
         "--block-overlap", a.block_overlap,
         "Seconds decomposed beyond each side of a block (0 = 16384 samples); the "
         "slowest IMF kept must fit in it: floor(log2(overlap samples)) IMFs, 14 by default")
      ->check(NonNegativeNumber);
}

void add_smooth_options(Command* cmd, SmoothArgs& a, const std::string& time_unit,
                        const std::string& freq_unit) {
  cmd->add_option("--smooth-time", a.time,
                  "Gaussian smoothing of the map for display, sigma in " + time_unit)
      ->check(Range(0.0, 100.0));
  cmd->add_option("--smooth-freq", a.freq,
                  "Gaussian smoothing of the map for display, sigma in " + freq_unit)
      ->check(Range(0.0, 100.0));
}

void add_window_options(Command* cmd, WindowArgs& a, bool symmetric_flag) {
  cmd->add_option("--window", a.window,
                  "rectangular | hann | hamming | blackman | blackman_harris | flat_top | kaiser | "
                  "tukey [hann]");
  cmd->add_option("--beta", a.beta, "Kaiser beta [8.6]")->check(Range(0.0, 100.0));
  cmd->add_option("--alpha", a.alpha, "Tukey alpha [0.5]")->check(Range(0.0, 1.0));
  if (symmetric_flag)
    cmd->add_flag("--symmetric", a.symmetric, "Symmetric window instead of periodic (DFT-even)");
}

void add_hop_options(Command* cmd, HopArgs& a, const std::string& frame_flag,
                     const std::string& hop_default) {
  cmd->add_option("--hop", a.hop, fmt::format("Samples between frames [{}]", hop_default))
      ->check(Range(std::size_t{1}, kMaxLength));
  cmd->add_option("--overlap", a.overlap,
                  fmt::format("Overlap in samples, below {} (instead of --hop)", frame_flag))
      ->check(Range(std::size_t{0}, kMaxLength - 1));
}

void add_plot_options(Command* cmd, PlotArgs& a) {
  cmd->add_option("--png", a.png, "Also draw the result as a PNG picture");
  cmd->add_option("--svg", a.svg, "Also draw the result as an SVG picture");
  cmd->add_option("--width", a.width, "Picture width in pixels")
      ->check(Range(plot::kMinPictureSide, plot::kMaxPictureSide));
  cmd->add_option("--height", a.height, "Picture height in pixels")
      ->check(Range(plot::kMinPictureSide, plot::kMaxPictureSide));
  cmd->add_option("--cmap", a.cmap, "Colour map: viridis, magma or grey");
  cmd->add_option("--db-range", a.db_range,
                  "Colour range in dB below the maximum (default: automatic)")
      ->check(PositiveUpTo(1000.0));
  cmd->add_option("--title", a.title, "Picture title");
}

void add_input_options(Command* cmd, InputArgs& args, NonFinite nonfinite) {
  cmd->add_option("IN", args.path,
                  "Input signal: WAV, FLAC, AIFF, RF64, OGG (libsndfile), CSV (time column + "
                  "values, or one column with --fs) or NPY")
      ->required();
  cmd->add_option("--fs", args.sample_rate,
                  "Sample rate in Hz; required for CSV/NPY without a time axis, checked against "
                  "the file otherwise")
      ->check(PositiveUpTo(kMaxSampleRate));
  cmd->add_option("--channel", args.channel,
                  "Channel to analyse: 1-based index or column name (default: the first)");
  if (nonfinite == NonFinite::allowed) {
    cmd->add_flag("--allow-nonfinite", args.allow_nonfinite,
                  "Accept NaN/Inf samples instead of refusing the file; they propagate to the "
                  "frames (and bins) that hold them");
  }
}

io::Provenance provenance(const Command* cmd, const Globals& g) {
  io::Provenance p;
  p.command_line = g.command_line;
  p.parameters = cmd->parameters();
  return p;
}

void add_powertrain_options(Command* cmd, PowertrainArgs& args) {
  cmd->add_option("--config", args.config,
                  "Powertrain configuration (JSON, layout of the installed example "
                  "dct_powertrain.json); default: the built-in Table 1-3 parameters");
  cmd->add_option("--variant", args.variant,
                  "Differential inertia: consistent (J5B + i2^2 J5A + i3^2 J5C, kinematically "
                  "right) or paper (i2 J5A, reproduces Table 2); see docs/model.md")
      ->check(IsMember({"consistent", "paper"}));
}

void add_absorber_options(Command* cmd, AbsorberArgs& args) {
  cmd->add_option("--absorber", args.node,
                  "Put the configuration's tuned absorber (J_A, c_A) on this node, e.g. J2");
  cmd->add_option("--scheme", args.scheme,
                  "Absorber tuning: off, fixed (--freq), follow (100 % of --order) or modified "
                  "(0.7x at the lowest rpm to 1.3x at the highest, linear)")
      ->check(IsMember({"off", "fixed", "follow", "modified", "table"}));
  cmd->add_option("--order", args.order, "Engine order the absorber follows (default 2)")
      ->check(PositiveUpTo(1000.0));
  cmd->add_option("--freq", args.frequency, "Absorber frequency in Hz for --scheme fixed")
      ->check(PositiveUpTo(1e6));
}

}  // namespace sift::cli
