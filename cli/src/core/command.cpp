// SPDX-License-Identifier: GPL-2.0-or-later
#include "core/command.hpp"

namespace sift::cli {

std::vector<CommandEntry>& command_registry() {
  static std::vector<CommandEntry> registry;
  return registry;
}

Registrar::Registrar(const char* name, int order, SetupFn setup) {
  command_registry().push_back({name, order, setup});
}

}  // namespace sift::cli
