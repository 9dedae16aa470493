// SPDX-License-Identifier: GPL-2.0-or-later
#include "pipeline/fft_settings.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "pipeline/errors.hpp"
#include "pipeline/inputs.hpp"
#include "sift/io/quote.hpp"

namespace sift::cli {

void apply_window(const WindowArgs& a, fft::WindowSpec& w) {
  if (a.window) {
    const auto kind = parse_name(fft::parse_window, *a.window);
    if (!kind) {
      std::vector<std::string> names;
      for (int k = 0; k <= static_cast<int>(fft::Window::tukey); ++k) {
        names.push_back(fft::to_string(static_cast<fft::Window>(k)));
      }
      throw InputError(fmt::format("--window {}: not a window; use one of {}",
                                   io::quoted(*a.window), fmt::join(names, ", ")));
    }
    w.kind = *kind;
  }
  if (a.beta) w.beta = *a.beta;
  if (a.alpha) w.alpha = *a.alpha;
  if (a.symmetric) w.symmetry = fft::Symmetry::symmetric;
}

void check_nfft(std::size_t nfft, std::size_t frame, const std::string& frame_flag) {
  if (nfft == 0 || nfft >= frame) return;
  throw InputError(
      fmt::format("--nfft {} is shorter than {} {}: give at least {} (zero padding), "
                  "or leave it out for the frame's length",
                  nfft, frame_flag, frame, frame));
}

void check_frame(std::size_t frame, std::size_t samples, const std::string& frame_flag,
                 const std::string& input) {
  if (frame <= samples) return;
  throw InputError(fmt::format("{} {} is longer than {} ({} samples): give at most {}", frame_flag,
                               frame, io::quoted(input), samples, samples));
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
