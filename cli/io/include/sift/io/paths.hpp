// SPDX-License-Identifier: GPL-2.0-or-later
#pragma once

#include <cstdint>
#include <string>

namespace sift::io {

/// Lower-case extension with the dot (".wav"), or "" when there is none.
[[nodiscard]] std::string extension_of(const std::string& path);

/// Throws Error unless PATH names (after following symbolic links) a regular, readable,
/// non-empty file: "no such file", "is a folder", "is a character device" / "is a FIFO" /
/// "is a socket" (sift reads regular files only: a stream has no end to read to), "permission
/// denied", "is empty" — each naming the path (escaped by io::printable). Uses stat(), so a
/// FIFO is never opened. Returns the file's size in bytes.
std::uint64_t check_readable(const std::string& path);

/// Throws Error unless TARGET's folder exists and is writable and TARGET is not a folder.
void check_output_folder(const std::string& target);

}  // namespace sift::io
