// SPDX-License-Identifier: GPL-2.0-or-later
#include "sift/io/paths.hpp"

#include <fmt/core.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "sift/io/error.hpp"
#include "sift/io/quote.hpp"

namespace sift::io {
namespace fs = std::filesystem;

std::string extension_of(const std::string& path) {
  std::string ext;
  try {
    ext = fs::path(path).extension().string();
  } catch (const fs::filesystem_error&) {
    return {};
  }
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::uint64_t check_readable(const std::string& path) {
  const std::string where = printable(path);
  if (path.empty()) throw Error("an empty file name was given; name an input file");
  if (path.find('\0') != std::string::npos) {
    throw Error(fmt::format("{}: the file name holds a NUL byte; no file can have it", where));
  }
  // stat() follows symbolic links and opens nothing: a FIFO is recognised without blocking.
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    switch (err) {
      case ENOENT:
        throw Error(fmt::format("{}: no such file", where));
      case ENOTDIR:
        throw Error(fmt::format("{}: no such file (a part of the path is not a folder)", where));
      case EACCES:
        throw Error(
            fmt::format("{}: permission denied (a folder on the path is not searchable)", where));
      case ELOOP:
        throw Error(fmt::format("{}: too many levels of symbolic links (a link loop?)", where));
      case ENAMETOOLONG:
        throw Error(fmt::format("{}: the file name is too long", where));
      default:
        throw Error(fmt::format("{}: cannot be examined: {}", where, std::strerror(err)));
    }
  }
  constexpr const char* kHint = "sift reads regular files (save the stream to a file first)";
  if (S_ISDIR(st.st_mode)) throw Error(fmt::format("{}: is a folder, not a file", where));
  if (S_ISCHR(st.st_mode)) {
    throw Error(fmt::format("{}: is a character device, not a file; {}", where, kHint));
  }
  if (S_ISBLK(st.st_mode)) {
    throw Error(fmt::format("{}: is a block device, not a file; {}", where, kHint));
  }
  if (S_ISFIFO(st.st_mode)) {
    throw Error(fmt::format("{}: is a FIFO (named pipe), not a file; {}", where, kHint));
  }
  if (S_ISSOCK(st.st_mode))
    throw Error(fmt::format("{}: is a socket, not a file; {}", where, kHint));
  if (!S_ISREG(st.st_mode)) throw Error(fmt::format("{}: is not a regular file; {}", where, kHint));
  if (::access(path.c_str(), R_OK) != 0) throw Error(fmt::format("{}: permission denied", where));
  if (st.st_size <= 0) throw Error(fmt::format("{}: file is empty", where));
  return static_cast<std::uint64_t>(st.st_size);
}

}  // namespace sift::io
