// SPDX-License-Identifier: GPL-2.0-or-later
// The option groups of the EMD/HHT pipeline, shared by every command that decomposes a signal
// (sift hht, marginal, dominant; sift emd can adopt them): the decomposition (method, preset,
// stop rule, spline, boundary, ensemble) and the Hilbert spectrum (--if, the frequency grid,
// decimation).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>

#include "pipeline/globals.hpp"
#include "pipeline/inputs.hpp"
#include "sift/hht/blockwise.hpp"
#include "sift/hht/decomposition.hpp"
#include "sift/hht/instantaneous.hpp"
#include "sift/hht/options.hpp"
#include "sift/hht/spectrum.hpp"
#include "sift/io/channel_reader.hpp"
#include "sift/io/signal.hpp"

namespace sift::cli {

/// What `sift emd` takes: --method (or another name), --preset, --max-imfs, --stop,
/// --spline, --boundary, --ensemble, --noise, --seed, --threads.
struct EmdArgs {
  std::string method = "emd";  ///< emd | eemd | ceemdan | iceemdan
  std::string preset = "default";
  std::optional<std::size_t> max_imfs;
  std::optional<unsigned> max_siftings;
  std::string stop;    ///< fixed:N | snumber:S | fixh:S | sd:T | rilling:T1,T2,A | pyemd:T; empty =
                       ///< the preset's
  std::string spline;  ///< not-a-knot | natural | pchip | akima; empty = the preset's
  std::string boundary;  ///< mirror | linear | none | antisymmetric; empty = the preset's
  std::string mask;      ///< empty: no masks; "zc": automatic (emd 0.4); "F1,F2,...": Hz per IMF;
                         ///< "orders:O1,O2,...": masks that follow engine orders (needs rpm)
  std::size_t mask_phases = 4;
  double mask_amplitude = 1.0;
  std::size_t mask_refinements = 2;
  std::string mask_rule;  ///< emd | adaptive; empty: emd with --preset emd, adaptive otherwise
  /// Order masks: time | angle (hht::in_angle_domain) | auto (angle for --method emd on a shaft
  /// that turns throughout, time otherwise).
  std::string mask_domain = "auto";
  std::string rpm_column;  ///< shaft speed column (of IN, or of rpm_file) for order masks
  std::string rpm_file;    ///< another file holding the rpm column (same samples as IN)
  std::size_t ensemble = 100;
  double noise = 0.2;
  std::uint64_t seed = 0;
  std::size_t threads = 1;
};

/// The EMD options the arguments select (preset, then overrides), validated; InputError on a
/// malformed value.
[[nodiscard]] hht::EmdOptions emd_options(const EmdArgs& a);
/// One warning line each (unless quiet) when the energy leak exceeds 1.5 or IMFs hit the
/// sifting cap, saying what to try.
void warn_if_suspect(const hht::Decomposition& d, const Globals& g);
/// Decomposes x with the chosen method (warn_if_suspect on the result); ensembles draw a
/// progress bar unless quiet. `rpm` (one value per sample of x) is the shaft speed that
/// order masks (--mask orders:...) follow.
[[nodiscard]] hht::Decomposition decompose(std::span<const double> x, const EmdArgs& a,
                                           const Globals& g, double fs = 1.0,
                                           std::span<const double> rpm = {});

/// The decomposition's diagnostics as `sift emd --summary` writes them (and sift.emd's
/// Decomposition.stats): imf_count, stop, all_converged, the orthogonality indices with their
/// definitions, energy_leak, non_imfs, reconstruction_error and "imfs", one object per IMF
/// (imf, siftings, stop, converged, maxima, minima, zero_crossings, is_imf, energy_share).
[[nodiscard]] nlohmann::json decomposition_summary(const hht::Decomposition& d);

/// Whether the arguments ask for order-tracked masks (and so for a shaft speed).
[[nodiscard]] bool wants_rpm(const EmdArgs& a) noexcept;
/// The shaft speed order masks follow, one value per sample of ch: --rpm-column of --rpm-file,
/// or of the input signal itself; empty when no order masks are asked for. InputError when the
/// column is missing, does not match ch's samples and rate, or is not finite.
[[nodiscard]] std::vector<double> mask_rpm(const EmdArgs& a, const io::Signal& sig,
                                           const io::Channel& ch);
/// The --rpm-column (of --rpm-file or of the input signal), checked as for mask_rpm.
[[nodiscard]] std::vector<double> shaft_speed(const EmdArgs& a, const io::Signal& sig,
                                              const io::Channel& ch);
/// The input channel and, when order masks need it, the shaft speed beside it.
struct DecompositionInput {
  io::Channel channel;
  std::vector<double> rpm;
};
[[nodiscard]] DecompositionInput load_decomposition_input(const InputArgs& in, const EmdArgs& a);

/// --if, --bins, --fmin, --fmax, --log, --value, --decimate, --keep-unreliable.
struct SpectrumArgs {
  std::string if_method = "analytic";
  std::size_t bins = 256;
  double fmin = 0.0;
  double fmax = 0.0;  ///< 0 = fs / 2
  bool log = false;
  std::string value = "energy";
  std::size_t decimate = 0;  ///< 0 = automatic: about 2000 time steps
  bool keep_unreliable = false;
  bool spread = false;         ///< spread each sample over the bins its IF passes to the next
  std::string block = "auto";  ///< --block: auto | off | SECONDS kept per block
  double block_overlap = 0.0;  ///< --block-overlap, s; 0 = kBlockOverlap samples
};

/// --block auto decomposes block by block above this many samples (105 s at 20 kHz); shorter
/// signals are decomposed whole, as without the option.
inline constexpr std::size_t kBlockwiseAbove = std::size_t{1} << 21;
/// The automatic interior of a block, samples (6.6 s at 20 kHz).
inline constexpr std::size_t kBlockInterior = std::size_t{1} << 17;
/// The automatic overlap on each side of a block, samples (0.82 s at 20 kHz): 14 IMFs.
inline constexpr std::size_t kBlockOverlap = std::size_t{1} << 14;

/// Whether and how a signal of n samples at fs is decomposed block by block.
struct BlockPlan {
  bool blockwise = false;
  hht::BlockwiseOptions options;  ///< block, overlap and imfs resolved
};
/// --block as `s` asks for n samples at fs Hz: auto is block-wise above kBlockwiseAbove
/// samples unless `unsupported` (a reason, e.g. "--view orders") or the decomposition asks for
/// what the blocks cannot do (order masks, automatic masks); SECONDS forces it and refuses
/// (InputError) what it cannot do, naming the reason. K is --max-imfs (refused above what the
/// overlap holds) or hht::blockwise_imfs(overlap).
[[nodiscard]] BlockPlan block_plan(std::size_t n, double fs, const EmdArgs& e,
                                   const SpectrumArgs& s, const std::string& unsupported = {});

/// The block-wise Hilbert spectrum of `in`, read piece by piece: each block decomposed as
/// decompose() would (with K IMFs; ensembles seeded with --seed + the block's first sample),
/// one warning line for the blocks whose IMFs hit the sifting cap, a progress bar over the
/// blocks unless quiet. Refuses first (io::Error) what exceeds the memory limit.
[[nodiscard]] hht::HilbertSpectrum run_blockwise(io::ChannelReader& in, const EmdArgs& e,
                                                 const SpectrumArgs& s, const Globals& g,
                                                 const BlockPlan& plan, double dense_maps = 0.0);
[[nodiscard]] hht::InstantaneousOptions instantaneous_options(const SpectrumArgs& a, double fs);

/// --smooth-time, --smooth-freq: Gaussian smoothing of a Hilbert-spectrum map for display
/// (hht::gaussian_smooth), sigma in time steps and in frequency bins; 0 leaves a direction
/// alone. Only what is drawn or written as a map is smoothed, never what is measured on it.
struct SmoothArgs {
  double time = 0.0;
  double freq = 0.0;
  [[nodiscard]] bool wanted() const noexcept { return time > 0.0 || freq > 0.0; }
};
/// The map smoothed as `a` asks, or the map itself when nothing is asked (pass a temporary or
/// std::move to avoid a copy).
[[nodiscard]] fft::RowMatrix<double> smoothed(fft::RowMatrix<double> map, const SmoothArgs& a);
/// The spectrum options for n samples (resolves the automatic decimation).
[[nodiscard]] hht::HilbertSpectrumOptions spectrum_options(const SpectrumArgs& a, std::size_t n);

/// A channel through the whole pipeline: decomposition, instantaneous attributes, spectrum.
struct HhtRun {
  hht::Decomposition decomposition;
  hht::Instantaneous instantaneous;
  hht::HilbertSpectrum spectrum;
};
/// Refuses first (io::Error) when the decomposition and the spectrum, with `dense_maps` dense
/// steps x bins copies the caller will make (pipeline/budget.hpp), exceed the memory limit.
[[nodiscard]] HhtRun run_hht(const io::Channel& ch, const EmdArgs& e, const SpectrumArgs& s,
                             const Globals& g, std::span<const double> rpm = {},
                             double dense_maps = 0.0);

/// The Hilbert spectrum of the input channel, as the three spectrum commands compute it.
struct SpectrumRun {
  hht::HilbertSpectrum spectrum;
  std::size_t imfs = 0;  ///< of the decomposition (of each block, block-wise)
  std::string channel;   ///< its name
  std::optional<double> start_time;
  bool blockwise = false;
};
/// Block by block (run_blockwise, the channel read piece by piece) when block_plan says so,
/// otherwise run_hht on the whole channel (with the shaft speed of order masks).
[[nodiscard]] SpectrumRun spectrum_run(const InputArgs& in, const EmdArgs& e, const SpectrumArgs& s,
                                       const Globals& g, double dense_maps = 0.0);

}  // namespace sift::cli
