// SPDX-License-Identifier: GPL-2.0-or-later
// Outputs that appear complete or not at all. Every file Sift writes is made under a hidden
// temporary name beside its target and moved into place by a rename; a folder of results (the
// study) is built the same way. Inside an OutputTransaction (transaction.hpp) the moves wait
// until the whole run has succeeded, so that one command's outputs land together or not at
// all; an interrupted run removes its temporaries (remove_temporaries_for_exit).
#pragma once

#include <fstream>
#include <string>

namespace sift::io {

/// A file written under a temporary name and moved onto its target by commit(). Destroyed
/// without commit() (an exception, an early return), it removes the temporary.
///
/// The target is resolved first: a symbolic link is written through (the link stays and
/// points at the new file); a FIFO or a character device (/dev/null, a terminal) is written
/// into at commit, from the finished temporary; a folder, a block device, a socket, and a
/// file this run reads (note_input) are refused.
class AtomicFile {
 public:
  /// Throws Error if the target cannot be written (see check_output_folder).
  explicit AtomicFile(std::string target);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  /// The temporary path, for writers (libsndfile, cairo) that open files themselves. The file
  /// exists (empty) from construction on.
  [[nodiscard]] const std::string& temp_path() const noexcept { return temp_; }
  /// The target as given.
  [[nodiscard]] const std::string& target() const noexcept { return target_; }
  /// A binary stream on the temporary file, opened on first use.
  std::ofstream& stream();
  /// Flushes and closes the temporary, then moves it into place — now, or when the current
  /// OutputTransaction commits. Throws Error on failure.
  void commit();

 private:
  std::string target_;  ///< as given (for messages)
  std::string dest_;    ///< where the data lands: symbolic links resolved
  std::string temp_;
  bool stream_target_ = false;  ///< dest_ is a FIFO or a character device
  int mode_ = -1;               ///< permissions of the file it replaces, kept
  std::ofstream out_;
  bool committed_ = false;
};

/// A folder of results built under a hidden temporary name and moved into place by commit().
/// Destroyed without commit(), it removes what was built.
///
/// A target that does not exist is made by renaming the finished folder. An existing target
/// (empty, or any when `replace` is true) keeps its own inode — a shell whose working folder
/// it is stays there: the results are built inside it, in a hidden folder, and at commit the
/// old entries are moved aside, the new ones moved in and the old ones removed.
class AtomicFolder {
 public:
  /// Throws Error if the target cannot be made: its parent is missing or not writable, it is
  /// a file, or it is not empty and `replace` is false.
  AtomicFolder(std::string target, bool replace);
  AtomicFolder(const AtomicFolder&) = delete;
  AtomicFolder& operator=(const AtomicFolder&) = delete;
  ~AtomicFolder();

  /// Where to write the results until commit().
  [[nodiscard]] const std::string& work_path() const noexcept { return work_; }
  /// Creates `folder` (inside work_path()) and its parents, as AtomicFile creates its
  /// temporaries: under the lock the interrupt cleanup takes, so that once a run is being
  /// interrupted this waits for the end of the process instead of making the folder again
  /// after the cleanup removed it.
  static void create_folders(const std::string& folder);
  /// Moves the results into place — now, or when the current OutputTransaction commits.
  void commit();

 private:
  std::string target_;  ///< as given (for messages)
  std::string dest_;    ///< absolute, normalised, without a trailing '/'
  std::string work_;
  bool in_place_ = false;  ///< the target exists: work_ is inside it
  bool committed_ = false;
};

}  // namespace sift::io
