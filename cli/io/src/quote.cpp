// SPDX-License-Identifier: GPL-2.0-or-later
#include "sift/io/quote.hpp"

#include <fmt/core.h>

namespace sift::io {
namespace {

/// Length of the valid UTF-8 sequence starting at s[i] (2-4), or 0 when it is not one
/// (overlong forms, surrogates and code points above U+10FFFF are not valid).
std::size_t utf8_sequence(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
  const auto cont = [&](std::size_t k) { return i + k < s.size() && (b(k) & 0xC0U) == 0x80U; };
  const unsigned c = b(0);
  // U+0080..U+009F (C1 controls, 0xC2 0x80..0x9F) are valid UTF-8 that some terminals obey
  // (CSI is U+009B): escaped like C0 controls.
  if (c == 0xC2U) return cont(1) && b(1) >= 0xA0U ? 2 : 0;
  if (c >= 0xC3U && c <= 0xDFU) return cont(1) ? 2 : 0;
  if (c >= 0xE0U && c <= 0xEFU) {
    if (!cont(1) || !cont(2)) return 0;
    if (c == 0xE0U && b(1) < 0xA0U) return 0;   // overlong
    if (c == 0xEDU && b(1) >= 0xA0U) return 0;  // surrogate
    return 3;
  }
  if (c >= 0xF0U && c <= 0xF4U) {
    if (!cont(1) || !cont(2) || !cont(3)) return 0;
    if (c == 0xF0U && b(1) < 0x90U) return 0;   // overlong
    if (c == 0xF4U && b(1) >= 0x90U) return 0;  // above U+10FFFF
    return 4;
  }
  return 0;
}

}  // namespace

std::string printable(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20U && c < 0x7FU) {
      out += static_cast<char>(c);
      ++i;
    } else if (c == '\n') {
      out += "\\n";
      ++i;
    } else if (c == '\r') {
      out += "\\r";
      ++i;
    } else if (c == '\t') {
      out += "\\t";
      ++i;
    } else if (const std::size_t n = c >= 0x80U ? utf8_sequence(s, i) : 0; n > 0) {
      out.append(s.substr(i, n));
      i += n;
    } else {
      out += fmt::format("\\x{:02x}", c);
      ++i;
    }
  }
  return out;
}

std::string quoted(std::string_view s, std::size_t max_bytes) {
  if (s.size() <= max_bytes) return "'" + printable(s) + "'";
  // Cut at a character boundary: back off over UTF-8 continuation bytes.
  std::size_t cut = max_bytes;
  while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0U) == 0x80U) --cut;
  return "'" + printable(s.substr(0, cut)) + "'...";
}

}  // namespace sift::io
