// SPDX-License-Identifier: GPL-2.0-or-later
#include "rng.hpp"

#include <cmath>
#include <numbers>

namespace sift::hht::detail {
namespace {

constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); }

std::uint64_t splitmix64(std::uint64_t& x) noexcept {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace

Rng::Rng(std::uint64_t seed, std::uint64_t stream) noexcept {
  // Mix the stream into the seed through one SplitMix64 step of its own, so that (s, i) and
  // (s + 1, i - 1) do not collide, then fill the state. SplitMix64 never yields an all-zero state
  // in four consecutive outputs, which xoshiro forbids.
  std::uint64_t x = seed;
  std::uint64_t mixed = splitmix64(x);
  std::uint64_t y = stream ^ 0xD1B54A32D192ED03ULL;
  mixed ^= splitmix64(y);
  for (auto& word : s_) word = splitmix64(mixed);
}

std::uint64_t Rng::next() noexcept {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Rng::uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

double Rng::normal() noexcept {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // u1 in (0, 1] so that log(u1) is finite.
  const double u1 = 1.0 - uniform();
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double a = 2.0 * std::numbers::pi * u2;
  spare_ = r * std::sin(a);
  has_spare_ = true;
  return r * std::cos(a);
}

void Rng::fill_normal(double* out, std::size_t n, double scale) noexcept {
  for (std::size_t i = 0; i < n; ++i) out[i] = scale * normal();
}

}  // namespace sift::hht::detail
