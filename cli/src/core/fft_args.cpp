// SPDX-License-Identifier: GPL-2.0-or-later
#include "core/fft_args.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "core/errors.hpp"

namespace sift::cli {

void add_window_options(CLI::App* cmd, WindowArgs& a, bool symmetric_flag) {
  cmd->add_option("--window", a.window,
                  "rectangular | hann | hamming | blackman | blackman_harris | flat_top | kaiser | "
                  "tukey [hann]");
  cmd->add_option("--beta", a.beta, "Kaiser beta [8.6]");
  cmd->add_option("--alpha", a.alpha, "Tukey alpha [0.5]");
  if (symmetric_flag)
    cmd->add_flag("--symmetric", a.symmetric, "Symmetric window instead of periodic (DFT-even)");
}

void apply_window(const WindowArgs& a, fft::WindowSpec& w) {
  if (a.window) {
    try {
      w.kind = fft::parse_window(*a.window);
    } catch (const std::invalid_argument& e) {
      throw InputError(fmt::format("--window: {}", e.what()));
    }
  }
  if (a.beta) w.beta = *a.beta;
  if (a.alpha) w.alpha = *a.alpha;
  if (a.symmetric) w.symmetry = fft::Symmetry::symmetric;
}

void add_hop_options(CLI::App* cmd, HopArgs& a, const std::string& frame_flag,
                     const std::string& hop_default) {
  cmd->add_option("--hop", a.hop, fmt::format("Samples between frames [{}]", hop_default));
  cmd->add_option("--overlap", a.overlap,
                  fmt::format("Overlap in samples, below {} (instead of --hop)", frame_flag));
}

std::optional<std::size_t> resolve_hop(const HopArgs& a, std::size_t frame,
                                       const std::string& frame_flag) {
  if (a.hop && a.overlap) throw InputError("--hop and --overlap: give one of them, not both");
  if (a.hop) return a.hop;
  if (!a.overlap) return std::nullopt;
  if (*a.overlap >= frame)
    throw InputError(
        fmt::format("--overlap {} must be below {} {}", *a.overlap, frame_flag, frame));
  return frame - *a.overlap;
}

}  // namespace sift::cli
