// SPDX-License-Identifier: GPL-2.0-or-later
// FFTW wisdom kept between runs. FFTW_ESTIMATE still searches FFTW's cost model for every plan
// (4-12 ms a plan at 1e4-1e6 points, a quarter of a cold `sift hht` of 1e4 samples); with the
// wisdom of an earlier run the same plans take a fifth to an eighth of that. The plans are the
// same ones (wisdom records the planner's choices), so results keep their bits.
//
// The cache is a file: $SIFT_FFTW_WISDOM when set ("off" turns the cache off), otherwise
// $XDG_CACHE_HOME/sift/fftw-wisdom-HOST or ~/.cache/sift/fftw-wisdom-HOST (wisdom is per
// machine). It is read just before the run's first plan (a run that plans nothing never opens
// it) and rewritten, atomically, after a successful run whose planner learnt something. A run
// that planned with FFTW_MEASURE (`sift stft --wisdom`) leaves it alone: measured wisdom would
// change which algorithm later estimate plans use. A cache that cannot be read or written is
// ignored: it only saves time.
#pragma once

#include <string>

namespace sift::cli {

/// The cache file for this process's environment, or "" when the cache is off.
[[nodiscard]] std::string wisdom_cache_path();

/// Registers the cache as sift::fft's wisdom source; call once at start-up (costs no I/O).
void start_wisdom_cache();
/// After a successful run: stores the planner's wisdom if it has grown. Never throws.
void finish_wisdom_cache() noexcept;

}  // namespace sift::cli
