// SPDX-License-Identifier: GPL-2.0-or-later
// libFuzzer target: the NPY parser must return a consistent array or throw sift::io::Error (a
// one-line message without control bytes).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "message_check.hpp"
#include "sift/io/error.hpp"
#include "sift/io/npy.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const auto a = sift::io::parse_npy(bytes, "fuzz.npy");
    std::size_t count = 1;
    for (auto d : a.shape) count *= d;
    if (a.data.size() != count) std::abort();
  } catch (const sift::io::Error& e) {
    sift::fuzz::check_message(e.what());
  }
  return 0;
}
