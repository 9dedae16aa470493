// SPDX-License-Identifier: GPL-2.0-or-later
// Outputs as one unit: AtomicFile and AtomicFolder inside an OutputTransaction (nothing lands
// before commit, a failed commit restores what it moved), the targets a user can name
// (symbolic links, FIFOs, /dev/null, a file the run reads, a 254-byte name), and the program
// interrupted by SIGINT or SIGTERM, which must leave the folder as it found it.
#include "sift/io/transaction.hpp"

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>

#include "run_sift.hpp"
#include "sift/io/atomic_file.hpp"
#include "sift/io/error.hpp"

namespace {

namespace fs = std::filesystem;
using sift::io::AtomicFile;
using sift::io::AtomicFolder;
using sift::io::OutputTransaction;
using sift::test::slurp;
using sift::test::TempDir;
using testing::HasSubstr;

void write_text(const std::string& path, const std::string& text) {
  AtomicFile f(path);
  f.stream() << text;
  f.commit();
}

/// Every entry of a folder, hidden ones included, as names.
std::set<std::string> entries(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

TEST(OutputTransaction, NothingLandsBeforeCommitAndAllLandTogether) {
  TempDir d;
  std::ofstream(d / "a.csv") << "old a";
  {
    OutputTransaction tx;
    write_text(d / "a.csv", "new a");
    write_text(d / "b.csv", "new b");
    EXPECT_EQ(slurp(d / "a.csv"), "old a");  // staged, not moved
    EXPECT_FALSE(fs::exists(d / "b.csv"));
    tx.commit();
  }
  EXPECT_EQ(slurp(d / "a.csv"), "new a");
  EXPECT_EQ(slurp(d / "b.csv"), "new b");
  EXPECT_EQ(entries(d.path()), (std::set<std::string>{"a.csv", "b.csv"}));
}

TEST(OutputTransaction, AFailedRunLeavesTheOldFilesAndNoTemporaries) {
  TempDir d;
  std::ofstream(d / "a.csv") << "old a";
  {
    OutputTransaction tx;
    write_text(d / "a.csv", "new a");
    write_text(d / "b.csv", "new b");
    // The run fails here: the transaction is destroyed without commit.
  }
  EXPECT_EQ(slurp(d / "a.csv"), "old a");
  EXPECT_EQ(entries(d.path()), (std::set<std::string>{"a.csv"}));
}

TEST(OutputTransaction, AMoveThatFailsUndoesTheOnesBefore) {
  TempDir d;
  std::ofstream(d / "a.csv") << "old a";
  {
    OutputTransaction tx;
    write_text(d / "a.csv", "new a");
    write_text(d / "b.csv", "new b");
    // Something makes b.csv impossible to replace after it was staged: a folder appears.
    fs::create_directories(fs::path(d / "b.csv") / "inside");
    try {
      tx.commit();
      ADD_FAILURE() << "commit moved a file onto a folder";
    } catch (const sift::io::Error& e) {
      EXPECT_THAT(e.what(),
                  HasSubstr("b.csv: cannot move the finished output into place: a folder"));
      EXPECT_THAT(e.what(), HasSubstr("no output was changed"));
    }
  }  // the program ends the failed transaction: its temporaries go
  EXPECT_EQ(slurp(d / "a.csv"), "old a");  // moved, then put back
  EXPECT_EQ(entries(d.path()), (std::set<std::string>{"a.csv", "b.csv"}));
  EXPECT_TRUE(fs::is_directory(d / "b.csv"));
}

TEST(OutputTransaction, OnlyOneIsOpenAtATime) {
  OutputTransaction tx;
  EXPECT_TRUE(OutputTransaction::active());
  EXPECT_THROW(OutputTransaction{}, std::logic_error);
}

TEST(AtomicFile, WritesThroughASymbolicLinkAndKeepsIt) {
  TempDir d;
  fs::create_directory(d / "real");
  std::ofstream(d / "real/data.csv") << "old";
  fs::create_symlink("real/data.csv", d / "link.csv");
  write_text(d / "link.csv", "new");
  EXPECT_TRUE(fs::is_symlink(d / "link.csv"));
  EXPECT_EQ(slurp(d / "real/data.csv"), "new");
  EXPECT_EQ(entries(d.path() / "real"), (std::set<std::string>{"data.csv"}));
}

TEST(AtomicFile, KeepsThePermissionsOfTheFileItReplaces) {
  TempDir d;
  std::ofstream(d / "a.csv") << "old";
  fs::permissions(d / "a.csv", fs::perms::owner_read | fs::perms::owner_write);
  write_text(d / "a.csv", "new");
  EXPECT_EQ(fs::status(d / "a.csv").permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write);
}

TEST(AtomicFile, RefusesToOverwriteAnInputOfTheRun) {
  TempDir d;
  std::ofstream(d / "x.csv") << "input";
  fs::create_hard_link(d / "x.csv", d / "same.csv");
  sift::io::note_input(d / "x.csv");
  for (const auto& name : {"x.csv", "same.csv"}) {
    try {
      AtomicFile f(d / name);
      ADD_FAILURE() << name << " was accepted as an output";
    } catch (const sift::io::Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("is also an input of this command"));
    }
  }
  EXPECT_EQ(slurp(d / "x.csv"), "input");
}

TEST(AtomicFile, TakesTheLongestLegalName) {
  TempDir d;
  const std::string name = std::string(250, 'n') + ".csv";  // 254 bytes
  write_text(d / name, "ok");
  EXPECT_EQ(slurp(d / name), "ok");
  EXPECT_EQ(entries(d.path()), (std::set<std::string>{name}));
}

TEST(AtomicFile, RefusesANameLongerThanAFileSystemTakes) {
  TempDir d;
  try {
    AtomicFile f(d / (std::string(252, 'n') + ".csv"));  // 256 bytes
    ADD_FAILURE() << "a 256-byte name was accepted";
  } catch (const sift::io::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("the file name is 256 bytes long"));
  }
}

TEST(OutputTransaction, RefusesTwoOutputsUnderOneName) {
  TempDir d;
  OutputTransaction tx;
  write_text(d / "o.csv", "first");
  EXPECT_THROW(write_text(d / "o.csv", "second"), sift::io::Error);
  // Outside a transaction the first has landed before the second starts: both may be written.
}

TEST(AtomicFile, WritesIntoCharacterDevicesAndFifosWithoutReplacingThem) {
  if (!fs::is_character_file("/dev/null")) GTEST_SKIP() << "no /dev/null here";
  write_text("/dev/null", "discarded");
  EXPECT_TRUE(fs::is_character_file("/dev/null"));

  TempDir d;
  const std::string fifo = d / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Nobody reads: refused at once, not a wait that never ends.
  try {
    write_text(fifo, "lost");
    ADD_FAILURE() << "wrote into a FIFO with no reader";
  } catch (const sift::io::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no process is reading this FIFO"));
  }
  // With a reader: the data arrive and the FIFO stays a FIFO.
  std::string got;
  std::thread reader([&] { got = slurp(fifo); });
  for (int i = 0; i < 200; ++i) {  // until the reader has opened its end
    try {
      write_text(fifo, "through the pipe");
      break;
    } catch (const sift::io::Error&) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  reader.join();
  EXPECT_EQ(got, "through the pipe");
  EXPECT_TRUE(fs::is_fifo(fifo));
}

TEST(AtomicFile, RefusesFoldersAndNamesEndingInASlash) {
  TempDir d;
  fs::create_directory(d / "dir");
  EXPECT_THROW(AtomicFile(d / "dir"), sift::io::Error);
  EXPECT_THROW(AtomicFile(d / "file/"), sift::io::Error);
  EXPECT_THROW(AtomicFile(""), sift::io::Error);
}

TEST(AtomicFolder, NewExistingEmptyAndReplacedFolders) {
  TempDir d;
  {
    AtomicFolder f(d / "new", false);
    write_text(fs::path(f.work_path()) / "r.txt", "1");
    EXPECT_FALSE(fs::exists(d / "new"));
    f.commit();
  }
  EXPECT_EQ(slurp(d / "new/r.txt"), "1");
  EXPECT_EQ(entries(d.path()), (std::set<std::string>{"new"}));

  // An existing empty folder keeps its inode (a shell inside it stays inside it), and the
  // trailing-slash form names the same folder.
  fs::create_directory(d / "empty");
  struct stat before {};
  ASSERT_EQ(::stat((d / "empty").c_str(), &before), 0);
  {
    AtomicFolder f(d / "empty/", false);
    write_text(fs::path(f.work_path()) / "r.txt", "2");
    f.commit();
  }
  struct stat after {};
  ASSERT_EQ(::stat((d / "empty").c_str(), &after), 0);
  EXPECT_EQ(before.st_ino, after.st_ino);
  EXPECT_EQ(entries(d.path() / "empty"), (std::set<std::string>{"r.txt"}));

  // Not empty: refused, unless replacing; replacing removes the old entries.
  EXPECT_THROW(AtomicFolder(d / "empty", false), sift::io::Error);
  {
    AtomicFolder f(d / "empty", true);
    write_text(fs::path(f.work_path()) / "s.txt", "3");
    f.commit();
  }
  EXPECT_EQ(entries(d.path() / "empty"), (std::set<std::string>{"s.txt"}));

  // Abandoned: nothing is left, the old results stay.
  { AtomicFolder f(d / "empty", true); }
  { AtomicFolder f(d / "never", false); }
  EXPECT_EQ(entries(d.path() / "empty"), (std::set<std::string>{"s.txt"}));
  EXPECT_EQ(entries(d.path()), (std::set<std::string>{"new", "empty"}));
  EXPECT_THROW(AtomicFolder(d / "new/r.txt", true), sift::io::Error);  // a file
  EXPECT_THROW(AtomicFolder(d / "missing/sub", false), sift::io::Error);
}

TEST(AtomicFolder, InATransactionItLandsWithTheRest) {
  TempDir d;
  fs::create_directory(d / "out");
  std::ofstream(d / "out/old.txt") << "old";
  {
    OutputTransaction tx;
    AtomicFolder f(d / "out", true);
    write_text(fs::path(f.work_path()) / "new.txt", "new");  // inside: moved at once
    f.commit();
    EXPECT_EQ(entries(d.path() / "out").count("old.txt"), 1U);
    // The run fails before the transaction commits.
  }
  EXPECT_EQ(entries(d.path() / "out"), (std::set<std::string>{"old.txt"}));
}

// ---- the program, interrupted ----

/// Starts `sift ARGS` in `dir`, sends `sig` after `after`, and returns the wait status.
int interrupted_run(const fs::path& dir, const std::vector<std::string>& args, int sig,
                    std::chrono::milliseconds after) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(dir.c_str()) != 0) ::_exit(127);
    const int null = ::open("/dev/null", O_RDWR);
    ::dup2(null, 0);
    ::dup2(null, 1);
    ::dup2(null, 2);
    std::vector<char*> argv;
    std::string exe = SIFT_EXE;
    argv.push_back(exe.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  std::this_thread::sleep_for(after);
  ::kill(pid, sig);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

TEST(Interrupt, SigintDuringASimulationLeavesNothing) {
  TempDir d;
  std::ofstream(d / "keep.csv") << "old";
  // A 600 s sweep takes seconds (5 s here); the signal comes while it integrates.
  const int status = interrupted_run(
      d.path(), {"simulate", "sweep", "--duration", "600", "--fs", "1000", "-o", "keep.csv"},
      SIGINT, std::chrono::milliseconds(700));
  ASSERT_TRUE(WIFSIGNALED(status)) << "exited normally with " << WEXITSTATUS(status);
  EXPECT_EQ(WTERMSIG(status), SIGINT);
  EXPECT_EQ(entries(d.path()), (std::set<std::string>{"keep.csv"}));
  EXPECT_EQ(slurp(d / "keep.csv"), "old");
}

TEST(Interrupt, SigtermDuringAStudyLeavesNothing) {
  TempDir d;
  const int status = interrupted_run(d.path(), {"study", "out", "--quick", "-q"}, SIGTERM,
                                     std::chrono::milliseconds(1500));
  ASSERT_TRUE(WIFSIGNALED(status)) << "exited normally with " << WEXITSTATUS(status);
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  EXPECT_TRUE(entries(d.path()).empty());
}

}  // namespace
