// SPDX-License-Identifier: GPL-2.0-or-later
#include "simd.hpp"

#include <atomic>

namespace sift::hht::detail {
namespace {

bool cpu_avx2() noexcept {
#if SIFT_HHT_X86_DISPATCH
  return __builtin_cpu_supports("avx2") != 0;
#else
  return false;
#endif
}

std::atomic<bool>& flag() noexcept {
  static std::atomic<bool> on{cpu_avx2()};
  return on;
}

}  // namespace

bool avx2_enabled() noexcept { return flag().load(std::memory_order_relaxed); }

bool set_avx2_enabled(bool on) noexcept {
  return flag().exchange(on && cpu_avx2(), std::memory_order_relaxed);
}

}  // namespace sift::hht::detail
