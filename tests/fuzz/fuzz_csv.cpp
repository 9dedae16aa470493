// SPDX-License-Identifier: GPL-2.0-or-later
// libFuzzer target: the CSV reader must either return a well-formed Signal or throw
// sift::io::Error (a one-line message without control bytes), for any bytes; never crash, leak or
// hang.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "message_check.hpp"
#include "sift/io/error.hpp"
#include "sift/io/signal.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (int variant = 0; variant < 2; ++variant) {
    sift::io::ReadOptions ro;
    if (variant == 1) ro.sample_rate = 100.0;
    try {
      const auto s = sift::io::parse_csv(text, "fuzz.csv", ro);
      if (s.channels.empty() || s.channel_names.size() != s.channels.size()) std::abort();
      for (const auto& c : s.channels) {
        if (c.size() != s.frames()) std::abort();
      }
      if (!(s.sample_rate > 0.0)) std::abort();
      (void)sift::io::select_channel(s, "1");
    } catch (const sift::io::Error& e) {
      sift::fuzz::check_message(e.what());
    }
  }
  return 0;
}
