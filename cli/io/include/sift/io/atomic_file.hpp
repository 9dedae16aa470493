// SPDX-License-Identifier: GPL-2.0-or-later
#pragma once

#include <fstream>
#include <string>

namespace sift::io {

/// A file written under a temporary name in the target's folder and renamed into place by
/// commit(). Destroyed without commit() (an exception, an early return), it removes the
/// temporary: no half-written output is ever left where the result should be.
class AtomicFile {
 public:
  /// Throws Error if the target's folder does not exist or is not writable.
  explicit AtomicFile(std::string target);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  /// The temporary path, for writers (libsndfile) that open files themselves.
  [[nodiscard]] const std::string& temp_path() const noexcept { return temp_; }
  [[nodiscard]] const std::string& target() const noexcept { return target_; }
  /// A binary stream on the temporary file, opened on first use.
  std::ofstream& stream();
  /// Flushes, closes and renames onto the target. Throws Error on failure.
  void commit();

 private:
  std::string target_;
  std::string temp_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace sift::io
