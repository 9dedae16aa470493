// SPDX-License-Identifier: GPL-2.0-or-later
// A library's name parser (parse_<enum>) turned into an optional, so that the caller refuses a
// name in the words of its own option or configuration key. Header-only and free of the analysis
// libraries: the powertrain configuration reader (and its fuzzer) use it on sift::sim alone.
#pragma once

#include <optional>
#include <stdexcept>
#include <string_view>

namespace sift::cli {

/// `parse(text)` (a library's parse_<enum>), or empty where it refuses the name: the caller says
/// what is wrong in the words of its option or configuration key.
template <class E>
[[nodiscard]] std::optional<E> parse_name(E (*parse)(std::string_view), std::string_view text) {
  try {
    return parse(text);
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
}

}  // namespace sift::cli
