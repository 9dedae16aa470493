// SPDX-License-Identifier: GPL-2.0-or-later
// How a sift command plugs into the program. Each command lives in one file of
// cli/app/commands/ and registers itself at static-initialisation time:
//
//   namespace {
//   void setup(sift::cli::Command& app, sift::cli::Globals& g) {
//     auto* cmd = app.add_subcommand("info", "Describe a signal file");
//     ... options ...
//     cmd->callback([=, &g] { ... });   // throw sift::cli::InputError on bad input
//   }
//   const sift::cli::Registrar reg{"info", 10, &setup};
//   }
//
// `order` sorts the commands in `sift --help` (10s: I/O, 20s: fft, 30s: hht, 40s: sim,
// 50s: plots, 90s: bench).
#pragma once

#include <string>
#include <vector>

#include "app/args.hpp"
#include "pipeline/globals.hpp"

namespace sift::cli {

using SetupFn = void (*)(Command& app, Globals& globals);

struct CommandEntry {
  const char* name;
  int order;
  SetupFn setup;
};

/// All registered commands, sorted by (order, name) when read.
std::vector<CommandEntry>& command_registry();

struct Registrar {
  Registrar(const char* name, int order, SetupFn setup);
};

/// `sift bench NAME` sub-commands register the same way, on the `bench` command's App:
///   const sift::cli::BenchRegistrar reg{"stft", 20, &setup_bench_stft};
/// where setup_bench_stft(Command& bench, Globals&) calls bench.add_subcommand("stft", ...).
std::vector<CommandEntry>& bench_registry();

struct BenchRegistrar {
  BenchRegistrar(const char* name, int order, SetupFn setup);
};

/// Sorted copy of a registry, by (order, name).
[[nodiscard]] std::vector<CommandEntry> sorted(std::vector<CommandEntry> entries);

}  // namespace sift::cli
