// SPDX-License-Identifier: GPL-2.0-or-later
#include "pipeline/fft_settings.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "pipeline/errors.hpp"

namespace sift::cli {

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
