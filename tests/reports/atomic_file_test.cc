#include "bb/reports/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <sstream>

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

}  // namespace
}  // namespace bb
