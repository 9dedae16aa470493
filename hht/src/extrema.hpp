// SPDX-License-Identifier: GPL-2.0-or-later
// Extrema search on raw buffers, the inner stage of sifting: maxima, minima (plateaus at their
// middle) and zero crossings. The common case (no two equal neighbours, no exact zero) runs on
// bit masks, 64 samples per word; anything else falls back to a general scalar scan.
#pragma once

#include <cstddef>
#include <cstdint>

namespace sift::hht::detail {

/// How flat extrema and zero crossings are counted where the signal has equal neighbours or
/// exact zeros (elsewhere every rule gives the same extrema and crossings).
enum class ExtremaRule : unsigned char {
  sift,    ///< flat run between a rise and a fall: one extremum at its middle (half-integer for
           ///< an even run); zero crossings: sign changes, zeros skipped (also libeemd's)
  emdm,    ///< emd.m's extr: the run's middle sample, rounded up (MATLAB round of the 1-based
           ///< middle); zero crossings: x[i] x[i+1] < 0, plus one per run of exact zeros
  pyemd,   ///< PyEMD's 'simple': the middle rounded half to even; the first flat run is ignored
           ///< if it starts at sample 1, and one starting at sample 0 is judged by the signal's
           ///< last difference (d[-1], as the Python code indexes it); crossings as emdm
  strict,  ///< scipy's argrelextrema(np.greater): a flat run is never an extremum (emd 0.4)
};

struct ExtremaCounts {
  std::size_t maxima = 0;
  std::size_t minima = 0;
  std::size_t zero_crossings = 0;
  [[nodiscard]] std::size_t extrema() const noexcept { return maxima + minima; }
  /// Enough extrema for both envelopes: at least one of each kind and three in all.
  [[nodiscard]] bool siftable() const noexcept {
    return maxima >= 1 && minima >= 1 && maxima + minima >= 3;
  }
};

/// Output arrays for find_extrema. Each must hold n / 2 + 2 entries.
struct ExtremaOut {
  double* max_t;
  double* max_v;
  double* min_t;
  double* min_v;
};

/// Extrema and zero crossings of x[0..n). Positions in samples.
ExtremaCounts find_extrema(const double* x, std::size_t n, const ExtremaOut& out,
                           ExtremaRule rule = ExtremaRule::sift) noexcept;

/// Counts only (no output arrays).
ExtremaCounts count_extrema(const double* x, std::size_t n,
                            ExtremaRule rule = ExtremaRule::sift) noexcept;

/// The general scalar scan (any input: plateaus, zeros), the reference the fast paths must
/// reproduce exactly. `out` may be null (counts only).
ExtremaCounts find_extrema_general(const double* x, std::size_t n, const ExtremaOut* out,
                                   ExtremaRule rule = ExtremaRule::sift) noexcept;

/// The extrema search of a signal that is being written front to back (the fused sifting
/// pass): feed(x, avail) consumes whatever needs only x[0..avail), finish(x) the rest once all
/// of x[0..n) is written. The result equals find_extrema(x, n, ...) exactly; when the signal
/// has equal neighbours or exact zeros, finish() rescans it with find_extrema_general.
class ExtremaScanner {
 public:
  /// `out` may be null (counts only); otherwise its arrays must hold n / 2 + 2 entries.
  ExtremaScanner(std::size_t n, const ExtremaOut* out,
                 ExtremaRule rule = ExtremaRule::sift) noexcept
      : n_(n), out_(out), rule_(rule) {}
  void feed(const double* x, std::size_t avail) noexcept;
  ExtremaCounts finish(const double* x) noexcept;

 private:
  std::size_t n_;
  const ExtremaOut* out_;
  ExtremaRule rule_;
  std::size_t next_ = 0;      // first sample of the next 64-sample word
  std::uint64_t prev_p_ = 0;  // bit 0: x[next - 1] -> x[next] rises (0 before the first word)
  std::uint64_t prev_n_ = 0;  // bit 0: it falls
  std::uint64_t prev_s_ = 0;  // bit 0: x[next - 1] < 0
  bool special_ = false;      // a zero difference or an exact zero was seen
  ExtremaCounts c_{};
};

/// Moves each strict extremum at an integer position to the vertex of the parabola through it
/// and its neighbours; plateau middles are left alone.
void refine_parabolic(const double* x, std::size_t n, double* t, double* v,
                      std::size_t count) noexcept;

}  // namespace sift::hht::detail
