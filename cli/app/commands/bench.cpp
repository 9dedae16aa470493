// SPDX-License-Identifier: GPL-2.0-or-later
// `sift bench NAME`: the benchmark family. Each benchmark registers itself with BenchRegistrar
// in its own file; this file only makes the parent command.
#include "app/command.hpp"

namespace {

void setup(sift::cli::Command& app, sift::cli::Globals& g) {
  auto* bench = app.add_subcommand(
      "bench", "Measure speed: ratios to FFTW measured in the same run (see docs/performance.md)");
  bench->require_subcommand(1);
  for (const auto& b : sift::cli::sorted(sift::cli::bench_registry())) b.setup(*bench, g);
}

const sift::cli::Registrar reg{"bench", 90, &setup};

}  // namespace
