// SPDX-License-Identifier: GPL-2.0-or-later
// Finding and loading the cairo backend (libsift_plot_cairo.so) the first time a figure is laid
// out or drawn. It is looked for, in order:
//   1. at $SIFT_PLOT_MODULE, when set (a path to the file);
//   2. in SIFT_PLOT_MODULE_RELDIR relative to the folder of the program (or shared object) this
//      code is linked into: ../lib/sift beside bin/ as installed, and the build tree is laid out
//      the same way (bin/ and tests/ beside lib/sift/), so a moved installation keeps working;
//   3. in SIFT_PLOT_MODULE_INSTALLDIR, the folder `cmake --install` puts it in.
#include "backend.hpp"

#include <dlfcn.h>
#include <fmt/core.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "sift/io/error.hpp"

#ifndef SIFT_PLOT_MODULE_RELDIR
#define SIFT_PLOT_MODULE_RELDIR "../lib/sift"
#endif
#ifndef SIFT_PLOT_MODULE_INSTALLDIR
#define SIFT_PLOT_MODULE_INSTALLDIR ""
#endif

namespace sift::plot::detail {
namespace {

namespace fs = std::filesystem;

/// The folders of the running program and of the object holding this function (the same for a
/// program linked with sift::plot; a Python extension's own folder otherwise).
std::vector<fs::path> own_folders() {
  std::vector<fs::path> out;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) out.push_back(exe.parent_path());
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&own_folders), &info) != 0 && info.dli_fname != nullptr) {
    const fs::path self = fs::weakly_canonical(fs::path(info.dli_fname), ec);
    if (!ec && self.has_parent_path() && (out.empty() || self.parent_path() != out.front())) {
      out.push_back(self.parent_path());
    }
  }
  return out;
}

std::vector<fs::path> candidates() {
  std::vector<fs::path> out;
  if (const char* env = std::getenv("SIFT_PLOT_MODULE"); env != nullptr && *env != '\0') {
    out.emplace_back(env);
    return out;  // an explicit choice is not second-guessed
  }
  for (const fs::path& dir : own_folders()) {
    out.push_back((dir / SIFT_PLOT_MODULE_RELDIR / kBackendFile).lexically_normal());
  }
  if (const fs::path installed(SIFT_PLOT_MODULE_INSTALLDIR); !installed.empty()) {
    out.push_back(installed / kBackendFile);
  }
  return out;
}

const Backend& load() {
  const std::vector<fs::path> places = candidates();
  std::string looked;
  for (const fs::path& p : places) {
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) {
      looked += (looked.empty() ? "" : ", ") + p.string();
      continue;
    }
    void* handle = dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL);  // kept for the process's life
    if (handle == nullptr) {
      const char* why = dlerror();
      throw io::Error(
          fmt::format("cannot load the picture module {}: {} (are cairo and fontconfig "
                      "installed? Debian: libcairo2 libfontconfig1)",
                      p.string(), why != nullptr ? why : "unknown error"));
    }
    using Entry = const Backend* (*)();
    auto entry = reinterpret_cast<Entry>(dlsym(handle, kBackendEntry));
    const Backend* b = entry != nullptr ? entry() : nullptr;
    if (b == nullptr || b->abi != kBackendAbi) {
      throw io::Error(fmt::format(
          "the picture module {} is not the one this sift was built with: reinstall Sift",
          p.string()));
    }
    return *b;
  }
  throw io::Error(fmt::format(
      "cannot draw pictures: the picture module {} was not found (looked at {}): reinstall Sift "
      "or set SIFT_PLOT_MODULE to its path",
      kBackendFile, looked));
}

}  // namespace

const Backend& backend() {
  static const Backend& b = load();  // thread-safe; a failure is retried at the next call
  return b;
}

}  // namespace sift::plot::detail
