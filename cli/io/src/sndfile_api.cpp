// SPDX-License-Identifier: GPL-2.0-or-later
#include "sndfile_api.hpp"

#include <dlfcn.h>
#include <fmt/core.h>

#include "sift/io/error.hpp"

#ifndef SIFT_SNDFILE_SONAME
#define SIFT_SNDFILE_SONAME "libsndfile.so.1"
#endif

namespace sift::io::detail {
namespace {

std::string load_error(const char* what) {
  const char* why = dlerror();
  return fmt::format("cannot read or write audio: {} {}: {} (Debian: apt-get install libsndfile1)",
                     what, SIFT_SNDFILE_SONAME, why != nullptr ? why : "unknown error");
}

template <class F>
void resolve(void* handle, const char* name, F& fn) {
  fn = reinterpret_cast<F>(dlsym(handle, name));
  if (fn == nullptr) throw Error(load_error(fmt::format("no {} in", name).c_str()));
}

SndfileApi load() {
  void* h = dlopen(SIFT_SNDFILE_SONAME, RTLD_NOW | RTLD_LOCAL);  // kept for the process's life
  if (h == nullptr) throw Error(load_error("cannot load"));
  SndfileApi api{};
  resolve(h, "sf_open", api.open);
  resolve(h, "sf_open_virtual", api.open_virtual);
  resolve(h, "sf_close", api.close);
  resolve(h, "sf_command", api.command);
  resolve(h, "sf_seek", api.seek);
  resolve(h, "sf_readf_double", api.readf_double);
  resolve(h, "sf_writef_double", api.writef_double);
  resolve(h, "sf_error", api.error);
  resolve(h, "sf_strerror", api.strerror);
  resolve(h, "sf_get_string", api.get_string);
  resolve(h, "sf_set_string", api.set_string);
  return api;
}

}  // namespace

const SndfileApi& sndfile() {
  static const SndfileApi api = load();  // a failure is retried at the next call
  return api;
}

}  // namespace sift::io::detail
