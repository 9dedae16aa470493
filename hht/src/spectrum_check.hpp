// SPDX-License-Identifier: GPL-2.0-or-later
// Contract failures of the spectrum functions, in the module's message format.
#pragma once

#include <sstream>
#include <stdexcept>

namespace sift::hht::detail {

/// Throws std::invalid_argument("hht::<where>: <field> = <value> not in <range>").
template <class T>
[[noreturn]] void spectrum_fail(const char* where, const char* field, const T& value,
                                const char* range) {
  std::ostringstream os;
  os.precision(17);
  os << "hht::" << where << ": " << field << " = " << value << " not in " << range;
  throw std::invalid_argument(os.str());
}

}  // namespace sift::hht::detail
