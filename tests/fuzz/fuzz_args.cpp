// SPDX-License-Identifier: GPL-2.0-or-later
// libFuzzer target: the option parser. The input is a command line, its arguments separated by
// NUL bytes ("stft\0in.wav\0--frame\0abc"). Each run builds the program's real command tree
// (the program's own options as main.cpp declares them, then every registered command) with
// the commands' actions skipped (Actions::skip: CLI11 would run them as callbacks while
// parsing), and parses. A command line must either parse or end as main() ends it: --help or
// --version (exit 0), or one line "sift: ..." with exit code 2. Any exception out of the parse
// (an option check that throws, a CLI11 error that is not a ParseError), a message of several
// lines or one without the "sift: " prefix is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "app/args.hpp"
#include "app/command.hpp"
#include "app/option_groups.hpp"
#include "pipeline/globals.hpp"
#include "sift/io/limits.hpp"

// Each run builds a tree of some thousand options: ASan's allocation bookkeeping (the stack of
// every malloc, the fill of fresh blocks, a 256 MB quarantine to churn through) was two thirds of
// the time. Shorter allocation stacks, no fill and a smaller quarantine run 1.6x faster and
// still catch a use after free within an input (the tree is a few MB).
extern "C" const char* __asan_default_options() {
  return "malloc_context_size=4:max_malloc_fill_size=0:quarantine_size_mb=32";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args(1);
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == 0) {
      if (args.size() == 64) break;  // a command line of 64 arguments says all there is to say
      args.emplace_back();
    } else {
      args.back() += static_cast<char>(data[i]);
    }
  }
  if (size == 0) args.clear();

  // As main.cpp: -q/--quiet, --max-memory, one command required, fallthrough, the commands.
  sift::cli::Globals g;
  sift::cli::Parser parser("sift", "Sift (fuzzed)", sift::cli::Actions::skip);
  sift::cli::Command& root = parser.root();
  root.add_flag("-q,--quiet", g.quiet, "No progress bars or notes on stderr");
  sift::cli::add_memory_limit_option(root);
  root.require_subcommand(1);
  root.fallthrough();
  for (const auto& c : sift::cli::sorted(sift::cli::command_registry())) c.setup(root, g);

  const sift::cli::ParseOutcome o = parser.parse(args);
  sift::io::set_memory_limit(sift::io::kDefaultMemoryLimit);  // --max-memory sets it
  if (o.exit_code == 0) {
    if (!o.text.empty() && !o.to_stdout) std::abort();  // help and version go to stdout
    return 0;
  }
  if (o.exit_code != 2 || o.to_stdout) std::abort();
  if (o.text.rfind("sift: ", 0) != 0) std::abort();
  for (const char c : o.text) {
    if (static_cast<unsigned char>(c) < 0x20) std::abort();  // one line, nothing a terminal runs
  }
  return 0;
}
