// Output files checked before the work: impossible places, folders, "-", inputs, symbolic links.
#include "bb/reports/output_path.h"

#include <gtest/gtest.h>

#include <fstream>

#include "bb/core/error.h"
#include "bb/reports/atomic_file.h"
#include "support/temp_dir.h"

namespace bb {
namespace {

namespace fs = std::filesystem;
using ::bb::testing::TempDir;

std::string ErrorOf(const std::string& text, const std::vector<fs::path>& inputs = {}) {
  try {
    CheckOutputFile(text, "--out", inputs);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CheckOutputFile, RefusesWhatCannotBeWritten) {
  TempDir dir;
  EXPECT_EQ(ErrorOf(""), "--out: is empty; give a file name");
  EXPECT_EQ(ErrorOf("-"), "--out -: standard output is not supported here; give a file name");
  EXPECT_EQ(ErrorOf(dir.path().string()),
            "--out " + dir.path().string() + ": is a folder; give a file name");
  EXPECT_EQ(ErrorOf((dir.path() / "no" / "x.csv").string()),
            "--out " + (dir.path() / "no" / "x.csv").string() + ": its folder does not exist");
  EXPECT_NE(ErrorOf("/proc/ce.csv").find("--out /proc/ce.csv: cannot create a file there"),
            std::string::npos);
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{});  // the probe left nothing
}

TEST(CheckOutputFile, ProtectsEveryInputUnderAnyName) {
  TempDir dir;
  const fs::path gain = dir.path() / "gain.yaml";
  std::ofstream(gain) << "gain: [[1]]\n";
  fs::create_hard_link(gain, dir.path() / "hard.yaml");
  fs::create_symlink("gain.yaml", dir.path() / "soft.yaml");
  for (const char* name : {"gain.yaml", "hard.yaml", "soft.yaml", "./gain.yaml"}) {
    EXPECT_NE(ErrorOf((dir.path() / name).string(), {gain}).find("is also an input file"),
              std::string::npos)
        << name;
  }
  EXPECT_EQ(ErrorOf((dir.path() / "other.csv").string(), {gain}), "");
}

TEST(CheckOutputFile, WritesThroughASymbolicLink) {
  TempDir dir;
  std::ofstream(dir.path() / "target.csv") << "old\n";
  fs::create_symlink("target.csv", dir.path() / "link.csv");
  const fs::path path = CheckOutputFile((dir.path() / "link.csv").string(), "--out", {});
  EXPECT_EQ(path, fs::canonical(dir.path() / "target.csv"));
  WriteFileAtomically(path, "new\n");
  EXPECT_TRUE(fs::is_symlink(dir.path() / "link.csv"));
  std::ifstream in(dir.path() / "link.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "new");
}

TEST(IsInsideFolder, ResolvesBeforeComparing) {
  TempDir dir;
  fs::create_directories(dir.path() / "d" / "sub");
  EXPECT_TRUE(IsInsideFolder(dir.path() / "d" / "x.yaml", dir.path() / "d"));
  EXPECT_TRUE(IsInsideFolder(dir.path() / "d" / "sub" / ".." / "x", dir.path() / "d/"));
  EXPECT_TRUE(IsInsideFolder(dir.path() / "d", dir.path() / "d"));
  EXPECT_FALSE(IsInsideFolder(dir.path() / "dx" / "x", dir.path() / "d"));
  EXPECT_FALSE(IsInsideFolder(dir.path(), dir.path() / "d"));
}

}  // namespace
}  // namespace bb
