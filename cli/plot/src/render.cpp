// SPDX-License-Identifier: GPL-2.0-or-later
// Rendering as callers see it: the memory check, the atomic file and its errors here; the layout
// and the drawing in the cairo backend (src/cairo/), loaded on first use (backend.cpp).
#include "sift/plot/render.hpp"

#include <fmt/core.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>

#include "backend.hpp"
#include "sift/io/atomic_file.hpp"
#include "sift/io/error.hpp"
#include "sift/io/limits.hpp"

namespace sift::plot {
namespace {

// The backend writes the picture through this onto the AtomicFile's stream, so that a failed
// write is reported with the OS's reason (errno) and the path.
struct FileSink {
  std::ofstream* out;
  int error = 0;  ///< errno of the first failed write

  static bool write(void* context, const unsigned char* data, std::size_t size) {
    auto* self = static_cast<FileSink*>(context);
    errno = 0;
    self->out->write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (*self->out) return true;
    if (self->error == 0) self->error = errno != 0 ? errno : EIO;
    return false;
  }
};

/// Lays out, checks the memory, draws through `draw` (the backend's png or svg) into an atomic
/// file and commits it.
template <class Draw>
void render_file(const Figure& fig, const std::string& path, double width, double height, bool svg,
                 Draw draw) {
  const detail::Backend& b = detail::backend();
  const FigureLayout L = b.layout(fig, width, height);
  check_render_memory(path, width, height, svg);
  io::AtomicFile out(path);  // Error naming the path and the reason when it cannot be made
  FileSink file{&out.stream()};
  const detail::ByteSink sink{&file, &FileSink::write};
  const std::string failed = draw(b, L, sink);
  if (!failed.empty()) {
    throw io::Error(fmt::format("{}: cannot write the {}: {}", path, svg ? "SVG" : "PNG",
                                file.error != 0 ? std::string(std::strerror(file.error)) : failed));
  }
  out.commit();
}

}  // namespace

FigureLayout compute_layout(const Figure& fig, double width, double height) {
  return detail::backend().layout(fig, width, height);
}

double render_bytes(double width, double height, bool svg) noexcept {
  const double pixels = width * height;
  // PNG: the image and a heat-map raster as large. SVG: heat-map rasters at twice the
  // resolution (4x the pixels), then compressed and base64-encoded into the file (about as
  // much again); the document itself is small.
  return svg ? 40.0 * pixels : 8.0 * pixels;
}

void check_render_memory(const std::string& path, double width, double height, bool svg) {
  io::check_memory(
      render_bytes(width, height, svg),
      fmt::format("{}: a {:g} x {:g} {} picture", path, width, height, svg ? "SVG" : "PNG"),
      "draw it smaller (--width, --height)");
}

void render_png(const Figure& fig, const std::string& path, int width, int height) {
  render_file(fig, path, width, height, false,
              [&](const detail::Backend& b, const FigureLayout& L, const detail::ByteSink& sink) {
                return b.png(fig, L, width, height, path, sink);
              });
}

void render_svg(const Figure& fig, const std::string& path, double width, double height) {
  render_file(fig, path, width, height, true,
              [&](const detail::Backend& b, const FigureLayout& L, const detail::ByteSink& sink) {
                return b.svg(fig, L, width, height, path, sink);
              });
}

std::string resolved_font_family() { return detail::backend().font_family(); }

}  // namespace sift::plot
