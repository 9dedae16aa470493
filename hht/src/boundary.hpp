// SPDX-License-Identifier: GPL-2.0-or-later
// End conditions of the envelopes: knots added before the first and after the last extremum.
#pragma once

#include <cstddef>
#include <vector>

#include "big_buffer.hpp"
#include "sift/hht/options.hpp"

namespace sift::hht::detail {

/// Knots of one envelope. The extrema search writes the interior knots from index `front`;
/// the boundary stage then adds knots in the room before and after them.
struct KnotBuffer {
  BigVector<double> t, v;
  std::size_t front = 0;  ///< where the interior knots start
  std::size_t first = 0;  ///< first knot after the boundary stage
  std::size_t count = 0;  ///< knots after the boundary stage

  /// Room for the extrema of n samples and `room` extra knots at each end.
  void reserve(std::size_t n, std::size_t room);
  [[nodiscard]] double* interior_t() noexcept { return t.data() + front; }
  [[nodiscard]] double* interior_v() noexcept { return v.data() + front; }
  [[nodiscard]] const double* knots_t() const noexcept { return t.data() + first; }
  [[nodiscard]] const double* knots_v() const noexcept { return v.data() + first; }
};

/// Knots each end may add, for `mirror_extrema` = N.
[[nodiscard]] constexpr std::size_t boundary_room(unsigned mirror_extrema) noexcept {
  return static_cast<std::size_t>(mirror_extrema) + 2;
}

/// Adds the end knots to both envelopes of x[0..n), whose interior maxima and minima are
/// already in `upper` and `lower`; sets first/count of both. Needs nmax >= 1 and nmin >= 1,
/// except under linear_extrapolation (any counts) and reflect_extrema (>= 2 of each).
/// `convention` picks the tool's behaviour where too few extrema are left to mirror
/// (Boundary::mirror): Sift and libeemd mirror what there is, PyEMD mirrors about the end
/// sample instead, and emd.m fails. Returns false when the envelopes cannot be built (emd.m's
/// error, which ends the sifting of that IMF).
bool add_boundary(const double* x, std::size_t n, Boundary mode, unsigned mirror_extrema,
                  Convention convention, KnotBuffer& upper, std::size_t nmax, KnotBuffer& lower,
                  std::size_t nmin);

}  // namespace sift::hht::detail
