// SPDX-License-Identifier: GPL-2.0-or-later
#include "simd.hpp"

#include <atomic>

namespace sift::hht::detail {
namespace {

// One instruction-set switch: on where the CPU has the set, unless a test switched it off.
class IsaSwitch {
 public:
  explicit IsaSwitch(bool cpu) noexcept : cpu_(cpu), on_(cpu) {}
  [[nodiscard]] bool on() const noexcept { return on_.load(std::memory_order_relaxed); }
  bool set(bool want) noexcept { return on_.exchange(want && cpu_, std::memory_order_relaxed); }

 private:
  bool cpu_;
  std::atomic<bool> on_;
};

#if SIFT_HHT_X86_DISPATCH
#define SIFT_HHT_CPU_HAS(isa) (__builtin_cpu_supports(isa) != 0)
#else
#define SIFT_HHT_CPU_HAS(isa) false
#endif

IsaSwitch& avx2() noexcept {
  static IsaSwitch s{SIFT_HHT_CPU_HAS("avx2")};
  return s;
}

IsaSwitch& avx512() noexcept {
  static IsaSwitch s{SIFT_HHT_CPU_HAS("avx512f")};
  return s;
}

#undef SIFT_HHT_CPU_HAS

}  // namespace

bool avx2_enabled() noexcept { return avx2().on(); }

bool set_avx2_enabled(bool on) noexcept { return avx2().set(on); }

bool avx512_enabled() noexcept { return avx512().on() && avx2_enabled(); }

bool set_avx512_enabled(bool on) noexcept { return avx512().set(on); }

}  // namespace sift::hht::detail
