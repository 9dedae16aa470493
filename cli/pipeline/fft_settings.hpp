// SPDX-License-Identifier: GPL-2.0-or-later
// The framing options the fft commands share (sift stft, psd, peaks): the window with its
// parameters, and the hop given either directly or as an overlap. One declaration, one set of
// help texts and one set of error messages.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "sift/fft/window.hpp"

namespace sift::cli {

/// --window, --beta, --alpha and (optionally) --symmetric.
struct WindowArgs {
  std::optional<std::string> window;
  std::optional<double> beta, alpha;
  bool symmetric = false;
};
/// Overrides the fields of `w` that the options give; InputError for an unknown window.
void apply_window(const WindowArgs& a, fft::WindowSpec& w);

/// InputError unless `nfft` is 0 (the frame's length) or at least `frame` (given as `frame_flag`).
void check_nfft(std::size_t nfft, std::size_t frame, const std::string& frame_flag);
/// InputError when a frame of `frame` samples is longer than the `samples` of `input`.
void check_frame(std::size_t frame, std::size_t samples, const std::string& frame_flag,
                 const std::string& input);

/// --hop or --overlap (one of them).
struct HopArgs {
  std::optional<std::size_t> hop, overlap;
};
/// The hop the options give for a frame of `frame` samples, or empty when neither is given.
/// InputError when both are given or the overlap is not below the frame.
[[nodiscard]] std::optional<std::size_t> resolve_hop(const HopArgs& a, std::size_t frame,
                                                     const std::string& frame_flag);

}  // namespace sift::cli
