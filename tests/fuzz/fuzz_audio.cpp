// SPDX-License-Identifier: GPL-2.0-or-later
// libFuzzer target: libsndfile-based reading of arbitrary bytes must return a well-formed
// Signal or throw sift::io::Error (a one-line message without control bytes); never crash, leak or
// hang.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "message_check.hpp"
#include "sift/io/error.hpp"
#include "sift/io/signal.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const auto s = sift::io::parse_audio(bytes, "fuzz.wav");
    if (s.channels.empty() || !(s.sample_rate > 0.0)) std::abort();
    for (const auto& c : s.channels) {
      if (c.size() != s.frames()) std::abort();
    }
  } catch (const sift::io::Error& e) {
    sift::fuzz::check_message(e.what());
  }
  return 0;
}
