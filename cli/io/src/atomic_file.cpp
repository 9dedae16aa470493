// SPDX-License-Identifier: GPL-2.0-or-later
// AtomicFile, AtomicFolder, OutputTransaction and the registry of temporaries they share.
//
// Every temporary this process creates is in the registry from the moment it exists until it
// has been moved into place or removed, so that an interrupt handler can remove them all. The
// registry's lock is held while a temporary is created and while outputs are moved, so an
// interrupt that arrives during a commit waits for it: the run ends with every output moved
// or none.
#include "sift/io/atomic_file.hpp"

#include <fcntl.h>
#include <fmt/core.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <utility>
#include <vector>

#include "sift/io/error.hpp"
#include "sift/io/paths.hpp"
#include "sift/io/transaction.hpp"

namespace sift::io {
namespace fs = std::filesystem;
namespace {

constexpr std::size_t kNameMax = 255;  // bytes in one file name (Linux, every common fs)

std::string errno_text(int err) { return std::strerror(err); }

// ---- the registry ----

enum class Kind { file, stream, folder, folder_contents };

/// An output finished under its temporary name, waiting for the transaction to move it.
struct Staged {
  Kind kind = Kind::file;
  std::string temp;    ///< the temporary file or work folder
  std::string dest;    ///< where it goes (absolute)
  std::string target;  ///< as the user gave it, for messages
  int mode = -1;       ///< permissions to give the file (those of the file it replaces)
};

struct Temporary {
  std::string path;
  bool folder = false;
  std::string dest;  ///< the output it becomes
};

struct Registry {
  std::mutex m;
  std::vector<Temporary> temps;
  std::vector<Staged> staged;
  std::vector<std::string> inputs;  ///< as noted; compared by what they are at check time
  bool transaction_open = false;
};

/// Never destroyed: the interrupt thread may use it while static destructors run.
Registry& registry() {
  static auto* r = new Registry;  // NOLINT(cppcoreguidelines-owning-memory): deliberately leaked
  return *r;
}

void forget(Registry& reg, const std::string& path) {
  std::erase_if(reg.temps, [&](const Temporary& t) { return t.path == path; });
}

void remove_path(const std::string& path, bool folder) noexcept {
  if (folder) {
    std::error_code ec;
    fs::remove_all(path, ec);
  } else {
    (void)::unlink(path.c_str());
  }
}

/// True when `path` lies inside a registered temporary folder (a study being built): such
/// outputs are part of the folder and move with it, so they are moved into it at once.
bool inside_temporary_folder(const Registry& reg, const std::string& path) {
  return std::any_of(reg.temps.begin(), reg.temps.end(), [&](const Temporary& t) {
    return t.folder && path.size() > t.path.size() && path.compare(0, t.path.size(), t.path) == 0 &&
           path[t.path.size()] == '/';
  });
}

/// A fresh hidden name in `dir` for `base`: DIR/.BASE.TAG-PID-N, shortened to fit one file
/// name (255 bytes) by cutting BASE at a character boundary.
std::string temporary_name(const fs::path& dir, std::string base, const char* tag) {
  static std::atomic<unsigned> counter{0};
  const std::string suffix = fmt::format(".{}-{}-{}", tag, ::getpid(), counter++);
  const std::size_t room = kNameMax - 1 - suffix.size();
  if (base.size() > room) {
    base.resize(room);
    while (!base.empty() && (static_cast<unsigned char>(base.back()) & 0xC0U) == 0x80U) {
      base.pop_back();  // a continuation byte: drop it and, below, its lead byte
    }
    if (!base.empty() && static_cast<unsigned char>(base.back()) >= 0xC0U) base.pop_back();
  }
  return (dir / ("." + base + suffix)).string();
}

// ---- what a target is ----

struct Resolved {
  std::string dest;  ///< absolute, symbolic links followed
  bool stream = false;
  int mode = -1;  ///< the permissions of an existing regular file
};

std::string kind_of(mode_t m) {
  if (S_ISDIR(m)) return "a folder";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

/// True when `st` is a file this run reads (the same device and inode: also through a hard
/// link or another spelling of the path).
bool is_an_input(const struct stat& st) {
  auto& reg = registry();
  const std::lock_guard lock(reg.m);
  return std::any_of(reg.inputs.begin(), reg.inputs.end(), [&](const std::string& path) {
    struct stat in {};
    return ::stat(path.c_str(), &in) == 0 && in.st_dev == st.st_dev && in.st_ino == st.st_ino;
  });
}

Resolved resolve_output(const std::string& target) {
  if (target.empty()) throw Error("output path is empty; give a file name with -o");
  fs::path p(target);
  if (!p.has_filename()) throw Error(fmt::format("{}: ends with '/'; give a file name", target));
  if (p.filename().string().size() > kNameMax) {
    throw Error(fmt::format("{}: the file name is {} bytes long; file systems take at most {}",
                            target, p.filename().string().size(), kNameMax));
  }
  // Follow symbolic links (at most 40, as the kernel does): the link stays, its file changes.
  for (int hops = 0;; ++hops) {
    struct stat ls {};
    if (::lstat(p.c_str(), &ls) != 0 || !S_ISLNK(ls.st_mode)) break;
    if (hops == 40) throw Error(fmt::format("{}: too many levels of symbolic links", target));
    std::error_code ec;
    const fs::path link = fs::read_symlink(p, ec);
    if (ec) throw Error(fmt::format("{}: cannot read the link: {}", target, ec.message()));
    p = link.is_absolute() ? link : p.parent_path() / link;
  }
  std::error_code ec;
  p = fs::absolute(p, ec).lexically_normal();
  Resolved r;
  r.dest = p.string();
  struct stat st {};
  if (::stat(p.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw Error(fmt::format("{}: is a folder; give a file name", target));
    if (!S_ISREG(st.st_mode) && !S_ISFIFO(st.st_mode) && !S_ISCHR(st.st_mode)) {
      throw Error(fmt::format("{}: is {}; sift writes to files, FIFOs and character devices only",
                              target, kind_of(st.st_mode)));
    }
    if (S_ISREG(st.st_mode) && is_an_input(st)) {
      throw Error(fmt::format(
          "{}: is also an input of this command, and writing it would destroy the input; "
          "choose another output name",
          target));
    }
    r.stream = !S_ISREG(st.st_mode);
    if (!r.stream) r.mode = static_cast<int>(st.st_mode & 07777);
  }
  if (!r.stream) {
    const fs::path dir = p.parent_path();
    if (!fs::is_directory(dir, ec)) {
      throw Error(fmt::format("{}: output folder '{}' does not exist; create it first", target,
                              dir.string()));
    }
    if (::access(dir.c_str(), W_OK) != 0) {
      throw Error(fmt::format("{}: output folder '{}' is not writable", target, dir.string()));
    }
  }
  return r;
}

// ---- moving outputs into place, with a journal to undo them ----

/// The renames made while moving a transaction's outputs, to undo them if a later one
/// fails, and what to remove once all have succeeded.
class Journal {
 public:
  /// Renames, or throws Error "TARGET: cannot move ... into place: REASON".
  void rename(const std::string& from, const std::string& to, const std::string& target) {
    if (std::rename(from.c_str(), to.c_str()) != 0) {
      throw Error(fmt::format("{}: cannot move the finished output into place: {}", target,
                              errno_text(errno)));
    }
    done_.emplace_back(from, to);
  }
  void make_folder(const std::string& path, const std::string& target) {
    if (::mkdir(path.c_str(), 0700) != 0) {
      throw Error(fmt::format("{}: cannot make a folder for the old results: {}", target,
                              errno_text(errno)));
    }
    made_.push_back(path);
  }
  void discard_later(std::string path, bool folder) {
    discard_.emplace_back(std::move(path), folder);
  }

  /// Puts everything back, newest first.
  void undo() noexcept {
    for (auto it = done_.rbegin(); it != done_.rend(); ++it) {
      (void)std::rename(it->second.c_str(), it->first.c_str());
    }
    for (auto it = made_.rbegin(); it != made_.rend(); ++it) (void)::rmdir(it->c_str());
    done_.clear();
    made_.clear();
  }
  /// Removes the replaced files and folders.
  void finish() noexcept {
    for (const auto& [path, folder] : discard_) remove_path(path, folder);
  }

 private:
  std::vector<std::pair<std::string, std::string>> done_;
  std::vector<std::string> made_;
  std::vector<std::pair<std::string, bool>> discard_;  ///< path, is a folder
};

void move_file(const Staged& s, Journal& j) {
  if (s.mode >= 0) (void)::chmod(s.temp.c_str(), static_cast<mode_t>(s.mode));
  struct stat st {};
  if (::lstat(s.dest.c_str(), &st) == 0) {
    // Something took the name since the run began; a folder is never replaced by a file.
    if (S_ISDIR(st.st_mode)) {
      throw Error(
          fmt::format("{}: cannot move the finished output into place: a folder of "
                      "that name appeared during the run",
                      s.target));
    }
    const fs::path d(s.dest);
    const std::string backup = temporary_name(d.parent_path(), d.filename().string(), "old");
    j.rename(s.dest, backup, s.target);
    j.discard_later(backup, false);
  }
  j.rename(s.temp, s.dest, s.target);
}

void move_folder(const Staged& s, Journal& j) {
  if (s.kind == Kind::folder) {
    j.rename(s.temp, s.dest, s.target);
    return;
  }
  // In place: the old entries go into a hidden folder of their own, the new ones come up out
  // of the work folder, and both hidden folders go once everything has moved.
  std::vector<fs::path> old_entries;
  std::vector<fs::path> new_entries;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(s.dest, ec)) {
    if (e.path().string() != s.temp) old_entries.push_back(e.path());
  }
  for (const auto& e : fs::directory_iterator(s.temp, ec)) new_entries.push_back(e.path());
  if (ec) throw Error(fmt::format("{}: cannot list the folder: {}", s.target, ec.message()));
  if (!old_entries.empty()) {
    const std::string old = temporary_name(s.dest, "sift", "old");
    j.make_folder(old, s.target);
    for (const auto& e : old_entries) j.rename(e.string(), (old / e.filename()).string(), s.target);
    j.discard_later(old, true);
  }
  for (const auto& e : new_entries) {
    j.rename(e.string(), (fs::path(s.dest) / e.filename()).string(), s.target);
  }
  j.discard_later(s.temp, true);
}

/// Copies a finished temporary into a FIFO or character device. A FIFO with no reader is an
/// error rather than a wait that never ends.
void copy_into_stream(const Staged& s) {
  const int out = ::open(s.dest.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
  if (out < 0) {
    const int err = errno;
    throw Error(err == ENXIO ? fmt::format("{}: no process is reading this FIFO", s.target)
                             : fmt::format("{}: cannot open: {}", s.target, errno_text(err)));
  }
  (void)::fcntl(out, F_SETFL, ::fcntl(out, F_GETFL) & ~O_NONBLOCK);
  const int in = ::open(s.temp.c_str(), O_RDONLY | O_CLOEXEC);
  std::vector<char> buf(1 << 16);
  std::string failure;
  while (in >= 0 && failure.empty()) {
    const ssize_t n = ::read(in, buf.data(), buf.size());
    if (n == 0) break;
    if (n < 0) {
      if (errno != EINTR) failure = errno_text(errno);
      continue;
    }
    for (ssize_t off = 0; off < n && failure.empty();) {
      const ssize_t w = ::write(out, buf.data() + off, static_cast<std::size_t>(n - off));
      if (w < 0 && errno != EINTR) failure = errno_text(errno);
      if (w > 0) off += w;
    }
  }
  if (in < 0) failure = errno_text(errno);
  if (in >= 0) ::close(in);
  if (::close(out) != 0 && failure.empty()) failure = errno_text(errno);
  if (!failure.empty()) throw Error(fmt::format("{}: write failed: {}", s.target, failure));
}

/// Moves one output into place now (no transaction), under the registry's lock.
void move_now(Registry& reg, const Staged& s) {
  if (s.kind == Kind::stream) {
    copy_into_stream(s);
    remove_path(s.temp, false);
  } else {
    Journal j;
    try {
      if (s.kind == Kind::file) {
        move_file(s, j);
      } else {
        move_folder(s, j);
      }
    } catch (...) {
      j.undo();
      throw;
    }
    j.finish();
  }
  forget(reg, s.temp);
}

/// Stages `s` in the open transaction, or moves it now.
void finish_output(const Staged& s) {
  auto& reg = registry();
  const std::lock_guard lock(reg.m);
  if (reg.transaction_open && !inside_temporary_folder(reg, s.dest)) {
    reg.staged.push_back(s);
  } else {
    move_now(reg, s);
  }
}

void discard_temporary(const std::string& path, bool folder) noexcept {
  auto& reg = registry();
  const std::lock_guard lock(reg.m);
  remove_path(path, folder);
  forget(reg, path);
}

}  // namespace

// ---- public ----

void check_output_folder(const std::string& target) { (void)resolve_output(target); }

void note_input(const std::string& path) {
  auto& reg = registry();
  const std::lock_guard lock(reg.m);
  reg.inputs.push_back(path);
}

AtomicFile::AtomicFile(std::string target) : target_(std::move(target)) {
  const Resolved r = resolve_output(target_);
  dest_ = r.dest;
  stream_target_ = r.stream;
  mode_ = r.mode;
  const fs::path d(dest_);
  std::error_code ec;
  const fs::path dir = stream_target_ ? fs::temp_directory_path(ec) : d.parent_path();
  temp_ = temporary_name(dir, d.filename().string(), "tmp");
  auto& reg = registry();
  const std::lock_guard lock(reg.m);
  // Two outputs of one run under one name: the second would silently replace the first.
  if (std::any_of(reg.temps.begin(), reg.temps.end(),
                  [&](const Temporary& t) { return !t.folder && t.dest == dest_; })) {
    throw Error(fmt::format(
        "{}: is named for two outputs of this command; give each output its own file name",
        target_));
  }
  const int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    throw Error(fmt::format("{}: cannot create a temporary file in '{}': {}", target_, dir.string(),
                            errno_text(errno)));
  }
  ::close(fd);
  reg.temps.push_back({.path = temp_, .folder = false, .dest = dest_});
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  if (out_.is_open()) out_.close();
  discard_temporary(temp_, false);
}

std::ofstream& AtomicFile::stream() {
  if (!out_.is_open()) {
    out_.open(temp_, std::ios::binary | std::ios::trunc);
    if (!out_) {
      throw Error(
          fmt::format("{}: cannot open the temporary file: {}", target_, errno_text(errno)));
    }
  }
  return out_;
}

void AtomicFile::commit() {
  if (committed_) return;
  if (out_.is_open()) {
    out_.flush();
    const bool good = static_cast<bool>(out_);
    out_.close();
    if (!good) throw Error(fmt::format("{}: write failed (is the disk full?)", target_));
  }
  finish_output({.kind = stream_target_ ? Kind::stream : Kind::file,
                 .temp = temp_,
                 .dest = dest_,
                 .target = target_,
                 .mode = mode_});
  committed_ = true;
}

AtomicFolder::AtomicFolder(std::string target, bool replace) : target_(std::move(target)) {
  if (target_.empty()) throw Error("output folder is empty; give a folder name");
  std::error_code ec;
  fs::path abs = fs::absolute(target_, ec).lexically_normal();
  // "out/" and "." normalise to paths ending in '/': the folder is their parent_path().
  while (!abs.has_filename() && abs.has_relative_path()) abs = abs.parent_path();
  if (!abs.has_relative_path()) {
    throw Error(fmt::format("{}: is the root folder; give a folder of its own", target_));
  }
  dest_ = abs.string();
  struct stat st {};
  if (::stat(dest_.c_str(), &st) == 0) {
    if (!S_ISDIR(st.st_mode)) {
      throw Error(fmt::format("{}: exists and is not a folder", target_));
    }
    if (!replace && !fs::is_empty(abs, ec)) {
      throw Error(fmt::format(
          "{}: folder exists and is not empty; choose another or pass --force to replace it",
          target_));
    }
    if (::access(dest_.c_str(), W_OK) != 0) {
      throw Error(fmt::format("{}: folder is not writable", target_));
    }
    in_place_ = true;
    work_ = temporary_name(abs, "sift", "partial");
  } else {
    const fs::path parent = abs.parent_path();
    if (!fs::is_directory(parent, ec)) {
      throw Error(fmt::format("{}: its folder {} does not exist; create it first", target_,
                              parent.string()));
    }
    if (::access(parent.c_str(), W_OK) != 0) {
      throw Error(fmt::format("{}: its folder {} is not writable", target_, parent.string()));
    }
    work_ = temporary_name(parent, abs.filename().string(), "partial");
  }
  auto& reg = registry();
  const std::lock_guard lock(reg.m);
  if (::mkdir(work_.c_str(), 0777) != 0) {
    throw Error(fmt::format("{}: cannot create a folder to build it in ({}): {}", target_,
                            fs::path(work_).filename().string(), errno_text(errno)));
  }
  reg.temps.push_back({.path = work_, .folder = true, .dest = dest_});
}

AtomicFolder::~AtomicFolder() {
  if (!committed_) discard_temporary(work_, true);
}

void AtomicFolder::commit() {
  if (committed_) return;
  finish_output({.kind = in_place_ ? Kind::folder_contents : Kind::folder,
                 .temp = work_,
                 .dest = dest_,
                 .target = target_,
                 .mode = -1});
  committed_ = true;
}

OutputTransaction::OutputTransaction() {
  auto& reg = registry();
  const std::lock_guard lock(reg.m);
  if (reg.transaction_open) throw std::logic_error("an OutputTransaction is already open");
  reg.transaction_open = true;
}

OutputTransaction::~OutputTransaction() {
  auto& reg = registry();
  const std::lock_guard lock(reg.m);
  for (const auto& s : reg.staged) {
    const bool folder = s.kind == Kind::folder || s.kind == Kind::folder_contents;
    remove_path(s.temp, folder);
    forget(reg, s.temp);
  }
  reg.staged.clear();
  reg.transaction_open = false;
}

bool OutputTransaction::active() noexcept {
  auto& reg = registry();
  const std::lock_guard lock(reg.m);
  return reg.transaction_open;
}

void OutputTransaction::commit() {
  auto& reg = registry();
  const std::lock_guard lock(reg.m);
  Journal j;
  try {
    for (const auto& s : reg.staged) {
      if (s.kind == Kind::file) move_file(s, j);
      if (s.kind == Kind::folder || s.kind == Kind::folder_contents) move_folder(s, j);
    }
  } catch (const Error& e) {
    j.undo();
    throw Error(std::string(e.what()) + "; no output was changed");
  }
  j.finish();
  std::vector<Staged> streams;
  for (auto& s : reg.staged) {
    if (s.kind == Kind::stream) {
      streams.push_back(std::move(s));
    } else {
      forget(reg, s.temp);
    }
  }
  reg.staged = streams;  // the destructor removes what a failed copy leaves
  for (const auto& s : streams) {
    copy_into_stream(s);
    remove_path(s.temp, false);
    forget(reg, s.temp);
    std::erase_if(reg.staged, [&](const Staged& x) { return x.temp == s.temp; });
  }
}

void AtomicFolder::create_folders(const std::string& folder) {
  auto& reg = registry();
  const std::lock_guard lock(reg.m);
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw Error(fmt::format("{}: cannot create the folder: {}", folder, ec.message()));
}

std::size_t remove_temporaries_for_exit() noexcept {
  auto& reg = registry();
  reg.m.lock();  // never unlocked: the process is ending, and no temporary may appear now
  for (const auto& t : reg.temps) remove_path(t.path, t.folder);
  const std::size_t n = reg.temps.size();
  reg.temps.clear();
  return n;
}

}  // namespace sift::io
