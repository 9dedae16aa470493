// SPDX-License-Identifier: GPL-2.0-or-later
#include "sift/io/limits.hpp"

#include <fmt/core.h>

#include <atomic>
#include <cmath>

#include "sift/io/error.hpp"

namespace sift::io {
namespace {
std::atomic<std::uint64_t> g_limit{kDefaultMemoryLimit};
}  // namespace

std::uint64_t memory_limit() noexcept { return g_limit.load(std::memory_order_relaxed); }

void set_memory_limit(std::uint64_t bytes) noexcept {
  g_limit.store(bytes > 0 ? bytes : kDefaultMemoryLimit, std::memory_order_relaxed);
}

std::string format_bytes(double bytes) {
  if (!std::isfinite(bytes)) return "an unbounded amount";
  if (bytes < 1000.0) return fmt::format("{:.0f} B", bytes);
  static constexpr const char* kUnits[] = {"kB", "MB", "GB", "TB", "PB", "EB"};
  double v = bytes / 1000.0;
  int u = 0;
  while (v >= 1000.0 && u < 5) {
    v /= 1000.0;
    ++u;
  }
  if (v >= 1000.0) return fmt::format("{:.1e} B", bytes);
  return fmt::format("{:.1f} {}", v, kUnits[u]);
}

void check_memory(double bytes, std::string_view what, std::string_view hint) {
  const auto limit = static_cast<double>(memory_limit());
  if (!(bytes <= limit)) {  // also catches NaN
    throw Error(fmt::format("{} needs about {}, more than the {} memory limit (--max-memory){}{}",
                            what, format_bytes(bytes), format_bytes(limit),
                            hint.empty() ? "" : "; ", hint));
  }
}

}  // namespace sift::io
