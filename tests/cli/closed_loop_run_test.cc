// `beliefbench run` on a closed-loop suite end to end: the table, the files and their columns,
// the same figures for any --threads, the rerun line of a cell that did not hold, and bad suites.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/cli_harness.h"

namespace {

namespace fs = std::filesystem;

using bb::testing::CliResult;
using bb::testing::CsvFields;
using bb::testing::Lines;
using bb::testing::Slurp;
using bb::testing::WriteFile;

constexpr const char* kLoopSuite = R"(name: loop
seed: 7
trials: 4
tasks:
  - {name: nav, type: safe-nav, params: {horizon: 120}, noise: boundary}
estimators:
  - type: sm-ellipsoid
  - type: kf
  - type: none
policies:
  - type: greedy
  - {type: greedy, shield: {grid: 9}, estimators: [sm-ellipsoid, kf]}
)";

// The episode a miss line names ("...: first miss: episode K, t = ...").
std::string EpisodeOf(const std::string& line) {
  const std::size_t at = line.find("episode ");
  return at == std::string::npos ? "" : line.substr(at + 8, line.find(',', at) - at - 8);
}

class ClosedLoopRunTest : public bb::testing::CliFixture {
 protected:
  ClosedLoopRunTest() : CliFixture("bb-loop-run") {}
  void SetUp() override { WriteFile(dir_ / "loop.yaml", kLoopSuite); }

  // loop.yaml with `from` replaced by `to`, written as `name`.
  void Edit(const std::string& name, const std::string& from, const std::string& to) const {
    std::string text = kLoopSuite;
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    WriteFile(dir_ / name, text);
  }

  // results.json without what may differ between two runs of the same suite.
  static nlohmann::json Figures(const fs::path& file) {
    nlohmann::json j = nlohmann::json::parse(Slurp(file));
    j.erase("run");
    for (auto& cell : j["closed_loop_cells"]) {
      for (const char* key : {"environment_ns", "estimator_ns", "policy_ns"}) cell.erase(key);
      if (!cell["containment"].is_null()) {
        cell["containment"].erase("ns_median");
        cell["containment"].erase("ns_p99");
      }
    }
    return j;
  }
};

TEST_F(ClosedLoopRunTest, WritesTheClosedLoopTableAndFilesTheSameForAnyThreadCount) {
  const CliResult one = Run({"run", "loop.yaml", "--out", "one", "--threads", "1", "--quiet"});
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_NE(one.out.find("closed loop, 1 task entries x 3 estimators x 2 policies = 5 cells"),
            std::string::npos)
      << one.out;
  EXPECT_NE(one.out.find("return [95% CI]"), std::string::npos) << one.out;
  EXPECT_NE(one.out.find("greedy+shield"), std::string::npos) << one.out;
  const auto csv = Lines(Slurp(dir_ / "one" / "summary.csv"));
  ASSERT_EQ(csv.size(), 6u);
  EXPECT_EQ(csv[0].rfind("task,task_type,task_params,noise,", 0), 0u) << csv[0];
  const nlohmann::json json = nlohmann::json::parse(Slurp(dir_ / "one" / "results.json"));
  EXPECT_EQ(json["suite"]["kind"], "closed-loop");
  ASSERT_EQ(json["closed_loop_cells"].size(), 5u);
  // sm-ellipsoid behind the shield: its set never missed, so no step in a hazard.
  const nlohmann::json& shielded = json["closed_loop_cells"][1];
  EXPECT_EQ(shielded["estimator"], "sm-ellipsoid");
  EXPECT_EQ(shielded["shield"], true);
  EXPECT_EQ(shielded["containment"]["misses"], 0);
  EXPECT_EQ(shielded["violation_steps"], 0);

  const CliResult three = Run({"run", "loop.yaml", "--out", "three", "--threads", "3", "--quiet"});
  ASSERT_EQ(three.status, 0) << three.err;
  EXPECT_EQ(Figures(dir_ / "one" / "results.json"), Figures(dir_ / "three" / "results.json"));
}

// kf under boundary noise misses: the run names the first miss and a simulate command that
// reruns up to that episode, which reproduces the miss.
TEST_F(ClosedLoopRunTest, ACellThatDidNotHoldPrintsASimulateCommandThatRerunsIt) {
  const CliResult r = Run({"run", "loop.yaml", "--out", "res", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  std::string line;
  for (const std::string& l : Lines(r.out)) {
    if (l.rfind("nav / boundary / kf / greedy: first miss", 0) == 0) line = l;
  }
  ASSERT_FALSE(line.empty()) << r.out;
  const std::size_t at = line.find("rerun: beliefbench simulate ");
  ASSERT_NE(at, std::string::npos) << line;
  // The printed words need no shell quoting here; run them.
  std::vector<std::string> args;
  std::string word;
  for (const char c : line.substr(at + std::string("rerun: beliefbench ").size()) + " ") {
    if (c == ' ') {
      if (!word.empty()) args.push_back(word);
      word.clear();
    } else {
      word += c;
    }
  }
  const CliResult rerun = Run(args);
  ASSERT_EQ(rerun.status, 0) << rerun.err;
  // The row of the missed step (the last episode's, at the t the line names) is not contained.
  const std::size_t t_at = line.find(", t = ");
  ASSERT_NE(t_at, std::string::npos) << line;
  const int t = std::stoi(line.substr(t_at + 6));
  const auto rows = Lines(Slurp(dir_ / "episode.csv"));
  const auto header = CsvFields(rows.at(0));
  const auto column = static_cast<std::size_t>(
      std::find(header.begin(), header.end(), "contained") - header.begin());
  ASSERT_LT(column, header.size());
  int found = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto fields = CsvFields(rows[i]);
    if (fields.at(1) == std::to_string(t) && fields.at(0) == EpisodeOf(line)) {
      EXPECT_EQ(fields.at(column), "0") << rows[i];
      ++found;
    }
  }
  EXPECT_EQ(found, 1);
}

TEST_F(ClosedLoopRunTest, BadClosedLoopSuitesAreOneLineAndWriteNothing) {
  Edit("steps.yaml", "trials: 4", "trials: 4\nsteps: 10");
  ExpectBadInput({"run", "steps.yaml", "--out", "res"}, "steps.yaml:4:8: steps: a closed-loop");
  Edit("both.yaml", "tasks:", "scenarios: [{type: scalar, noise: uniform}]\ntasks:");
  ExpectBadInput({"run", "both.yaml", "--out", "res"}, "not both");
  Edit("task.yaml", "type: safe-nav", "type: safe-navv");
  ExpectBadInput({"run", "task.yaml", "--out", "res"}, "tasks[0]");
  Edit("policy.yaml", "type: greedy\n", "type: greedyy\n");
  ExpectBadInput({"run", "policy.yaml", "--out", "res"}, "policies[0]");
  Edit("flicker.yaml", "horizon: 120}", "horizon: 120, flicker: -0.5}");
  ExpectBadInput({"run", "flicker.yaml", "--out", "res"}, "flicker");
  Edit("shield.yaml", "estimators: [sm-ellipsoid, kf]", "estimators: [observation]");
  ExpectBadInput({"run", "shield.yaml", "--out", "res"},
                 "policies[1].shield: the shield predicts from the estimator's belief set");
  Edit("none.yaml", "type: none", "type: none\n    params: {particles: 10}");
  ExpectBadInput({"run", "none.yaml", "--out", "res"}, "estimator none has no parameters");
}

}  // namespace
