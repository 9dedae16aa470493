// SPDX-License-Identifier: GPL-2.0-or-later
// SIMD support for the sifting kernels. The baseline is SSE2 (every x86-64 CPU); on x86-64
// with GCC or Clang, the hottest loops also have AVX2 clones chosen once at run time. Both use
// the same IEEE operations in the same order, and no FMA, so every path gives the same bits.
#pragma once

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SIFT_HHT_X86_DISPATCH 1
#include <immintrin.h>
#else
#define SIFT_HHT_X86_DISPATCH 0
#endif

namespace sift::hht::detail {

/// Whether the AVX2 clones run: the CPU has AVX2 and they are not switched off.
[[nodiscard]] bool avx2_enabled() noexcept;
/// Switches the AVX2 clones off (false) or back on where the CPU has AVX2 (true), for tests
/// that compare the paths. Returns the previous state.
bool set_avx2_enabled(bool on) noexcept;

}  // namespace sift::hht::detail
