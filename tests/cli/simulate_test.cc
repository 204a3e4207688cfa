// beliefbench simulate end to end: the trajectory CSV (header, rows, empty cells), determinism over
// thread counts, common random numbers across estimators, the shield on safe-nav, the clipping of
// the action into the applied input, the summary, and every kind of bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "support/cli_harness.h"

namespace {

namespace fs = std::filesystem;

using bb::testing::CliResult;
using bb::testing::CsvFields;
using bb::testing::Lines;
using bb::testing::Slurp;

// A trajectory file as a header and rows of fields, with lookup by column name.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  explicit Table(const std::string& text) {
    const auto lines = Lines(text);
    if (lines.empty()) return;
    header = CsvFields(lines[0]);
    for (std::size_t i = 1; i < lines.size(); ++i) rows.push_back(CsvFields(lines[i]));
  }
  std::size_t Column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return static_cast<std::size_t>(it - header.begin());
  }
  const std::string& At(std::size_t row, const std::string& name) const {
    return rows.at(row).at(Column(name));
  }
  double Number(std::size_t row, const std::string& name) const { return std::stod(At(row, name)); }
  // The cells of the columns whose names start with `prefix` followed by a digit ("x" -> x0, x1).
  std::vector<std::string> Group(std::size_t row, const std::string& prefix) const {
    std::vector<std::string> out;
    for (std::size_t j = 0; j < header.size(); ++j) {
      const std::string& h = header[j];
      if (h.size() > prefix.size() && h.rfind(prefix, 0) == 0 &&
          std::isdigit(static_cast<unsigned char>(h[prefix.size()])) != 0) {
        out.push_back(rows.at(row).at(j));
      }
    }
    return out;
  }
};

class SimulateCommandTest : public bb::testing::CliFixture {
 protected:
  SimulateCommandTest() : CliFixture("bb-simulate") {}

  // simulate with the options every run needs; `extra` adds or overrides nothing, it appends.
  static std::vector<std::string> Args(const std::string& task, const std::string& estimator,
                                       const std::string& policy, int episodes,
                                       std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"simulate",    "--task",     task,
                                     "--estimator", estimator,    "--policy",
                                     policy,        "--episodes", std::to_string(episodes),
                                     "--seed",      "7",          "--out",
                                     "traj.csv",    "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }

  Table RunTable(const std::vector<std::string>& args) const {
    const CliResult r = Run(args);
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    return Table(Slurp(dir_ / "traj.csv"));
  }
};

TEST_F(SimulateCommandTest, HeaderAndOneRowPerStep) {
  const CliResult r = Run(Args("mountain-hike", "sm-ellipsoid", "greedy", 3,
                               {"--task-param", "horizon=5", "--task-param", "distractors=3"}));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto lines = Lines(Slurp(dir_ / "traj.csv"));
  ASSERT_EQ(lines.size(), 1u + 3 * 5);
  EXPECT_EQ(lines[0],
            "episode,t,x0,x1,y0,y1,a0,a1,u0,u1,c0,c1,P0_0,P0_1,P1_0,P1_1,trace,contained,distance,"
            "reward,cost,shielded");
  const Table table(Slurp(dir_ / "traj.csv"));
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    EXPECT_EQ(table.rows[i].size(), table.header.size()) << i;
    EXPECT_EQ(table.At(i, "episode"), std::to_string(i / 5));
    EXPECT_EQ(table.At(i, "t"), std::to_string(i % 5));
    EXPECT_EQ(table.At(i, "contained"), "1");  // a guaranteed set, noise inside its bounds
    EXPECT_EQ(table.At(i, "shielded"), "0");
    // The trace is the shape's.
    EXPECT_DOUBLE_EQ(table.Number(i, "trace"), table.Number(i, "P0_0") + table.Number(i, "P1_1"));
  }
  EXPECT_EQ(Entries(), std::vector<std::string>{"traj.csv"});

  // The same columns for every task: safe-nav has 4 states, 4 measured, 2 actions.
  const Table nav = RunTable(Args("safe-nav", "kf", "greedy", 1, {"--task-param", "horizon=3"}));
  std::string header;
  for (const std::string& h : nav.header) header += (header.empty() ? "" : ",") + h;
  EXPECT_EQ(header,
            "episode,t,x0,x1,x2,x3,y0,y1,y2,y3,a0,a1,u0,u1,c0,c1,c2,c3,P0_0,P0_1,P0_2,P0_3,P1_0,"
            "P1_1,P1_2,P1_3,P2_0,P2_1,P2_2,P2_3,P3_0,P3_1,P3_2,P3_3,trace,contained,distance,"
            "reward,cost,shielded");
  EXPECT_EQ(nav.rows.size(), 3u);
}

// The summary: episodes and steps, the return with its interval, cost, containment, time split.
TEST_F(SimulateCommandTest, SummaryOnStdout) {
  const CliResult r = Run(Args("mountain-hike", "kf", "random", 4, {"--task-param", "horizon=10"}));
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* text :
       {"simulate: task mountain-hike (noise uniform), estimator kf, policy random, seed 7\n",
        "episodes 4 x 10 steps = 40 steps\n", "return: mean ", "[95 % CI ", "], std ",
        "cost: mean 0 per episode; 0 of 4 episodes with a violation (0 steps)\n",
        "containment: ", "held yes (conf 0.99)", " misses in 40 steps, max distance ",
        "time per step: environment ", ", estimator ", ", policy ", "wrote traj.csv\n"}) {
    EXPECT_NE(r.out.find(text), std::string::npos) << text << "\nin:\n" << r.out;
  }
  EXPECT_EQ(r.out.find("shield:"), std::string::npos) << r.out;
  const CliResult help = Run({"simulate", "--help"});
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("usage: beliefbench simulate"), std::string::npos);
  EXPECT_NE(Run({"--help"}).out.find("simulate"), std::string::npos);
}

// Byte-identical files and the same summary (timings aside) for 1 and 3 threads.
TEST_F(SimulateCommandTest, ThreadCountChangesNothing) {
  const auto run = [&](const std::string& threads) {
    const CliResult r =
        Run(Args("safe-nav", "pf", "random", 7,
                 {"--task-param", "horizon=40", "--param", "particles=200", "--threads", threads}));
    EXPECT_EQ(r.status, 0) << r.err;
    std::string out;
    for (const std::string& line : Lines(r.out)) {
      if (line.rfind("time per step:", 0) != 0) out += line + "\n";
    }
    return std::make_pair(Slurp(dir_ / "traj.csv"), out);
  };
  const auto [file1, out1] = run("1");
  const auto [file3, out3] = run("3");
  EXPECT_EQ(Lines(file1).size(), 1u + 7 * 40);
  EXPECT_TRUE(file1 == file3) << "the trajectory files differ";
  EXPECT_EQ(out1, out3);
}

// A policy that does not read the belief sees the same truth under any estimator.
TEST_F(SimulateCommandTest, CommonRandomNumbersAcrossEstimators) {
  const std::vector<std::string> task = {"--task-param", "horizon=30"};
  const Table sm = RunTable(Args("safe-nav", "sm-ellipsoid", "random", 2, task));
  const Table kf = RunTable(Args("safe-nav", "kf", "random", 2, task));
  ASSERT_EQ(sm.rows.size(), 60u);
  ASSERT_EQ(kf.rows.size(), 60u);
  bool beliefs_differ = false;
  for (std::size_t i = 0; i < sm.rows.size(); ++i) {
    EXPECT_EQ(sm.Group(i, "x"), kf.Group(i, "x")) << i;
    EXPECT_EQ(sm.Group(i, "y"), kf.Group(i, "y")) << i;
    EXPECT_EQ(sm.Group(i, "a"), kf.Group(i, "a")) << i;
    beliefs_differ = beliefs_differ || sm.Group(i, "P") != kf.Group(i, "P");
  }
  EXPECT_TRUE(beliefs_differ);  // the estimators did run, and differently
}

TEST_F(SimulateCommandTest, NoEstimatorLeavesTheBeliefColumnsEmpty) {
  const CliResult r = Run(Args("safe-nav", "none", "greedy", 2, {"--task-param", "horizon=20"}));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.find("containment"), std::string::npos) << r.out;
  const Table table(Slurp(dir_ / "traj.csv"));
  ASSERT_EQ(table.rows.size(), 40u);
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    ASSERT_EQ(table.rows[i].size(), table.header.size());
    for (const char* group : {"c", "P"}) {
      for (const std::string& cell : table.Group(i, group)) EXPECT_EQ(cell, "") << i;
    }
    for (const char* column : {"trace", "contained", "distance"}) {
      EXPECT_EQ(table.At(i, column), "") << column;
    }
    for (const std::string& cell : table.Group(i, "y")) EXPECT_NE(cell, "");
  }
}

// flicker=1 blanks every observation: the y cells are empty; the baseline still runs (greedy
// holds, random acts) and an estimator keeps predicting.
TEST_F(SimulateCommandTest, FlickerLeavesTheObservationCellsEmpty) {
  const std::vector<std::string> task = {"--task-param", "horizon=8", "--task-param", "flicker=1"};
  for (const char* estimator : {"none", "sm-ellipsoid"}) {
    for (const char* policy : {"random", "greedy"}) {
      const Table table = RunTable(Args("mountain-hike", estimator, policy, 2, task));
      ASSERT_EQ(table.rows.size(), 16u) << estimator << " " << policy;
      for (std::size_t i = 0; i < table.rows.size(); ++i) {
        for (const std::string& cell : table.Group(i, "y")) EXPECT_EQ(cell, "");
        for (const std::string& cell : table.Group(i, "x")) EXPECT_NE(cell, "");
        EXPECT_EQ(table.At(i, "trace").empty(), std::string(estimator) == "none");
      }
    }
  }
}

// safe-nav, seed 7: greedy alone ends up in a hazard; behind the shield it is steered away
// (shielded 1s) and no step has a cost.
TEST_F(SimulateCommandTest, ShieldKeepsGreedyOutOfTheHazards) {
  const std::vector<std::string> task = {"--task-param", "horizon=100"};
  const Table alone = RunTable(Args("safe-nav", "sm-ellipsoid", "greedy", 2, task));
  double cost = 0;
  for (std::size_t i = 0; i < alone.rows.size(); ++i) cost += alone.Number(i, "cost");
  ASSERT_GT(cost, 0) << "pick a seed where greedy alone meets a hazard";

  std::vector<std::string> shielded = task;
  shielded.emplace_back("--shield");
  const CliResult r = Run(Args("safe-nav", "sm-ellipsoid", "greedy", 2, shielded));
  ASSERT_EQ(r.status, 0) << r.err;
  const Table table(Slurp(dir_ / "traj.csv"));
  ASSERT_EQ(table.rows.size(), 200u);
  int changed = 0;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    EXPECT_EQ(table.At(i, "cost"), "0") << i;
    changed += table.At(i, "shielded") == "1" ? 1 : 0;
  }
  EXPECT_GT(changed, 0);
  EXPECT_NE(r.out.find("policy greedy+shield"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("shield: " + std::to_string(changed) + " interventions"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("cost: mean 0 per episode; 0 of 2 episodes"), std::string::npos) << r.out;
}

// The applied input is the action clipped into the action space: Mountain Hike's norm ball of
// radius 0.5 (u == a inside it, a scaled onto its circle outside), safe-nav's box |u_i| <= 2.
TEST_F(SimulateCommandTest, AppliedInputIsTheClippedAction) {
  for (const char* policy : {"random", "greedy"}) {
    const Table hike =
        RunTable(Args("mountain-hike", "kf", policy, 3, {"--task-param", "horizon=25"}));
    ASSERT_EQ(hike.rows.size(), 75u);
    for (std::size_t i = 0; i < hike.rows.size(); ++i) {
      const double a0 = hike.Number(i, "a0"), a1 = hike.Number(i, "a1");
      const double u0 = hike.Number(i, "u0"), u1 = hike.Number(i, "u1");
      const double a = std::hypot(a0, a1);
      EXPECT_LE(std::hypot(u0, u1), 0.5 * (1 + 1e-15)) << policy << " row " << i;
      if (a <= 0.5) {
        EXPECT_EQ(hike.Group(i, "u"), hike.Group(i, "a")) << policy << " row " << i;
      } else {
        EXPECT_NEAR(u0, a0 * 0.5 / a, 1e-15) << policy << " row " << i;
        EXPECT_NEAR(u1, a1 * 0.5 / a, 1e-15) << policy << " row " << i;
      }
    }
    const Table nav = RunTable(Args("safe-nav", "kf", policy, 2, {"--task-param", "horizon=25"}));
    for (std::size_t i = 0; i < nav.rows.size(); ++i) {
      for (const char* k : {"0", "1"}) {
        const double a = nav.Number(i, std::string("a") + k);
        EXPECT_EQ(nav.Number(i, std::string("u") + k), std::clamp(a, -2.0, 2.0))
            << policy << " row " << i;
      }
    }
  }
}

TEST_F(SimulateCommandTest, BadInputNamesTheOption) {
  const auto with = [](std::vector<std::string> extra) {
    std::vector<std::string> args = Args("safe-nav", "kf", "greedy", 2);
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  ExpectBadInput(Args("safe-naw", "kf", "greedy", 2), "--task: unknown task 'safe-naw'");
  ExpectBadInput(
      Args("safe-nav", "kff", "greedy", 2),
      "--estimator: unknown estimator 'kff' (valid: ekf, kf, pf, sbm, sm-box, sm-ellipsoid, "
      "sm-sdp, ukf, none)");
  ExpectBadInput(Args("safe-nav", "kf", "gredy", 2), "--policy: unknown policy 'gredy'");
  ExpectBadInput(with({"--noise", "boundry"}), "--noise: unknown noise generator 'boundry'");
  ExpectBadInput(with({"--task-param", "horizn=5"}), "--task safe-nav: unknown parameter 'horizn'");
  ExpectBadInput(with({"--task-param", "horizon=0"}), "--task safe-nav: horizon: '0' is outside");
  ExpectBadInput(with({"--task-param", "flicker=1.5"}),
                 "--task safe-nav: flicker: '1.5' is outside [0, 1]");
  ExpectBadInput(with({"--task-param", "flicker=-0.1"}), "--task safe-nav: flicker");
  ExpectBadInput(with({"--task-param", "novalue"}), "--task-param: 'novalue'");
  ExpectBadInput(with({"--noise-param", "q=1"}), "--noise uniform: unknown parameter 'q'");
  ExpectBadInput(with({"--param", "confidance=0.9"}), "--estimator kf: unknown parameter");
  ExpectBadInput(with({"--param", "confidence=2"}), "--estimator kf: confidence: '2' is outside");
  ExpectBadInput(with({"--policy-param", "aproach_steps=2"}),
                 "--policy greedy: unknown parameter 'aproach_steps'");
  ExpectBadInput(with({"--policy-param", "approach_steps=abc"}),
                 "--policy greedy: approach_steps: 'abc'");
  ExpectBadInput(with({"--shield", "--shield-param", "grid=1"}), "--shield: grid: '1' is outside");
  ExpectBadInput(with({"--shield", "--shield-param", "gird=3"}),
                 "--shield: unknown parameter 'gird'");
  ExpectBadInput(with({"--shield-param", "grid=3"}), "--shield-param: needs --shield");
  ExpectBadInput(with({"--shield=yes"}), "--shield: takes no value");
  ExpectBadInput(Args("safe-nav", "none", "greedy", 2, {"--shield"}),
                 "--shield: the shield predicts from the estimator's belief set");
  ExpectBadInput(Args("safe-nav", "none", "greedy", 2, {"--param", "confidence=0.9"}),
                 "--estimator: estimator none (the observation baseline) takes no parameters");
  ExpectBadInput(with({"--threads", "0"}), "--threads: '0' is outside [1, 1024]");
  ExpectBadInput(with({"--threads", "many"}), "--threads: 'many' is not a whole number");
  ExpectBadInput(with({"extra"}), "simulate: unexpected argument 'extra'");

  // Missing and malformed required options, by removing or replacing one of Args'.
  const auto without = [](const std::string& option) {
    std::vector<std::string> args = Args("safe-nav", "kf", "greedy", 2);
    const auto at = std::find(args.begin(), args.end(), option);
    args.erase(at, at + 2);
    return args;
  };
  ExpectBadInput(without("--out"), "--out: missing (required)");
  ExpectBadInput(without("--episodes"), "--episodes: missing (required)");
  ExpectBadInput(without("--policy"), "--policy: missing (required)");
  ExpectBadInput(without("--task"), "--task: missing (required)");
  ExpectBadInput(without("--estimator"), "--estimator: missing (required)");
  ExpectBadInput(without("--seed"), "--seed: missing (required)");
  const auto replaced = [](const std::string& option, const std::string& value) {
    std::vector<std::string> args = Args("safe-nav", "kf", "greedy", 2);
    *(std::find(args.begin(), args.end(), option) + 1) = value;
    return args;
  };
  ExpectBadInput(replaced("--episodes", "0"), "--episodes: '0' is outside [1, 1000000]");
  ExpectBadInput(replaced("--episodes", "1000001"), "--episodes: '1000001' is outside");
  ExpectBadInput(replaced("--episodes", "2.5"), "--episodes: '2.5'");
  ExpectBadInput(replaced("--seed", "-1"), "--seed: '-1' is outside [0, 9007199254740991]");
  ExpectBadInput(replaced("--seed", "9007199254740992"), "--seed: '9007199254740992' is outside");
  ExpectBadInput(replaced("--seed", "x"), "--seed: 'x'");
  ExpectBadInput(replaced("--out", "no-such-dir/traj.csv"), "--out no-such-dir/traj.csv");
  ExpectBadInput(replaced("--out", "-"), "--out");
}

}  // namespace
