// SPDX-License-Identifier: GPL-2.0-or-later
// Reading JSON that a user hands to Sift (a powertrain configuration, an NPY side file, a
// simulator manifest): every problem nlohmann-json can report becomes one io::Error line,
// "NAME: line L, column C: problem", with nothing of the library's exception text
// ("[json.exception.parse_error.101] ...") and every echoed byte made printable.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace sift::io {

/// 1-based line and column (in bytes) of byte `offset` of `text`; an offset past the end is
/// the position just after the last byte.
struct TextPosition {
  std::size_t line = 1;
  std::size_t column = 1;
};
[[nodiscard]] TextPosition position_of(std::string_view text, std::size_t offset) noexcept;

/// Parses `text` (strict: one value, nothing but white space after it). Throws Error
/// "NAME: line L, column C: PROBLEM" for a syntax error, invalid UTF-8, a number out of the
/// range of a double ("number 1e999 is out of range"), or any other exception of the library.
[[nodiscard]] nlohmann::json parse_json(std::string_view text, const std::string& name);

/// check_readable(path), a memory estimate (a parsed document takes up to ~64 bytes per byte
/// of text), then parse_json of the whole file.
[[nodiscard]] nlohmann::json read_json_file(const std::string& path);

/// "a number", "a string", "an object", ... for messages about a value of the wrong type.
[[nodiscard]] const char* json_type_name(const nlohmann::json& j) noexcept;

}  // namespace sift::io
