// SPDX-License-Identifier: GPL-2.0-or-later
// Errors the CLI turns into exit codes: InputError (and std::invalid_argument from a library:
// a parameter out of range) -> exit 2; ComputeError (and any other std::exception) -> exit 1.
// Messages are one line, naming the input and the problem, and say how to fix it when they can.
#pragma once

#include <stdexcept>
#include <string>

#include "sift/io/error.hpp"

namespace sift::cli {

/// Bad input or usage: unreadable file, malformed data, absurd parameter. Exit code 2.
/// sift::io::Error (an unreadable, malformed or unwritable file) is one kind of it.
class InputError : public io::Error {
 public:
  using io::Error::Error;
};

/// A computation that ran but failed or did not converge. Exit code 1.
class ComputeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kExitOk = 0;
inline constexpr int kExitCompute = 1;
inline constexpr int kExitUsage = 2;

}  // namespace sift::cli
