// SPDX-License-Identifier: GPL-2.0-or-later
// The interface between sift::plot and its picture backend, the module libsift_plot_cairo.so
// (src/cairo/): a table of functions the module returns from one C entry point. The module and
// the library are built together, by the same compiler against the same standard library, so the
// table passes C++ types (and the backend's exceptions: std::invalid_argument for a bad figure,
// std::runtime_error when cairo fails) across; kBackendAbi guards against a stale module.
#pragma once

#include <cstddef>
#include <string>

#include "sift/plot/figure.hpp"
#include "sift/plot/render.hpp"

#define SIFT_PLOT_BACKEND_EXPORT __attribute__((visibility("default")))

namespace sift::plot::detail {

/// Where the backend writes a picture's bytes; `write` returns false when the write failed (the
/// caller keeps the reason).
struct ByteSink {
  void* context;
  bool (*write)(void* context, const unsigned char* data, std::size_t size);
};

struct Backend {
  int abi;
  /// compute_layout().
  FigureLayout (*layout)(const Figure& fig, double width, double height);
  /// Draws `fig` laid out as `layout` and writes it to `sink`: an empty string, or cairo's
  /// reason when it could not be written. `path` only names the picture in messages.
  std::string (*png)(const Figure& fig, const FigureLayout& layout, int width, int height,
                     const std::string& path, const ByteSink& sink);
  std::string (*svg)(const Figure& fig, const FigureLayout& layout, double width, double height,
                     const std::string& path, const ByteSink& sink);
  /// resolved_font_family().
  std::string (*font_family)();
};

/// Bumped whenever Backend or the types it passes change.
inline constexpr int kBackendAbi = 1;
/// The module's file name and its entry point.
inline constexpr const char* kBackendFile = "libsift_plot_cairo.so";
inline constexpr const char* kBackendEntry = "sift_plot_cairo_backend";

/// The backend, loaded on first use (thread-safe); io::Error naming the places searched when
/// the module cannot be found or loaded.
[[nodiscard]] const Backend& backend();

}  // namespace sift::plot::detail

extern "C" SIFT_PLOT_BACKEND_EXPORT const sift::plot::detail::Backend* sift_plot_cairo_backend();
