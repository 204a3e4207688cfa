// suites/policies.yaml, the evaluation of every committed PPO policy, run with one episode per
// cell: every policy file loads, fits the task and estimator it is listed with, and evaluates.
// A change that breaks reading a committed policy or acting with it fails here.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <regex>
#include <string>

#include "support/cli_harness.h"

namespace bb::testing {
namespace {

class PoliciesSuiteTest : public CliFixture {
 protected:
  PoliciesSuiteTest() : CliFixture("bb-policies-suite") {}
};

TEST_F(PoliciesSuiteTest, EveryCommittedPolicyLoadsAndEvaluates) {
  const std::filesystem::path source = std::filesystem::path(BB_SOURCE_DIR);
  std::string suite = Slurp(source / "suites" / "policies.yaml");
  // One episode per cell, and the policy paths made absolute (they are relative to the root).
  suite = std::regex_replace(suite, std::regex(R"(\ntrials: 100\b[^\n]*)"), "\ntrials: 1");
  const std::string root = (source / "").string();
  suite = std::regex_replace(suite, std::regex(R"(path: docs/)"), "path: " + root + "docs/");
  ASSERT_NE(suite.find("trials: 1\n"), std::string::npos) << "the suite's trials line changed";
  std::size_t policies = 0;
  for (std::size_t at = suite.find("type: file"); at != std::string::npos;
       at = suite.find("type: file", at + 1)) {
    ++policies;
  }
  ASSERT_GE(policies, 65u);
  {
    std::ofstream out(dir_ / "policies.yaml");
    out << suite;
  }
  const CliResult r = Run({"run", "policies.yaml", "--out", "res", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  const std::vector<std::string> lines = Lines(Slurp(dir_ / "res" / "summary.csv"));
  ASSERT_GT(lines.size(), 1u);
  const std::vector<std::string> header = CsvFields(lines[0]);
  const auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t policy = column("policy"), error = column("error"),
                    episodes = column("episodes"), ret = column("return_mean");
  std::size_t learned = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> fields = CsvFields(lines[i]);
    EXPECT_EQ(fields[error], "") << lines[i];
    EXPECT_EQ(fields[episodes], "1") << lines[i];
    EXPECT_FALSE(fields[ret].empty()) << lines[i];
    if (fields[policy].rfind("ppo-s", 0) == 0) ++learned;
  }
  // Every policy entry is one cell (each is restricted to one task label and one estimator),
  // and safe-nav's label runs under two noises.
  EXPECT_GE(learned, policies);
}

}  // namespace
}  // namespace bb::testing
