// SPDX-License-Identifier: GPL-2.0-or-later
#include "sift/io/progress.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <string>

namespace sift::io {

bool Progress::wanted(bool quiet) noexcept { return !quiet && ::isatty(STDERR_FILENO) == 1; }

Progress::Progress(std::string label, std::size_t total, bool enabled)
    : label_(std::move(label)),
      total_(total),
      enabled_(enabled),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() {
  if (enabled_ && drawn_ && !finished_) finish();
}

void Progress::update(std::size_t done) {
  done_.store(done, std::memory_order_relaxed);
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  std::unique_lock lock(draw_mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;  // another thread is drawing; skip this frame
  if (drawn_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  draw(done, false);
}

void Progress::advance(std::size_t n) {
  const std::size_t done = done_.fetch_add(n, std::memory_order_relaxed) + n;
  if (enabled_) update(done);
}

void Progress::finish() {
  if (!enabled_ || finished_) return;
  std::lock_guard lock(draw_mutex_);
  draw(std::max(done_.load(), total_), true);
  finished_ = true;
}

void Progress::draw(std::size_t done, bool final) {
  constexpr int kWidth = 30;
  const double frac =
      total_ == 0 ? 1.0 : std::min(1.0, static_cast<double>(done) / static_cast<double>(total_));
  const int filled = static_cast<int>(frac * kWidth);
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  // The time left, once there is enough of a run to extrapolate from (a steady rate is the
  // assumption; every caller's unit of work is of roughly constant cost).
  std::string eta;
  if (!final && frac >= 0.01 && frac < 1.0 && secs >= 1.0) {
    eta = fmt::format(", ETA {:.0f} s", secs * (1.0 - frac) / frac);
  }
  // The trailing spaces wipe what a longer previous frame (a longer ETA) left on the line.
  fmt::print(stderr, "\r{} [{:#<{}}{:.<{}}] {:3.0f}% {:.1f} s{}{}", label_, "", filled, "",
             kWidth - filled, 100.0 * frac, secs, eta, final ? "        \n" : "   ");
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace sift::io
