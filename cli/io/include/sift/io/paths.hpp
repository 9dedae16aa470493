// SPDX-License-Identifier: GPL-2.0-or-later
#pragma once

#include <string>

namespace sift::io {

/// Lower-case extension with the dot (".wav"), or "" when there is none.
[[nodiscard]] std::string extension_of(const std::string& path);

/// Throws Error unless PATH names a regular, readable, non-empty file: "no such file",
/// "is a folder", "permission denied", "is empty" — each naming the path.
void check_readable(const std::string& path);

/// Throws Error unless TARGET's folder exists and is writable and TARGET is not a folder.
void check_output_folder(const std::string& target);

}  // namespace sift::io
