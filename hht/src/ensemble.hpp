// SPDX-License-Identifier: GPL-2.0-or-later
// The parallel skeleton shared by EEMD, CEEMDAN and ICEEMDAN: members are computed on any
// number of OpenMP threads, each in its own state, and reduced strictly in member order, one at
// a time, so the floating-point sums, hence the results, are bitwise the same for 1, 2 or N
// threads. Exceptions are caught in the workers and rethrown on the caller.
#pragma once

#include <omp.h>

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "sift/hht/decomposition.hpp"
#include "sift/hht/options.hpp"

namespace sift::hht::detail {

inline int resolve_threads(std::size_t threads) noexcept {
  return threads == 0 ? omp_get_max_threads() : static_cast<int>(threads);
}

/// For each member i in [0, count): work(i, state) in parallel, then reduce(i, state) in
/// increasing i, one at a time. Members are handed out in increasing order to whichever thread
/// is free; each runs in one of a ring of a few states per thread (made once per slot with
/// make(); member i uses slot i % slots, free again once member i - slots has been reduced).
/// Whichever thread finishes a member then reduces, in order, every member that is done, unless
/// another thread is reducing already (then it goes on working): no barrier between members and
/// no thread that only reduces, so no thread waits for a slower one, and a member is mostly
/// reduced by the thread that computed it, while its IMFs are still in that core's cache (on
/// the calling thread alone, a member computed on the other core was read back through the
/// shared cache: 1.64x on two threads at 10 fixed siftings). work(i, .) must not depend on what
/// a state held before, so the result is the same for any thread count.
template <class State, class Make, class Work, class Reduce>
void ordered_ensemble(std::size_t count, std::size_t threads, Make make, Work work, Reduce reduce) {
  if (count == 0) return;
  const int nthreads = resolve_threads(threads);
  const std::size_t slots =
      std::min<std::size_t>(count, 3 * static_cast<std::size_t>(nthreads > 0 ? nthreads : 1));
  std::vector<std::optional<State>> state(slots);
  for (auto& s : state) s.emplace(make());
  // done[s]: 1 + the last member whose work in slot s has finished (0: none yet).
  const std::unique_ptr<std::atomic<std::size_t>[]> done(new std::atomic<std::size_t>[slots]);
  for (std::size_t s = 0; s < slots; ++s) done[s].store(0, std::memory_order_relaxed);
  std::atomic<std::size_t> next{0};     // the next member to hand out
  std::atomic<std::size_t> reduced{0};  // members reduced so far
  std::atomic<bool> reducing{false};    // a thread is in drain()
  std::exception_ptr error;
  std::atomic<bool> failed{false};
  const auto fail = [&](std::exception_ptr e) {
#pragma omp critical(sift_hht_ensemble_error)
    {
      if (!error) error = std::move(e);
    }
    failed.store(true);
  };
  // Reduces, in order, the members whose work is done, unless another thread is doing so.
  const auto drain = [&] {
    if (reducing.exchange(true, std::memory_order_acquire)) return;
    for (std::size_t r = reduced.load(std::memory_order_relaxed); r < count; ++r) {
      if (failed.load() || done[r % slots].load(std::memory_order_acquire) != r + 1) break;
      try {
        reduce(r, *state[r % slots]);
      } catch (...) {
        fail(std::current_exception());
        break;
      }
      reduced.store(r + 1, std::memory_order_release);
    }
    reducing.store(false, std::memory_order_release);
  };
#pragma omp parallel num_threads(nthreads)
  {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= count || failed.load()) break;
      while (reduced.load(std::memory_order_acquire) + slots <= i && !failed.load()) {
        drain();
        if (reduced.load(std::memory_order_acquire) + slots <= i) std::this_thread::yield();
      }
      if (failed.load()) break;
      try {
        work(i, *state[i % slots]);
      } catch (...) {
        fail(std::current_exception());
        break;
      }
      done[i % slots].store(i + 1, std::memory_order_release);
      drain();
    }
    // The last members: whoever is free reduces them (a member done after a drain() that
    // stopped short of it is picked up here).
    while (reduced.load(std::memory_order_acquire) < count && !failed.load()) {
      drain();
      if (reduced.load(std::memory_order_acquire) < count) std::this_thread::yield();
    }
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
  std::array<std::size_t, kSiftStopCount> votes_{};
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
