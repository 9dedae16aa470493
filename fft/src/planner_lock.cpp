// SPDX-License-Identifier: GPL-2.0-or-later
#include "planner_lock.hpp"

namespace sift::fft::detail {

std::mutex& planner_mutex() noexcept {
  static std::mutex m;  // function-local static: initialised on first use, thread-safe (C++11)
  return m;
}

}  // namespace sift::fft::detail
