// SPDX-License-Identifier: GPL-2.0-or-later
// What every fuzz target asserts of an error message: one line, not empty, no control bytes
// (whatever a hostile input holds, it reaches the message only through io::printable). A
// library's own exception (nlohmann-json's, std::filesystem's) is not an io::Error and would
// escape the target's catch, which libFuzzer reports as a crash; its text is not searched
// for, since a message may legitimately echo such words from the input.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string_view>

namespace sift::fuzz {

inline void check_message(std::string_view m) {
  if (m.empty()) std::abort();
  for (const char c : m) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7F) {
      std::fprintf(stderr, "message holds byte 0x%02x: ", u);  // the message, bytes as hex
      for (const char d : m) std::fprintf(stderr, "%02x", static_cast<unsigned char>(d));
      std::fprintf(stderr, "\n");
      std::abort();
    }
  }
}

}  // namespace sift::fuzz
