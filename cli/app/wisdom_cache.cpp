// SPDX-License-Identifier: GPL-2.0-or-later
#include "app/wisdom_cache.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "sift/fft/plan.hpp"
#include "sift/io/atomic_file.hpp"

namespace sift::cli {
namespace {

constexpr std::size_t kMaxWisdomBytes = std::size_t{4} << 20U;  // a few kB in practice

/// What the source read, to tell at the end whether the planner learnt anything.
struct CacheState {
  std::mutex m;
  std::string path;
  std::string imported;
};
CacheState& state() {
  static CacheState s;
  return s;
}

std::string env(const char* name) {
  const char* v = std::getenv(name);  // NOLINT(concurrency-mt-unsafe): read before threads start
  return v != nullptr ? std::string(v) : std::string();
}

/// Whether path is a regular file (following links), or does not exist when `or_absent`. Only
/// such a cache is read or written: opening a FIFO would wait for its other end, and a device or
/// a folder is not a cache.
bool usable(const std::string& path, bool or_absent) noexcept {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (st.type() == std::filesystem::file_type::not_found) return or_absent;
  return !ec && st.type() == std::filesystem::file_type::regular;
}

std::string read_small_file(const std::string& path) {
  if (!usable(path, false)) return {};
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return {};
  const std::streamoff size = in.tellg();
  if (size <= 0 || static_cast<std::size_t>(size) > kMaxWisdomBytes) return {};  // not ours
  std::string text(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  if (!in.read(text.data(), size)) return {};
  return text;
}

/// The wisdom's entries as a sorted list: FFTW exports them in its hash table's order, which
/// differs between runs that learnt the same things.
std::vector<std::string> entries(const std::string& wisdom) {
  std::vector<std::string> lines;
  std::istringstream in(wisdom);
  for (std::string line; std::getline(in, line);) lines.push_back(std::move(line));
  std::sort(lines.begin(), lines.end());
  return lines;
}

}  // namespace

std::string wisdom_cache_path() {
  const std::string explicit_path = env("SIFT_FFTW_WISDOM");
  if (explicit_path == "off") return {};
  if (!explicit_path.empty()) return explicit_path;
  std::string base = env("XDG_CACHE_HOME");
  if (base.empty()) {
    const std::string home = env("HOME");
    if (home.empty()) return {};
    base = home + "/.cache";
  }
  std::array<char, 256> host{};
  if (gethostname(host.data(), host.size() - 1) != 0) host[0] = '\0';
  std::string h(host.data());
  if (h.empty()) h = "host";
  for (char& c : h) {
    if (c == '/') c = '_';
  }
  return base + "/sift/fftw-wisdom-" + h;
}

void start_wisdom_cache() {
  std::string path = wisdom_cache_path();
  if (path.empty()) return;
  {
    CacheState& s = state();
    const std::lock_guard lock(s.m);
    s.path = path;
  }
  fft::set_wisdom_source([] {
    CacheState& s = state();
    const std::lock_guard lock(s.m);
    s.imported = read_small_file(s.path);
    return s.imported;
  });
}

void finish_wisdom_cache() noexcept {
  try {
    // Copied out, so that sift::fft's planner lock is never taken under this one (the source
    // takes them the other way round).
    std::string path, imported;
    {
      CacheState& s = state();
      const std::lock_guard lock(s.m);
      path = s.path;
      imported = s.imported;
    }
    if (path.empty()) return;
    const fft::PlannerCounts counts = fft::planner_counts();
    if (counts.estimate == 0 || counts.measure != 0) return;
    const std::string wisdom = fft::export_wisdom();
    if (entries(wisdom) == entries(imported) || !usable(path, true)) return;
    std::filesystem::create_directories(std::filesystem::path(path).parent_path());
    io::AtomicFile f(path);
    f.stream() << wisdom;
    f.commit();
  } catch (...) {  // NOLINT(bugprone-empty-catch): a cache that cannot be written is no error
  }
}

}  // namespace sift::cli
