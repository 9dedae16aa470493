// SPDX-License-Identifier: GPL-2.0-or-later
// A random-number generator whose output is fully specified, so that noise-assisted EMD gives
// the same bits on every platform and standard library. std::normal_distribution is not used:
// its algorithm is implementation-defined.
//
//   seeding   SplitMix64 (Steele, Lea & Flood 2014) expands (seed, stream) into the state;
//   generator xoshiro256** 1.0 (Blackman & Vigna 2018);
//   uniform   the top 53 bits of a draw, mapped to (0, 1] or [0, 1);
//   normal    the Box-Muller transform, both values used in turn.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace sift::hht::detail {

class Rng {
 public:
  /// Stream `stream` of seed `seed`: distinct (seed, stream) pairs give independent-looking
  /// sequences. EEMD member i uses Rng(seed, i), whatever thread runs it.
  Rng(std::uint64_t seed, std::uint64_t stream) noexcept;

  /// Next raw 64-bit draw of xoshiro256**.
  std::uint64_t next() noexcept;
  /// Uniform on [0, 1), 53-bit resolution.
  double uniform() noexcept;
  /// Standard normal N(0, 1) by Box-Muller.
  double normal() noexcept;
  /// out[i] = scale * normal(), in order: the same values as successive normal() calls.
  void fill_normal(double* out, std::size_t n, double scale) noexcept;

 private:
  std::array<std::uint64_t, 4> s_{};
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace sift::hht::detail
