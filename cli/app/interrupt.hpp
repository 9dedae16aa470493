// SPDX-License-Identifier: GPL-2.0-or-later
#pragma once

namespace sift::cli {

/// Makes Ctrl-C (SIGINT), SIGTERM and SIGHUP end the program cleanly: every unfinished
/// output (temporary files, a study folder being built) is removed, one line says so, and the
/// process ends by the same signal (so a shell sees it as interrupted). Outputs a commit is
/// moving when the signal comes are moved first: the run leaves the old files or the new
/// ones, never a mix. Also ignores SIGPIPE, so a reader that goes away makes a write fail
/// with a message instead of killing the process mid-output.
///
/// Call once, first thing in main(), before any thread starts: the signals are blocked in
/// every thread and taken by one thread of their own.
void install_interrupt_cleanup();

}  // namespace sift::cli
