// SPDX-License-Identifier: GPL-2.0-or-later
#pragma once

#include <string>

namespace sift::cli {

/// Options every command sees (set on the top-level command line).
struct Globals {
  bool quiet = false;        ///< --quiet: no progress bars, no chatter on stderr
  std::string command_line;  ///< argv joined, recorded in output headers
};

}  // namespace sift::cli
