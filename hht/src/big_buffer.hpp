// SPDX-License-Identifier: GPL-2.0-or-later
// Large working buffers on transparent huge pages.
//
// At 1e6 samples one sifting streams about 50 MB (the candidate, its knots, both splines'
// coefficients) through the caches, and in 4 kB pages the TLB misses and first-touch faults of
// that memory cost more than the arithmetic: 3.0-5.0 ns per sample and sifting against
// 2.0-2.9 ns at 1e5 (docs/performance.md). BigVector's storage of 4 MiB or more is aligned to
// 2 MiB, rounded up to whole 2 MiB pages and marked MADV_HUGEPAGE before anything touches it,
// so the kernel backs it with huge pages where it can. Smaller buffers are plain operator new.
// Only the placement changes, never the arithmetic. advise_huge_pages() gives the same hint for
// the aligned interior of memory allocated elsewhere (a result's Eigen matrix).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace sift::hht::detail {

inline constexpr std::size_t kHugePage = std::size_t{2} << 20U;
/// Below this a buffer is not worth a huge page of its own.
inline constexpr std::size_t kHugeMinimum = std::size_t{4} << 20U;

/// Asks for transparent huge pages on the whole 2 MiB pages inside [p, p + bytes). A hint only:
/// nothing changes where the kernel declines or has none.
inline void advise_huge_pages(void* p, std::size_t bytes) noexcept {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (bytes < kHugeMinimum) return;
  const auto begin = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t first = (begin + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t last = (begin + bytes) & ~(kHugePage - 1);
  if (last > first) {
    // NOLINTNEXTLINE(performance-no-int-to-ptr): madvise takes the address as a pointer
    (void)madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
  }
#else
  (void)p;
  (void)bytes;
#endif
}

template <class T>
class HugePageAllocator {
 public:
  using value_type = T;
  HugePageAllocator() noexcept = default;
  template <class U>
  explicit HugePageAllocator(const HugePageAllocator<U>& /*other*/) noexcept {}

  [[nodiscard]] T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHugeMinimum) return static_cast<T*>(::operator new(bytes));
    const std::size_t whole = (bytes + kHugePage - 1) & ~(kHugePage - 1);
    void* p = std::aligned_alloc(kHugePage, whole);
    if (p == nullptr) throw std::bad_alloc();
    advise_huge_pages(p, whole);
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kHugeMinimum) {
      ::operator delete(p);
    } else {
      std::free(p);  // NOLINT(cppcoreguidelines-no-malloc): allocated by std::aligned_alloc
    }
  }

  template <class U>
  bool operator==(const HugePageAllocator<U>& /*other*/) const noexcept {
    return true;
  }
};

/// A std::vector whose large storage lies on huge pages (see above).
template <class T>
using BigVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace sift::hht::detail
