// SPDX-License-Identifier: GPL-2.0-or-later
// Free-text contract checks for the sim sources: the few messages that are not
// "<where>: <field> = <value> <allowed>" (an empty list, a cycle, a failed factorisation).
// Numbers in such a message go through detail::format_value (check.hpp), as everywhere else.
#pragma once

#include <stdexcept>
#include <string>

namespace sift::sim::detail {

/// Throws std::invalid_argument(msg).
[[noreturn]] inline void fail_text(const std::string& msg) { throw std::invalid_argument(msg); }

/// fail_text(msg) unless `ok`.
inline void require_text(bool ok, const std::string& msg) {
  if (!ok) fail_text(msg);
}

}  // namespace sift::sim::detail
