// SPDX-License-Identifier: GPL-2.0-or-later
#include "app/command.hpp"

#include <algorithm>
#include <cstring>

namespace sift::cli {

std::vector<CommandEntry>& command_registry() {
  static std::vector<CommandEntry> registry;
  return registry;
}

Registrar::Registrar(const char* name, int order, SetupFn setup) {
  command_registry().push_back({name, order, setup});
}

std::vector<CommandEntry>& bench_registry() {
  static std::vector<CommandEntry> registry;
  return registry;
}

BenchRegistrar::BenchRegistrar(const char* name, int order, SetupFn setup) {
  bench_registry().push_back({name, order, setup});
}

std::vector<CommandEntry> sorted(std::vector<CommandEntry> entries) {
  std::sort(entries.begin(), entries.end(), [](const CommandEntry& a, const CommandEntry& b) {
    return a.order != b.order ? a.order < b.order : std::strcmp(a.name, b.name) < 0;
  });
  return entries;
}

}  // namespace sift::cli
