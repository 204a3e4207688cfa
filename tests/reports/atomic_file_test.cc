#include "bb/reports/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bb/core/error.h"
#include "support/temp_dir.h"

namespace bb {
namespace {

using ::bb::testing::TempDir;

std::string Slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(WriteFileAtomically, WritesAndLeavesNoTemporary) {
  TempDir dir;
  const auto path = dir.path() / "out.csv";
  WriteFileAtomically(path, "a,b\n1,2\n");
  EXPECT_EQ(Slurp(path), "a,b\n1,2\n");
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"out.csv"});
}

TEST(WriteFileAtomically, ReplacesAnExistingFile) {
  TempDir dir;
  const auto path = dir.path() / "out.csv";
  WriteFileAtomically(path, std::string(100000, 'x'));
  WriteFileAtomically(path, "short\n");
  EXPECT_EQ(Slurp(path), "short\n");
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"out.csv"});
}

TEST(WriteFileAtomically, UsesTheUmaskNotTheTemporaryMode) {
  TempDir dir;
  const mode_t old = ::umask(022);
  const auto path = dir.path() / "out.json";
  WriteFileAtomically(path, "{}\n");
  ::umask(old);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
}

TEST(WriteFileAtomically, MissingDirectoryIsAnInputErrorNamingThePath) {
  TempDir dir;
  const auto path = dir.path() / "no-such-dir" / "out.csv";
  try {
    WriteFileAtomically(path, "x");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(WriteFilesAtomically, AllOrNothing) {
  TempDir dir;
  const auto good = dir.path() / "results.json";
  const auto bad = dir.path() / "missing" / "summary.csv";
  EXPECT_THROW(WriteFilesAtomically({{good, "{}"}, {bad, "a\n"}}), InputError);
  // The first file's temporary was written, then removed: nothing is left.
  EXPECT_TRUE(dir.Entries().empty());

  const auto csv = dir.path() / "summary.csv";
  WriteFilesAtomically({{good, "{}"}, {csv, "a\n"}});
  EXPECT_EQ(dir.Entries(), (std::vector<std::string>{"results.json", "summary.csv"}));
  EXPECT_EQ(Slurp(csv), "a\n");
}

TEST(AtomicFileWriter, AppearsWholeOnlyAtCommit) {
  TempDir dir;
  const auto path = dir.path() / "traj.csv";
  WriteFileAtomically(path, "old\n");
  AtomicFileWriter writer(path);
  writer.Append("a,b\n");
  writer.Append("");
  writer.Append(std::string(200000, 'x'));
  // Until the commit the old file is in place, beside the temporary.
  EXPECT_EQ(Slurp(path), "old\n");
  ASSERT_EQ(dir.Entries().size(), 2u);
  EXPECT_EQ(dir.Entries()[0].rfind(".traj.csv.tmp-", 0), 0u) << dir.Entries()[0];
  writer.Commit();
  EXPECT_EQ(Slurp(path), "a,b\n" + std::string(200000, 'x'));
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"traj.csv"});
  EXPECT_THROW(writer.Append("more"), std::logic_error);
  EXPECT_THROW(writer.Commit(), std::logic_error);
}

TEST(AtomicFileWriter, DestroyedWithoutCommitLeavesTheOldFile) {
  TempDir dir;
  const auto path = dir.path() / "traj.csv";
  WriteFileAtomically(path, "old\n");
  {
    AtomicFileWriter writer(path);
    writer.Append("half a fi");
  }
  EXPECT_EQ(Slurp(path), "old\n");
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"traj.csv"});
  {
    AtomicFileWriter writer(dir.path() / "new.csv");
    writer.Append("x");
  }
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"traj.csv"});
}

TEST(AtomicFileWriter, UsesTheUmaskAndNamesAMissingDirectory) {
  TempDir dir;
  const mode_t old = ::umask(027);
  const auto path = dir.path() / "out.csv";
  AtomicFileWriter writer(path);
  writer.Commit();
  ::umask(old);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
  const auto missing = dir.path() / "no-such-dir" / "out.csv";
  try {
    AtomicFileWriter nowhere(missing);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace bb
