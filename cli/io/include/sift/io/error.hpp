// SPDX-License-Identifier: GPL-2.0-or-later
// The one error sift::io throws: a file that cannot be read, is malformed or truncated, or an
// output that cannot be written. The message is one line, "PATH: problem", and says how to fix
// it when it can. (The program maps it to exit code 2.)
#pragma once

#include <stdexcept>

namespace sift::io {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sift::io
