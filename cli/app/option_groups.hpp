// SPDX-License-Identifier: GPL-2.0-or-later
// The option groups the commands share, so that every command reads its input, decomposes,
// draws and simulates with the same options. Each fills a pipeline/ struct; what the struct
// means lives there.
#pragma once

#include <string>

#include "app/args.hpp"
#include "pipeline/decompose.hpp"
#include "pipeline/fft_settings.hpp"
#include "pipeline/figures.hpp"
#include "pipeline/globals.hpp"
#include "pipeline/inputs.hpp"
#include "pipeline/powertrain_config.hpp"
#include "sift/io/writers.hpp"

namespace sift::cli {

/// --max-memory SIZE on the program: sets io::set_memory_limit as soon as the command line is
/// read, before any command runs (also when given after the command: sift stft ... --max-memory).
void add_memory_limit_option(Command& program);

/// Whether a command can process NaN/Inf samples (the STFT family: they propagate to the
/// frames holding them) and so offers --allow-nonfinite; the decompositions cannot.
enum class NonFinite { refused, allowed };
/// --fs: the highest sample rate taken, Hz.
inline constexpr double kMaxSampleRate = 1e12;
/// IN, --fs, --channel and, where the command can honour it, --allow-nonfinite.
void add_input_options(Command* cmd, InputArgs& args, NonFinite nonfinite = NonFinite::refused);
/// The provenance of the running command: the command line and the value of every option of
/// `cmd` (defaults included).
[[nodiscard]] io::Provenance provenance(const Command* cmd, const Globals& g);

/// The decomposition options; `method_flag` names the method option (a command whose --method
/// means something else passes e.g. "--emd-method").
void add_emd_options(Command* cmd, EmdArgs& a, const std::string& method_flag = "--method");
/// --if, --bins, --fmin, --fmax, --log, --value, --decimate, --keep-unreliable, --spread.
void add_spectrum_options(Command* cmd, SpectrumArgs& a);

/// --smooth-time, --smooth-freq: display smoothing of the Hilbert-spectrum map (what `cmd`
/// draws or writes as a map); `time_unit` names what a time step is there ("time steps",
/// "time steps (rpm bins)").
void add_smooth_options(Command* cmd, SmoothArgs& a, const std::string& time_unit = "time steps",
                        const std::string& freq_unit = "frequency bins");

/// --window, --beta, --std, --alpha (and --symmetric when asked for).
void add_window_options(Command* cmd, WindowArgs& a, bool symmetric_flag = false);
/// --hop/--overlap for a frame option named `frame_flag`, whose default is `default_text`.
void add_hop_options(Command* cmd, HopArgs& a, const std::string& frame_flag,
                     const std::string& default_text);

/// --png, --svg, --width, --height, --cmap, --db-range, --title.
void add_plot_options(Command* cmd, PlotArgs& a);

/// --config FILE and --variant consistent|paper.
void add_powertrain_options(Command* cmd, PowertrainArgs& args);
/// --absorber NODE, --scheme, --order, --freq.
void add_absorber_options(Command* cmd, AbsorberArgs& args);

}  // namespace sift::cli
