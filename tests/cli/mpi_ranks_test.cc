// `mpirun -np K beliefbench run`: a suite spread over MPI ranks (each with its threads) writes the
// same figures as one process, timings aside, for the open and the closed loop and for a resumed
// run; a bad input is reported once, and commands that cannot be spread are refused. Skipped in
// a build without MPI (BB_MPI off), whose behaviour under a launcher is tested in the suites test.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/run_figures.h"
#include "cli/small_suite.h"
#include "support/cli_harness.h"

namespace {

namespace fs = std::filesystem;

using bb::testing::CliResult;
using bb::testing::CsvWithoutTimings;
using bb::testing::Lines;
using bb::testing::Slurp;
using bb::testing::StoredFigures;
using bb::testing::WithoutTimings;
using bb::testing::WriteFile;

// Two scenarios x three estimators, 7 trials (an uneven share for 2 and 3 ranks) of 30 steps, the
// first 3 recorded; kf misses on the boundary noise, so the first miss and its replay must agree
// (a guarantee not held is a result, exit status 0).
constexpr const char* kOpenLoopSuite = R"(name: ranks
seed: 5
trials: 7
steps: 30
record_steps: 3
scenarios:
  - type: scalar
    noise: boundary
  - type: constant-velocity
    noise: vertex
    missing_probability: 0.2
estimators:
  - type: sm-ellipsoid
  - type: kf
  - type: pf
    params: {particles: 64}
)";

constexpr const char* kClosedLoopSuite = R"(name: loop
seed: 7
trials: 5
record_steps: 2
tasks:
  - {name: nav, type: safe-nav, params: {horizon: 30}, noise: boundary}
  - {name: hike, type: mountain-hike, params: {horizon: 20}, noise: uniform}
estimators:
  - type: kf
  - type: sm-ellipsoid
  - type: none
policies:
  - type: greedy
  - {type: greedy, shield: {grid: 9}, estimators: [kf]}
)";

class MpiRanksTest : public bb::testing::CliFixture {
 protected:
  MpiRanksTest() : CliFixture("bb-mpi") {}

  void SetUp() override {
#ifndef BB_MPIEXEC
    GTEST_SKIP() << "built without MPI (BB_MPI off)";
#endif
  }

  // beliefbench `args` as `ranks` MPI ranks on this machine.
  CliResult RunRanks(int ranks, const std::vector<std::string>& args) const {
#ifdef BB_MPIEXEC
    std::vector<std::string> launcher = {BB_MPIEXEC, "-np", std::to_string(ranks),
                                         // more ranks than cores: the test machine has two
                                         "--oversubscribe",
                                         // copy-in/copy-out shared memory: containers may forbid
                                         // the cross-memory attach Open MPI tries first
                                         "--mca", "btl_vader_single_copy_mechanism", "none"};
    if (::geteuid() == 0) launcher.emplace_back("--allow-run-as-root");  // CI runs as root
    return RunUnder(launcher, args);
#else
    static_cast<void>(ranks);
    return Run(args);
#endif
  }

  // The figures of the runs into `a` and `b` agree, timings and the worker counts aside.
  void ExpectSameFigures(const std::string& a, const std::string& b) const {
    nlohmann::json ja = WithoutTimings(nlohmann::json::parse(Slurp(dir_ / a / "results.json")));
    nlohmann::json jb = WithoutTimings(nlohmann::json::parse(Slurp(dir_ / b / "results.json")));
    for (nlohmann::json* doc : {&ja, &jb}) doc->erase("run");
    EXPECT_EQ(ja, jb);
    EXPECT_EQ(CsvWithoutTimings(dir_ / a / "summary.csv"),
              CsvWithoutTimings(dir_ / b / "summary.csv"));
    EXPECT_EQ(StoredFigures(dir_ / a / "results.sqlite"),
              StoredFigures(dir_ / b / "results.sqlite"));
  }

  static std::vector<std::string> BeliefbenchLines(const std::string& err) {
    std::vector<std::string> lines;
    for (const std::string& line : Lines(err)) {
      if (line.rfind("beliefbench", 0) == 0) lines.push_back(line);
    }
    return lines;
  }
};

TEST_F(MpiRanksTest, OpenLoopRanksWriteTheFiguresOfOneProcess) {
  WriteFile(dir_ / "ranks.yaml", kOpenLoopSuite);
  const CliResult one = Run({"run", "ranks.yaml", "--out", "one", "--threads", "1", "--quiet"});
  ASSERT_EQ(one.status, 0) << one.err;
  const CliResult two = RunRanks(2, {"run", "ranks.yaml", "--out", "two", "--threads", "1"});
  ASSERT_EQ(two.status, 0) << two.err;
  const CliResult three =
      RunRanks(3, {"run", "ranks.yaml", "--out", "three", "--threads", "2", "--quiet"});
  ASSERT_EQ(three.status, 0) << three.err;
  ExpectSameFigures("one", "two");
  ExpectSameFigures("one", "three");
  EXPECT_EQ(nlohmann::json::parse(Slurp(dir_ / "three" / "results.json"))["run"]["ranks"], 3);
  EXPECT_EQ(nlohmann::json::parse(Slurp(dir_ / "three" / "results.json"))["run"]["threads"], 2);
  // Rank 0 alone prints and writes: one heading, one table, the replay of the same trial.
  EXPECT_NE(two.out.find("2 ranks x 1 threads"), std::string::npos) << two.out;
  EXPECT_EQ(std::count(two.out.begin(), two.out.end(), '\n'),
            std::count(one.out.begin(), one.out.end(), '\n'));
  std::vector<std::string> replays;
  for (const auto& entry : fs::directory_iterator(dir_ / "one" / "replays")) {
    replays.push_back(entry.path().filename().string());
    EXPECT_EQ(Slurp(entry.path()), Slurp(dir_ / "two" / "replays" / entry.path().filename()));
  }
  EXPECT_FALSE(replays.empty());  // kf missed
  EXPECT_EQ(
      std::distance(fs::directory_iterator(dir_ / "two" / "replays"), fs::directory_iterator()),
      static_cast<std::ptrdiff_t>(replays.size()));
}

TEST_F(MpiRanksTest, ClosedLoopRanksWriteTheFiguresOfOneProcess) {
  WriteFile(dir_ / "loop.yaml", kClosedLoopSuite);
  const CliResult one = Run({"run", "loop.yaml", "--out", "one", "--threads", "2", "--quiet"});
  const CliResult two = RunRanks(2, {"run", "loop.yaml", "--out", "two", "--threads", "1"});
  ASSERT_EQ(two.status, one.status) << one.err << two.err;
  ExpectSameFigures("one", "two");
  EXPECT_EQ(
      nlohmann::json::parse(Slurp(dir_ / "two" / "results.json"))["closed_loop_cells"].size(),
      nlohmann::json::parse(Slurp(dir_ / "one" / "results.json"))["closed_loop_cells"].size());
}

TEST_F(MpiRanksTest, ARunStartedAloneResumesOnRanks) {
  WriteFile(dir_ / "ranks.yaml", kOpenLoopSuite);
  ASSERT_EQ(Run({"run", "ranks.yaml", "--out", "ref", "--quiet"}).status, 0);
  // A run whose database holds the first entry's cells (0-2), as an interrupted run leaves it:
  // a complete run's database without the second entry's, in a staging folder beside `out`.
  ASSERT_EQ(Run({"run", "ranks.yaml", "--out", "partial", "--quiet"}).status, 0);
  const fs::path staging = dir_ / ".out.tmp-killed";
  fs::create_directories(staging);
  fs::copy_file(dir_ / "partial" / "results.sqlite", staging / "results.sqlite");
  bb::testing::Exec(staging / "results.sqlite", R"sql(
DELETE FROM step WHERE cell_id IN (SELECT id FROM cell WHERE cell_index >= 3);
DELETE FROM trial WHERE cell_id IN (SELECT id FROM cell WHERE cell_index >= 3);
DELETE FROM cell_summary WHERE cell_id IN (SELECT id FROM cell WHERE cell_index >= 3);
DELETE FROM cell WHERE cell_index >= 3;
UPDATE experiment SET status = 'interrupted';)sql");
  const CliResult resumed =
      RunRanks(2, {"run", "ranks.yaml", "--out", "out", "--resume", "--quiet"});
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("3 of 6 cells were finished"), std::string::npos) << resumed.out;
  ExpectSameFigures("ref", "out");
}

TEST_F(MpiRanksTest, ABadSuiteIsReportedOnce) {
  WriteFile(dir_ / "bad.yaml", "name: bad\ntrials: 0\n");
  const CliResult r = RunRanks(2, {"run", "bad.yaml", "--out", "out"});
  EXPECT_EQ(r.status, 2) << r.err;
  const std::vector<std::string> lines = BeliefbenchLines(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_EQ(lines[0].rfind("beliefbench: error: bad.yaml", 0), 0u) << lines[0];
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(MpiRanksTest, OnlyRunIsSpreadOverRanks) {
  const CliResult r = RunRanks(2, {"list"});
  EXPECT_EQ(r.status, 2) << r.err;
  const std::vector<std::string> lines = BeliefbenchLines(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_NE(lines[0].find("only `beliefbench run` spreads over MPI ranks"), std::string::npos)
      << lines[0];
}

}  // namespace
