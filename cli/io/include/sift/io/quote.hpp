// SPDX-License-Identifier: GPL-2.0-or-later
// Making untrusted text safe to print. Error messages name the input and often echo part of it
// (a cell of a CSV, a path, an option value); printed raw, bytes from a file can move the
// cursor, recolour or clear the user's terminal (ANSI escapes), overwrite the line (a carriage
// return) or cut the message short (a NUL). Everything a message echoes goes through these.
#pragma once

#include <string>
#include <string_view>

namespace sift::io {

/// `s` with every byte that is not printable escaped: \n \r \t as themselves, other control
/// bytes (including NUL and ESC), DEL, C1 controls (U+0080..U+009F, which some terminals
/// obey) and bytes that are not part of valid UTF-8 as \xHH.
/// Valid multi-byte UTF-8 (a path in Greek, "µm") passes unchanged.
[[nodiscard]] std::string printable(std::string_view s);

/// printable(s) in single quotes, and truncated to `max_bytes` of input (with "...") so that a
/// 1 MB line in a file does not become a 1 MB error message.
[[nodiscard]] std::string quoted(std::string_view s, std::size_t max_bytes = 80);

}  // namespace sift::io
