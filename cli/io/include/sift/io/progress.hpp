// SPDX-License-Identifier: GPL-2.0-or-later
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace sift::io {

/// A progress bar on stderr: "label [#####.....] 52% 1.3 s". Drawn only when stderr is a
/// terminal and not silenced (--quiet); otherwise every call is a cheap no-op. update() may be
/// called from any thread (ensemble workers); redraws are rate-limited to 10 per second.
class Progress {
 public:
  Progress(std::string label, std::size_t total, bool enabled);
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress();  ///< finishes the line if it was drawn

  void update(std::size_t done);    ///< absolute count
  void advance(std::size_t n = 1);  ///< relative count
  void finish();

  /// True when bars should be drawn: stderr is a TTY and quiet is false.
  static bool wanted(bool quiet) noexcept;

 private:
  void draw(std::size_t done, bool final);
  std::string label_;
  std::size_t total_;
  bool enabled_;
  std::atomic<std::size_t> done_{0};
  std::mutex draw_mutex_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  bool drawn_ = false;
  bool finished_ = false;
};

}  // namespace sift::io
