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

bool cpu_avx512() noexcept {
#if SIFT_HHT_X86_DISPATCH
  return __builtin_cpu_supports("avx512f") != 0;
#else
  return false;
#endif
}

std::atomic<bool>& flag512() noexcept {
  static std::atomic<bool> on{cpu_avx512()};
  return on;
}

}  // namespace

bool avx2_enabled() noexcept { return flag().load(std::memory_order_relaxed); }

bool set_avx2_enabled(bool on) noexcept {
  return flag().exchange(on && cpu_avx2(), std::memory_order_relaxed);
}

bool avx512_enabled() noexcept {
  return flag512().load(std::memory_order_relaxed) && avx2_enabled();
}

bool set_avx512_enabled(bool on) noexcept {
  return flag512().exchange(on && cpu_avx512(), std::memory_order_relaxed);
}

}  // namespace sift::hht::detail
