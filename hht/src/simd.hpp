// SPDX-License-Identifier: GPL-2.0-or-later
// SIMD support for the sifting kernels. The baseline is SSE2 (every x86-64 CPU); on x86-64
// with GCC or Clang, the hottest loops also have AVX2 clones, and the hottest (envelope
// evaluation) an AVX-512 one, chosen at run time. All use the same IEEE
// operations in the same order, and no FMA (hht is compiled with -ffp-contract=off), so every
// path gives the same bits.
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
/// Whether the AVX-512 clone runs: the CPU has AVX-512F and the AVX2 clones are on (switching
/// AVX2 off switches these off too, so tests compare every path with the SSE2 one).
[[nodiscard]] bool avx512_enabled() noexcept;
/// Switches the AVX-512 clone off or back on (where the CPU has it); returns the previous state.
bool set_avx512_enabled(bool on) noexcept;

}  // namespace sift::hht::detail
