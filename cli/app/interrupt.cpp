// SPDX-License-Identifier: GPL-2.0-or-later
// The interrupt handler runs in a thread of its own, waiting in sigwait(), rather than in a
// signal handler: removing a folder tree and taking a lock are not async-signal-safe, and
// from a thread they are ordinary calls.
#include "app/interrupt.hpp"

#include <fmt/core.h>
#include <pthread.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <string>
#include <thread>

#include "sift/io/transaction.hpp"

namespace sift::cli {

void install_interrupt_cleanup() {
  (void)std::signal(SIGPIPE, SIG_IGN);
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread([set] {
    int sig = 0;
    if (sigwait(&set, &sig) != 0) return;
    const std::size_t removed = io::remove_temporaries_for_exit();
    // A progress bar may own the line: start a fresh one on a terminal.
    const char* fresh_line = ::isatty(STDERR_FILENO) == 1 ? "\n" : "";
    const char* abbrev = sigabbrev_np(sig);
    const std::string name = abbrev != nullptr ? fmt::format("SIG{}", abbrev) : "a signal";
    if (removed > 0) {
      fmt::print(stderr, "{}sift: interrupted by {}; {} unfinished output{} removed\n", fresh_line,
                 name, removed, removed == 1 ? "" : "s");
    } else {
      fmt::print(stderr, "{}sift: interrupted by {}\n", fresh_line, name);
    }
    std::fflush(stderr);
    // End by the same signal, with its default action, so the parent sees "killed by SIGINT".
    (void)std::signal(sig, SIG_DFL);
    sigset_t one;
    sigemptyset(&one);
    sigaddset(&one, sig);
    pthread_sigmask(SIG_UNBLOCK, &one, nullptr);
    (void)std::raise(sig);
    ::_exit(128 + sig);
  }).detach();
}

}  // namespace sift::cli
