// SPDX-License-Identifier: GPL-2.0-or-later
// libFuzzer target: the powertrain configuration reader (JSON through io::parse_json, then the
// key-by-key checks) must either return parameters that validate, and that read back from
// their own JSON, or throw sift::io::Error (InputError is one) with a one-line message free of
// control bytes; never crash, leak, hang or let another exception (nlohmann-json's) out.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "message_check.hpp"
#include "pipeline/powertrain_config.hpp"
#include "sift/io/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto p = sift::cli::parse_powertrain_config(text, "fuzz.json");
    p.validate();
    const auto q =
        sift::cli::parse_powertrain_config(sift::cli::powertrain_to_json(p).dump(), "again.json");
    if (q.gears.size() != p.gears.size() || q.J1 != p.J1 || q.K5 != p.K5) std::abort();
  } catch (const sift::io::Error& e) {
    sift::fuzz::check_message(e.what());
  }
  return 0;
}
