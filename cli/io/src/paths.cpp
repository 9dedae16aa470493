// SPDX-License-Identifier: GPL-2.0-or-later
#include "sift/io/paths.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "sift/io/error.hpp"

namespace sift::io {
namespace fs = std::filesystem;

std::string extension_of(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

void check_readable(const std::string& path) {
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw Error(fmt::format("{}: no such file", path));
  if (fs::is_directory(st)) throw Error(fmt::format("{}: is a folder, not a file", path));
  if (::access(path.c_str(), R_OK) != 0) {
    throw Error(fmt::format("{}: permission denied", path));
  }
  if (fs::is_regular_file(st) && fs::file_size(path, ec) == 0 && !ec) {
    throw Error(fmt::format("{}: file is empty", path));
  }
}

}  // namespace sift::io
