// SPDX-License-Identifier: GPL-2.0-or-later
// libsndfile, loaded with dlopen the first time audio is read or written, so that a `sift` that
// reads no audio does not load it and the eight codec libraries beneath it (FLAC, Ogg, Vorbis,
// Opus, MPEG). <sndfile.h> gives the types and constants; its functions are called only through
// this table, never linked.
#pragma once

#include <sndfile.h>

namespace sift::io::detail {

struct SndfileApi {
  decltype(&::sf_open) open;
  decltype(&::sf_open_virtual) open_virtual;
  decltype(&::sf_close) close;
  decltype(&::sf_command) command;
  decltype(&::sf_seek) seek;
  decltype(&::sf_readf_double) readf_double;
  decltype(&::sf_writef_double) writef_double;
  decltype(&::sf_error) error;
  decltype(&::sf_strerror) strerror;
  decltype(&::sf_get_string) get_string;
  decltype(&::sf_set_string) set_string;
};

/// The library's functions, loaded on first use (thread-safe). io::Error naming the library and
/// the Debian package when it cannot be loaded.
[[nodiscard]] const SndfileApi& sndfile();

}  // namespace sift::io::detail
