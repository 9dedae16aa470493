// SPDX-License-Identifier: GPL-2.0-or-later
// The parallel skeleton shared by EEMD, CEEMDAN and ICEEMDAN: members are computed on any
// number of OpenMP threads, each in its own state, and reduced strictly in member order on the
// calling thread, so the floating-point sums, hence the results, are bitwise the same for 1, 2
// or N threads. Exceptions are caught in the workers and rethrown on the caller.
#pragma once

#include <omp.h>

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <optional>
#include <vector>

#include "sift/hht/decomposition.hpp"
#include "sift/hht/options.hpp"

namespace sift::hht::detail {

inline int resolve_threads(std::size_t threads) noexcept {
  return threads == 0 ? omp_get_max_threads() : static_cast<int>(threads);
}

/// For each member i in [0, count): work(i, state) in parallel, then reduce(i, state) in
/// increasing i, one at a time, on the calling thread. Members run in chunks of a few per
/// thread, each member in its own state (made once per slot with make()); a chunk's members are
/// handed to whichever thread is free (dynamic schedule), then reduced in order. work(i, .)
/// must not depend on what a state held before, so the result is the same for any thread
/// count; unlike an `ordered` loop, no thread waits for a slower one member by member, which
/// matters on a loaded machine (two threads were slower than one there).
template <class State, class Make, class Work, class Reduce>
void ordered_ensemble(std::size_t count, std::size_t threads, Make make, Work work, Reduce reduce) {
  if (count == 0) return;
  const int nthreads = resolve_threads(threads);
  const std::size_t slots =
      std::min<std::size_t>(count, 3 * static_cast<std::size_t>(nthreads > 0 ? nthreads : 1));
  std::vector<std::optional<State>> state(slots);
  for (auto& s : state) s.emplace(make());
  std::exception_ptr error;
  std::atomic<bool> failed{false};
  for (std::size_t start = 0; start < count && !failed.load(); start += slots) {
    const std::size_t end = std::min(count, start + slots);
    const auto span = static_cast<std::int64_t>(end - start);
#pragma omp parallel for num_threads(nthreads) schedule(dynamic, 1)
    for (std::int64_t j = 0; j < span; ++j) {
      if (failed.load()) continue;
      try {
        work(start + static_cast<std::size_t>(j), *state[static_cast<std::size_t>(j)]);
      } catch (...) {
#pragma omp critical(sift_hht_ensemble_error)
        {
          if (!error) error = std::current_exception();
        }
        failed.store(true);
      }
    }
    if (failed.load()) break;
    for (std::size_t i = start; i < end; ++i) reduce(i, *state[i - start]);
  }
  if (error) std::rethrow_exception(error);
}

/// Per-IMF statistics merged over members.
class StatsVote {
 public:
  void add(const ImfStats& s) noexcept {
    siftings_ = s.siftings > siftings_ ? s.siftings : siftings_;
    ++votes_[static_cast<std::size_t>(s.stop)];
    converged_ = converged_ && s.converged;
  }
  [[nodiscard]] ImfStats result() const noexcept {
    ImfStats r;
    r.siftings = siftings_;
    std::size_t best = 0;
    for (std::size_t k = 1; k < votes_.size(); ++k) {
      if (votes_[k] > votes_[best]) best = k;
    }
    r.stop = static_cast<SiftStop>(best);
    r.converged = converged_;
    return r;
  }
  [[nodiscard]] bool empty() const noexcept {
    for (auto v : votes_) {
      if (v != 0) return false;
    }
    return true;
  }

 private:
  unsigned siftings_ = 0;
  std::array<std::size_t, 6> votes_{};
  bool converged_ = true;
};

/// IMF count of every member of an ensemble: max_imfs if finite and non-zero, else automatic.
[[nodiscard]] std::size_t ensemble_imf_count(std::size_t n, std::size_t max_imfs) noexcept;

/// acc += v and, if acc2 is not null, acc2 += v^2, over n samples.
void accumulate(double* acc, double* acc2, const double* v, std::size_t n) noexcept;

/// std[i] = sqrt(max(0, acc2[i] / count - mean[i]^2)).
void finish_std(double* out, const double* acc2, const double* mean, std::size_t n,
                std::size_t count) noexcept;

}  // namespace sift::hht::detail
