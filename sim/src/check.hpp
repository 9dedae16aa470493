// SPDX-License-Identifier: GPL-2.0-or-later
// Contract checks shared by the sim sources.
#pragma once

#include <stdexcept>
#include <string>

namespace sift::sim::detail {

[[noreturn]] inline void fail(const std::string& msg) { throw std::invalid_argument(msg); }

inline void require(bool ok, const std::string& msg) {
  if (!ok) fail(msg);
}

}  // namespace sift::sim::detail
