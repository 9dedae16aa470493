// SPDX-License-Identifier: GPL-2.0-or-later
// libFuzzer target: the NPY parser must return a consistent array or throw InputError.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/errors.hpp"
#include "io/npy.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const auto a = sift::cli::parse_npy(bytes, "fuzz.npy");
    std::size_t count = 1;
    for (auto d : a.shape) count *= d;
    if (a.data.size() != count) std::abort();
  } catch (const sift::cli::InputError&) {
  }
  return 0;
}
