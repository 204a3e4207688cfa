// The result folder: all files or none, a lock against a second writer, leftovers cleaned, and
// folders that hold anything else (an input, a stray folder) refused before any work.
#include "bb/reports/result_folder.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>

#include "bb/core/error.h"
#include "support/temp_dir.h"

namespace bb {
namespace {

namespace fs = std::filesystem;
using ::bb::testing::TempDir;

const std::vector<ResultFolder::Entry> kEntries = {
    {"results.json", false}, {"summary.csv", false}, {"replays", true}};

using ::bb::testing::Slurp;
using ::bb::testing::WriteFile;

// The message of the InputError that `make` throws ("" when it throws none).
template <typename F>
std::string ErrorOf(F make) {
  try {
    make();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void Publish(const fs::path& target, const std::string& tag) {
  ResultFolder folder(target, kEntries, {}, "--out");
  folder.Write("results.json", tag + "-json");
  folder.Write("summary.csv", tag + "-csv");
  folder.Write("replays/cell-0-trial-1.csv", tag + "-replay");
  folder.Commit();
}

TEST(ResultFolder, CreatesReplacesAndLeavesNothingElse) {
  TempDir dir;
  const fs::path target = dir.path() / "res";
  Publish(target, "first");
  EXPECT_EQ(Slurp(target / "results.json"), "first-json");
  EXPECT_EQ(Slurp(target / "replays" / "cell-0-trial-1.csv"), "first-replay");
  Publish(target, "second");  // over an earlier run's folder: swapped as a whole
  EXPECT_EQ(Slurp(target / "results.json"), "second-json");
  EXPECT_EQ(Slurp(target / "summary.csv"), "second-csv");
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"res"});
}

TEST(ResultFolder, WithoutCommitNothingChanges) {
  TempDir dir;
  const fs::path target = dir.path() / "res";
  Publish(target, "old");
  {
    ResultFolder folder(target, kEntries, {}, "--out");
    folder.Write("results.json", "new-json");  // and then an interrupt, say
  }
  EXPECT_EQ(Slurp(target / "results.json"), "old-json");
  EXPECT_EQ(Slurp(target / "summary.csv"), "old-csv");
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"res"});
  { ResultFolder folder(dir.path() / "fresh", kEntries, {}, "--out"); }
  EXPECT_FALSE(fs::exists(dir.path() / "fresh"));
}

TEST(ResultFolder, ASecondWriterIsRefusedWhileTheFirstHoldsTheLock) {
  TempDir dir;
  const fs::path target = dir.path() / "res";
  {
    ResultFolder first(target, kEntries, {}, "--out");
    // flock locks belong to the open file: a second process is refused (another open in this
    // process would be, too; a child makes the point about processes).
    const pid_t child = ::fork();
    if (child == 0) {
      try {
        ResultFolder second(target, kEntries, {}, "--out");
      } catch (const InputError& e) {
        const std::string what = e.what();
        ::_exit(what.find("is in use by another beliefbench run") != std::string::npos ? 7 : 8);
      }
      ::_exit(9);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 7);
    first.Write("results.json", "x");
    first.Commit();
  }
  // Released with the object: the next writer gets in.
  ResultFolder third(target, kEntries, {}, "--out");
}

TEST(ResultFolder, LeftoversOfACrashAreRemovedUnderTheLock) {
  TempDir dir;
  fs::create_directories(dir.path() / ".res.tmp-abc123" / "x");
  fs::create_directories(dir.path() / ".res.old-xyz789");
  fs::create_directories(dir.path() / ".res.tmp-abc123.tmp-keepme");  // another target's
  Publish(dir.path() / "res", "run");
  EXPECT_EQ(dir.Entries(), (std::vector<std::string>{".res.tmp-abc123.tmp-keepme", "res"}));
}

// Resuming: the newest staging folder with the database is adopted (nothing deleted before the
// commit, and nothing when the run ends without one); after the commit the other leftovers go.
TEST(ResultFolder, AdoptsTheNewestLeftoverWithTheFileAndKeepsIt) {
  TempDir dir;
  const fs::path older = dir.path() / ".res.tmp-aaaaaa";
  const fs::path newer = dir.path() / ".res.tmp-bbbbbb";
  fs::create_directories(older);
  fs::create_directories(newer);
  fs::create_directories(dir.path() / ".res.tmp-cccccc");  // newest, but without the database
  WriteFile(older / "results.sqlite", "older");
  WriteFile(newer / "results.sqlite", "newer");
  WriteFile(newer / "results.json", "written before the stop");
  fs::last_write_time(older / "results.sqlite",
                      fs::last_write_time(newer / "results.sqlite") - std::chrono::hours(1));
  const std::vector<ResultFolder::Entry> entries = {{"results.json", false},
                                                    {"results.sqlite", false}};
  {
    ResultFolder folder(dir.path() / "res", entries, {}, "--out", ResultFolder::Leftovers::kAdopt,
                        "results.sqlite");
    ASSERT_TRUE(folder.adopted());
    EXPECT_EQ(folder.staging(), newer);
  }  // no commit: the adopted folder stays as it was
  EXPECT_EQ(Slurp(newer / "results.json"), "written before the stop");
  EXPECT_TRUE(fs::exists(older));
  {
    ResultFolder folder(dir.path() / "res", entries, {}, "--out", ResultFolder::Leftovers::kAdopt,
                        "results.sqlite");
    folder.ClearStagingExcept("results.sqlite");
    EXPECT_FALSE(fs::exists(newer / "results.json"));
    folder.Write("results.json", "resumed");
    folder.Commit();
  }
  EXPECT_EQ(Slurp(dir.path() / "res" / "results.sqlite"), "newer");
  EXPECT_EQ(Slurp(dir.path() / "res" / "results.json"), "resumed");
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"res"});
}

TEST(ResultFolder, AdoptsNothingWithoutALeftoverAndKeepKeepsAStagingFolder) {
  TempDir dir;
  {
    ResultFolder folder(dir.path() / "res", kEntries, {}, "--out", ResultFolder::Leftovers::kAdopt,
                        "results.sqlite");
    EXPECT_FALSE(folder.adopted());
    EXPECT_TRUE(folder.staging().empty());
  }
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{});
  fs::path staging;
  {
    ResultFolder folder(dir.path() / "res", kEntries, {}, "--out");
    folder.Write("results.json", "partial");
    staging = folder.staging();
    folder.Keep();  // an interrupted run keeping its database
  }
  EXPECT_EQ(Slurp(staging / "results.json"), "partial");
}

TEST(ResultFolder, RefusesFoldersItWouldSpoil) {
  TempDir dir;
  const fs::path target = dir.path() / "D";
  // A folder where a result file should be: nothing is replaced.
  fs::create_directories(target / "summary.csv" / "x");
  WriteFile(target / "results.json", "precious");
  EXPECT_NE(ErrorOf([&] {
              ResultFolder f(target, kEntries, {}, "--out");
            }).find("holds 'summary.csv', which is not a result file of a run"),
            std::string::npos);
  EXPECT_EQ(Slurp(target / "results.json"), "precious");
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"D"});  // not even a lock file
  EXPECT_TRUE(fs::is_directory(target / "summary.csv" / "x"));

  // Anything else the user keeps there.
  const fs::path notes = dir.path() / "N";
  fs::create_directories(notes);
  WriteFile(notes / "notes.txt", "mine");
  EXPECT_NE(ErrorOf([&] { ResultFolder f(notes, kEntries, {}, "--out"); }).find("'notes.txt'"),
            std::string::npos);

  // An input inside the folder, even under a result file's name.
  const fs::path with_input = dir.path() / "I";
  fs::create_directories(with_input);
  WriteFile(with_input / "results.json", "name: suite");
  EXPECT_NE(ErrorOf([&] {
              ResultFolder f(with_input, kEntries, {with_input / "results.json"}, "--out");
            }).find("holds the input"),
            std::string::npos);
  EXPECT_EQ(Slurp(with_input / "results.json"), "name: suite");

  // Not a folder, and names that are none.
  WriteFile(dir.path() / "file", "x");
  EXPECT_NE(ErrorOf([&] {
              ResultFolder f(dir.path() / "file", kEntries, {}, "--out");
            }).find("exists and is not a folder"),
            std::string::npos);
  EXPECT_EQ(ErrorOf([&] { ResultFolder f("", kEntries, {}, "--out"); }),
            "--out: is empty; give a folder name");
  EXPECT_NE(ErrorOf([&] { ResultFolder f("-", kEntries, {}, "--out"); }).find("--out -:"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf([&] { ResultFolder f("/proc/x", kEntries, {}, "--out"); }).find("--out /proc/x"),
      std::string::npos);
}

TEST(ResultFolder, WritesThroughASymbolicLinkToAFolder) {
  TempDir dir;
  fs::create_directories(dir.path() / "real");
  fs::create_directory_symlink("real", dir.path() / "link");
  Publish(dir.path() / "link", "linked");
  EXPECT_TRUE(fs::is_symlink(dir.path() / "link"));
  EXPECT_EQ(Slurp(dir.path() / "real" / "results.json"), "linked-json");
}

}  // namespace
}  // namespace bb
