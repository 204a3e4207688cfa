// The instruction set of the build (cmake/BbArch.cmake) and the start-up check that refuses a CPU
// without the extensions the build's code may use.
#include "bb/core/instruction_set.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <regex>
#include <string>
#include <vector>

namespace bb {
namespace {

// What CheckCpuFeatures writes for `features` (null-terminated), and what it returns.
std::pair<bool, std::string> Check(const std::vector<const char*>& features) {
  std::vector<const char*> list = features;
  list.push_back(nullptr);
  std::FILE* out = std::tmpfile();
  EXPECT_NE(out, nullptr);
  const bool ok = CheckCpuFeatures("prog", list.data(), out);
  std::rewind(out);
  std::string text;
  for (int c = std::fgetc(out); c != EOF; c = std::fgetc(out)) text += static_cast<char>(c);
  std::fclose(out);
  return {ok, text};
}

bool BuiltFor(const char* feature) {
  const auto features = BuildCpuFeatures();
  return std::any_of(features.begin(), features.end(),
                     [&](const char* f) { return std::string(f) == feature; });
}

TEST(InstructionSet, SaysWhatWasAskedAndWhatItMeans) {
  const std::string text(InstructionSet());
  EXPECT_TRUE(std::regex_match(text, std::regex(R"((native|x86-64-v3|x86-64-v2|portable) \(.+\))")))
      << text;
  // The description names the vector extensions Eigen's kernels are chosen by.
  for (const char* feature : {"avx512f", "avx2", "fma"}) {
    EXPECT_EQ(text.find(feature) != std::string::npos, BuiltFor(feature)) << text << " " << feature;
  }
#if defined(__x86_64__)
  if (BuildCpuFeatures().empty()) {
    EXPECT_EQ(text.substr(text.find(' ')), " (x86-64 baseline, SSE2)");
  }
  if (text.rfind("x86-64-v3", 0) == 0) {
    EXPECT_EQ(text, "x86-64-v3 (x86-64-v3: avx2 fma)");
  }
#endif
}

// The tests run on the machine the build was made for: it has every extension the code may use,
// and the check knows every name the configure step can record.
TEST(InstructionSet, ThisCpuHasEveryFeatureOfTheBuild) {
  for (const char* feature : BuildCpuFeatures()) EXPECT_TRUE(CpuHasFeature(feature)) << feature;
  std::vector<const char*> all(BuildCpuFeatures().begin(), BuildCpuFeatures().end());
  const auto [ok, text] = Check(all);
  EXPECT_TRUE(ok);
  EXPECT_EQ(text, "");
}

TEST(InstructionSet, ANameTheCheckDoesNotKnowIsMissing) {
  EXPECT_FALSE(CpuHasFeature("no-such-extension"));
  EXPECT_FALSE(CpuHasFeature(""));
}

TEST(InstructionSet, AMissingFeatureIsOneLineNamingIt) {
  std::vector<const char*> features(BuildCpuFeatures().begin(), BuildCpuFeatures().end());
  features.insert(features.begin(), "no-such-extension");
  features.push_back("another-one");
  const auto [ok, text] = Check(features);
  EXPECT_FALSE(ok);
  EXPECT_EQ(text, "prog: error: built for instruction set " + std::string(InstructionSet()) +
                      ", but this CPU lacks: no-such-extension another-one (rebuild with "
                      "-DBB_ARCH=portable, or x86-64-v2/x86-64-v3 if it has them)\n");
}

}  // namespace
}  // namespace bb
