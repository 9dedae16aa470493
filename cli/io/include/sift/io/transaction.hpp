// SPDX-License-Identifier: GPL-2.0-or-later
// One command's outputs as one unit, and the clean-up of an interrupted run.
//
// While an OutputTransaction is open, AtomicFile::commit() and AtomicFolder::commit() only
// finish their temporaries; the moves into place wait for OutputTransaction::commit(), which
// makes them all, in order, and undoes those made if one fails: the data file, its side file,
// its manifest and its picture land together, or none of them and every old file is kept.
// Without an open transaction (a library user writing one file) each commit moves at once.
#pragma once

#include <cstddef>
#include <string>

namespace sift::io {

class OutputTransaction {
 public:
  /// Opens the transaction; at most one is open at a time (else std::logic_error).
  OutputTransaction();
  OutputTransaction(const OutputTransaction&) = delete;
  OutputTransaction& operator=(const OutputTransaction&) = delete;
  /// Without commit(): removes every temporary staged in it; no target is touched.
  ~OutputTransaction();

  /// Moves every staged output into place, in the order staged; if a move fails, restores
  /// the targets already moved and throws Error naming the target that failed. Outputs to
  /// FIFOs and character devices are written last (they cannot be undone).
  void commit();
  /// True while a transaction is open.
  [[nodiscard]] static bool active() noexcept;
};

/// Records that this run reads PATH: an output naming the same file (by device and inode,
/// so also through another name or a link) is refused before anything is written.
void note_input(const std::string& path);

/// Removes every temporary file and folder of this process that has not been moved into
/// place, and returns how many. For the program's interrupt handler (a thread of its own,
/// not a signal handler): it waits for a commit in progress to finish, and after it returns
/// no new temporary can be created, so the caller must end the process.
std::size_t remove_temporaries_for_exit() noexcept;

}  // namespace sift::io
