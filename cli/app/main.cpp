// SPDX-License-Identifier: GPL-2.0-or-later
// The sift program: parses the command line with CLI11 and runs one registered command.
// Exit codes: 0 success, 1 computation failed, 2 usage or input error.
#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <exception>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <stdexcept>
#include <string>
#include <vector>

#include "app/args.hpp"
#include "app/command.hpp"
#include "app/interrupt.hpp"
#include "app/option_groups.hpp"
#include "app/wisdom_cache.hpp"
#include "pipeline/errors.hpp"
#include "sift/io/quote.hpp"
#include "sift/io/transaction.hpp"
#include "sift/version.hpp"

namespace {

// Freed memory stays with the process. sift runs one job and exits, and its jobs allocate and
// free signal-sized buffers over and over (benchmarks, ensembles, the study): with glibc's
// defaults every buffer over 128 kB is a fresh mmap, whose pages fault in (and are zeroed)
// again each time, which cost half the time of an EMD of 1e4 samples on a machine with
// expensive page faults (docs/performance.md). Buffers over 32 MB (glibc's ceiling) are still
// mapped afresh.
void keep_freed_memory() noexcept {
#if defined(__GLIBC__)
  (void)mallopt(M_MMAP_THRESHOLD, 32 << 20);
  (void)mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

/// Prints the one line of a failed run and returns its exit code. The message goes through
/// io::printable as a last line of defence: whatever text a library echoes (a node name typed
/// on the command line, a file's bytes) reaches the terminal without control characters.
int fail(const char* message, int code) {
  fmt::print(stderr, "sift: {}\n", sift::io::printable(message));
  return code;
}

/// The commands whose options the command line needs. Building every command's option tree is
/// more than half of what `sift --version` costs (9 M of 17 M instructions, the rest the dynamic
/// loader), so: the named command alone when the first word that is not a root option (nor the
/// value of --max-memory) is a command's name; none for a bare --version; all otherwise, for
/// the list of `sift --help` and the message of an unknown command.
std::vector<sift::cli::CommandEntry> commands_to_build(int argc, char** argv) {
  using sift::cli::CommandEntry;
  std::vector<CommandEntry> all = sift::cli::sorted(sift::cli::command_registry());
  bool version = false, help = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--") break;
    if (a == "-V" || a == "--version") version = true;
    if (a == "-h" || a == "--help") help = true;
    if (a == "--max-memory") {
      ++i;  // its value
      continue;
    }
    if (!a.empty() && a[0] == '-') continue;
    for (const CommandEntry& c : all) {
      if (a == c.name) return {c};
    }
    return all;  // an unknown word: the full table names it as such
  }
  if (version && !help) return {};
  return all;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace sift::cli;
  install_interrupt_cleanup();
  keep_freed_memory();
  Globals globals;
  for (int i = 0; i < argc; ++i) {
    if (i > 0) globals.command_line += ' ';
    globals.command_line += argv[i];
  }

  CLI::App app{
      "Sift: time-frequency analysis of vibration signals.\n"
      "EMD/EEMD/CEEMDAN/ICEEMDAN and the Hilbert-Huang transform, STFT spectrograms, and a\n"
      "torsional powertrain simulator (dual-clutch transmission) that feeds them.\n"
      "Run 'sift COMMAND --help' for the options of a command.",
      "sift"};
  app.set_version_flag("-V,--version", std::string("sift ") + SIFT_VERSION_STRING);
  app.add_flag("-q,--quiet", globals.quiet, "No progress bars or notes on stderr");
  app.option_defaults()->always_capture_default();  // provenance records every default
  app.require_subcommand(1);
  app.fallthrough();  // --quiet may come after the command name

  Command root{&app};
  add_memory_limit_option(root);
  for (const auto& c : commands_to_build(argc, argv)) c.setup(root, globals);

  try {
    // The commands run inside the parse (as CLI11 callbacks); everything they write lands
    // when it returns, together, or not at all.
    sift::io::OutputTransaction outputs;
    start_wisdom_cache();
    app.parse(argc, argv);
    outputs.commit();
  } catch (const CLI::ParseError& e) {
    return report_parse_error(app, e);  // help/version: 0; anything else one line and 2
  } catch (const sift::io::Error& e) {  // InputError is one
    return fail(e.what(), kExitUsage);
  } catch (const std::invalid_argument& e) {
    return fail(e.what(), kExitUsage);
  } catch (const ComputeError& e) {
    return fail(e.what(), kExitCompute);
  } catch (const std::bad_alloc&) {
    return fail("out of memory; try a shorter signal or coarser parameters", kExitCompute);
  } catch (const std::exception& e) {
    return fail(e.what(), kExitCompute);
  }
  finish_wisdom_cache();  // after the transaction: the cache is not one of the run's outputs
  return kExitOk;
}
