// SPDX-License-Identifier: GPL-2.0-or-later
// Runs the built `sift` program (path in SIFT_EXE, set by tests/CMakeLists.txt for cli_tests)
// as a subprocess and captures its exit code, stdout and stderr, for end-to-end CLI tests.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

namespace sift::test {

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'')
      q += "'\\''";
    else
      q += c;
  }
  return q + "'";
}

/// A fresh empty folder under the build tree's test folder, removed by the destructor.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "sift-test-XXXXXX").string();
    std::vector<char> buf(tmpl.begin(), tmpl.end());
    buf.push_back('\0');
    if (mkdtemp(buf.data()) == nullptr) std::abort();
    path_ = buf.data();
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] std::string operator/(const std::string& name) const {
    return (path_ / name).string();
  }

 private:
  std::filesystem::path path_;
};

/// Runs `sift ARGS...` with stdin closed; stdout and stderr are captured through files.
inline RunResult run_sift(const std::vector<std::string>& args) {
#ifndef SIFT_EXE
#error "run_sift.hpp needs SIFT_EXE (cli_tests defines it)"
#endif
  TempDir io;
  std::string cmd = shell_quote(SIFT_EXE);
  for (const auto& a : args) cmd += " " + shell_quote(a);
  cmd += " </dev/null >" + shell_quote(io / "out") + " 2>" + shell_quote(io / "err");
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(io.path() / "out");
  r.err = slurp(io.path() / "err");
  return r;
}

/// Path of a file in the source tree, e.g. source_path("samples/tone.wav").
inline std::string source_path(const std::string& rel) {
  return (std::filesystem::path(SIFT_SOURCE_DIR) / rel).string();
}

}  // namespace sift::test
