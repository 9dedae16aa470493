// SPDX-License-Identifier: GPL-2.0-or-later
#include "sift/io/atomic_file.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "sift/io/error.hpp"
#include "sift/io/paths.hpp"

namespace sift::io {
namespace fs = std::filesystem;

void check_output_folder(const std::string& target) {
  if (target.empty()) throw Error("output path is empty; give a file name with -o");
  const fs::path p(target);
  fs::path dir = p.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw Error(fmt::format("{}: output folder '{}' does not exist; create it first", target,
                            dir.string()));
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw Error(fmt::format("{}: output folder '{}' is not writable", target, dir.string()));
  }
  if (fs::is_directory(p, ec)) {
    throw Error(fmt::format("{}: is a folder; give a file name", target));
  }
}

AtomicFile::AtomicFile(std::string target) : target_(std::move(target)) {
  check_output_folder(target_);
  static std::atomic<unsigned> counter{0};
  const fs::path p(target_);
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  temp_ =
      (dir / fmt::format(".{}.tmp-{}-{}", p.filename().string(), ::getpid(), counter++)).string();
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    if (out_.is_open()) out_.close();
    std::remove(temp_.c_str());
  }
}

std::ofstream& AtomicFile::stream() {
  if (!out_.is_open()) {
    out_.open(temp_, std::ios::binary | std::ios::trunc);
    if (!out_) {
      throw Error(
          fmt::format("{}: cannot create a temporary file: {}", target_, std::strerror(errno)));
    }
  }
  return out_;
}

void AtomicFile::commit() {
  if (out_.is_open()) {
    out_.flush();
    const bool good = static_cast<bool>(out_);
    out_.close();
    if (!good) throw Error(fmt::format("{}: write failed (disk full?)", target_));
  }
  std::error_code ec;
  if (!fs::exists(temp_, ec)) {
    throw Error(fmt::format("{}: nothing was written", target_));
  }
  if (std::rename(temp_.c_str(), target_.c_str()) != 0) {
    throw Error(fmt::format("{}: cannot move the finished file into place: {}", target_,
                            std::strerror(errno)));
  }
  committed_ = true;
}

}  // namespace sift::io
