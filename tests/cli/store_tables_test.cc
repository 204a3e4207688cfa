// results.sqlite's trial and step tables as `beliefbench run` writes them: one trial row per
// trial of every cell, step rows for the trials `record_steps` names, figures that add up to the
// cell's, steps that `beliefbench estimate` reproduces, and the same rows for any thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/sqlite_rows.h"
#include "support/cli_harness.h"

namespace {

namespace fs = std::filesystem;

using bb::testing::CsvFields;
using bb::testing::ExactRows;
using bb::testing::Lines;
using bb::testing::Query;
using bb::testing::Reals;
using bb::testing::Slurp;
using bb::testing::WriteFile;

// Two scenarios x two estimators, 5 trials of 20 steps; kf misses on the boundary noise (its
// first miss is replayed), and the first two trials are recorded.
constexpr const char* kSuite = R"(name: tables
seed: 3
trials: 5
steps: 20
record_steps: 2
scenarios:
  - type: scalar
    noise: boundary
  - type: constant-velocity
    noise: uniform
    missing_probability: 0.2
estimators:
  - type: sm-ellipsoid
  - type: kf
)";

class StoreTablesTest : public bb::testing::CliFixture {
 protected:
  StoreTablesTest() : CliFixture("bb-store-tables") {}

  fs::path RunInto(const std::string& out, const std::string& threads) const {
    const bb::testing::CliResult r =
        Run({"run", "tables.yaml", "--out", out, "--threads", threads, "--quiet"});
    EXPECT_EQ(r.status, 0) << r.err;
    return dir_ / out / "results.sqlite";
  }
};

std::string One(const fs::path& db, const std::string& sql) {
  const auto rows = Query(db, sql);
  return rows.empty() || rows[0].empty() ? "" : rows[0][0];
}

TEST_F(StoreTablesTest, TrialAndStepRowsMatchTheTrialsAndRecordSteps) {
  WriteFile(dir_ / "tables.yaml", kSuite);
  const fs::path db = RunInto("out", "2");
  EXPECT_EQ(One(db, "SELECT count(*) FROM trial"), "20");  // 4 cells x 5 trials
  EXPECT_EQ(One(db, "SELECT count(*) FROM step"), "160");  // 4 cells x 2 trials x 20
  EXPECT_EQ(One(db, "SELECT max(trial) FROM step"), "1");  // trials 0 and 1 only
  EXPECT_EQ(One(db, "SELECT count(*) FROM trial WHERE steps = 20"), "20");
  // The dimensions of the scalar (1, 1) and constant-velocity (4, 2) scenarios.
  EXPECT_EQ(
      Query(db, "SELECT state_dim, obs_dim FROM cell ORDER BY cell_index"),
      (std::vector<std::vector<std::string>>{{"1", "1"}, {"1", "1"}, {"4", "2"}, {"4", "2"}}));
  // Per-trial counts add up to the cell's; the largest per-trial distance is the cell's.
  const auto sums = Query(db, R"sql(
SELECT s.misses, sum(t.misses), s.unresolved_steps, sum(t.unresolved_steps), s.diverged_steps,
       sum(t.diverged_steps), s.inconsistent_steps, sum(t.inconsistent_steps), s.total_steps,
       sum(t.steps), s.max_distance = max(t.max_distance)
FROM cell c JOIN cell_summary s ON s.cell_id = c.id JOIN trial t ON t.cell_id = c.id
GROUP BY c.id ORDER BY c.cell_index)sql");
  ASSERT_EQ(sums.size(), 4u);
  for (const auto& row : sums) {
    for (std::size_t i = 0; i + 1 < row.size(); i += 2) EXPECT_EQ(row[i], row[i + 1]);
    EXPECT_EQ(row.back(), "1");
  }
  EXPECT_NE(sums[1][0], "0");  // kf on the boundary noise misses: the sums are not all zero
  // Open loop: no closed-loop columns.
  EXPECT_EQ(One(db, "SELECT count(*) FROM trial WHERE return IS NOT NULL OR cost IS NOT NULL"),
            "0");
  EXPECT_EQ(One(db, "SELECT count(*) FROM step WHERE reward IS NOT NULL"), "0");
  // A trial's mean trace is the mean of its steps' traces (a recorded trial, no diverged step).
  const auto means = Reals(db,
                           "SELECT t.mean_trace - (SELECT avg(trace) FROM step s WHERE "
                           "s.cell_id = t.cell_id AND s.trial = t.trial) FROM trial t "
                           "WHERE t.trial < 2");
  ASSERT_EQ(means.size(), 8u);
  for (const double d : means) EXPECT_LT(std::abs(d), 1e-12);
}

// The step rows of a recorded trial are what `beliefbench estimate` prints for that trial's data
// (the replay of kf's first miss, trial 0 of cell 1).
TEST_F(StoreTablesTest, StepRowsMatchEstimateOnTheTrialsData) {
  WriteFile(dir_ / "tables.yaml", kSuite);
  const fs::path db = RunInto("out", "2");
  ASSERT_TRUE(fs::exists(dir_ / "out" / "replays" / "cell-1-trial-0.csv"));
  const bb::testing::CliResult est =
      Run({"estimate", "--scenario", "scalar", "--data", "out/replays/cell-1-trial-0.csv",
           "--estimator", "kf", "--out", "est.csv"});
  ASSERT_EQ(est.status, 0) << est.err;
  const std::vector<std::string> lines = Lines(Slurp(dir_ / "est.csv"));
  const std::vector<std::string> header = CsvFields(lines.at(0));
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const auto steps = ExactRows(db,
                               "SELECT s.t, s.trace, s.distance, s.contained FROM step s JOIN cell "
                               "c ON c.id = s.cell_id WHERE c.cell_index = 1 AND s.trial = 0 "
                               "ORDER BY s.t");
  ASSERT_EQ(steps.size(), 20u);
  ASSERT_EQ(lines.size(), 21u);
  for (const std::size_t t : {0u, 1u, 7u, 19u}) {
    const std::vector<std::string> row = CsvFields(lines[t + 1]);
    EXPECT_EQ(steps[t][0], std::to_string(t));
    EXPECT_EQ(std::stod(steps[t][1]), std::stod(row.at(column("trace")))) << "t = " << t;
    EXPECT_EQ(std::stod(steps[t][2]), std::stod(row.at(column("distance")))) << "t = " << t;
    EXPECT_EQ(steps[t][3] == "1", row.at(column("contained")) == "true") << "t = " << t;
  }
  EXPECT_EQ(steps[1][3], "0");  // the first miss, at t = 1
}

TEST_F(StoreTablesTest, TrialAndStepRowsDoNotDependOnTheThreadCount) {
  WriteFile(dir_ / "tables.yaml", kSuite);
  const fs::path one = RunInto("one", "1");
  const fs::path two = RunInto("two", "2");
  // Every column but the timings (ns_mean, ns), by cell index.
  const std::string trials =
      "SELECT c.cell_index, t.trial, t.steps, t.misses, t.inconsistent_steps, "
      "t.unresolved_steps, t.diverged_steps, t.max_distance, t.mean_trace, t.rmse, t.return, "
      "t.cost, t.violation_steps, t.shield_interventions FROM trial t JOIN cell c ON c.id = "
      "t.cell_id ORDER BY c.cell_index, t.trial";
  const std::string steps =
      "SELECT c.cell_index, s.trial, s.t, s.trace, s.distance, s.contained, s.error_norm, "
      "s.reward, s.cost FROM step s JOIN cell c ON c.id = s.cell_id ORDER BY c.cell_index, "
      "s.trial, s.t";
  EXPECT_EQ(ExactRows(one, trials), ExactRows(two, trials));
  EXPECT_EQ(ExactRows(one, steps), ExactRows(two, steps));
  EXPECT_EQ(ExactRows(one, trials).size(), 20u);
  EXPECT_EQ(ExactRows(one, steps).size(), 160u);
}

// Closed loop: one row per episode with its return and cost, containment columns NULL without an
// estimator, and step rows with the transitions' rewards, which add up to the episode's return.
TEST_F(StoreTablesTest, ClosedLoopTrialRowsCarryTheEpisodesReturnAndCost) {
  WriteFile(dir_ / "loop.yaml", R"(name: loop
seed: 7
trials: 3
record_steps: 1
tasks:
  - {name: nav, type: safe-nav, params: {horizon: 40}, noise: boundary}
estimators:
  - type: kf
  - type: none
policies:
  - type: greedy
)");
  const bb::testing::CliResult r =
      Run({"run", "loop.yaml", "--out", "out", "--threads", "2", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path db = dir_ / "out" / "results.sqlite";
  EXPECT_EQ(One(db, "SELECT count(*) FROM trial"), "6");
  EXPECT_EQ(One(db, "SELECT count(*) FROM step"), "80");  // 2 cells x episode 0 x 40 steps
  EXPECT_EQ(One(db,
                "SELECT count(*) FROM trial t JOIN cell c ON c.id = t.cell_id WHERE "
                "c.estimator_type = 'none' AND (t.misses IS NOT NULL OR t.ns_mean IS NOT NULL)"),
            "0");
  EXPECT_EQ(One(db,
                "SELECT count(*) FROM trial t JOIN cell c ON c.id = t.cell_id WHERE "
                "c.estimator_type = 'kf' AND t.misses IS NULL"),
            "0");
  EXPECT_EQ(One(db, "SELECT count(*) FROM trial WHERE return IS NULL OR cost IS NULL"), "0");
  EXPECT_EQ(One(db, "SELECT count(*) FROM step WHERE reward IS NULL"), "0");
  // The violation steps add up to the cell's; the episodes' returns average to its mean.
  const auto cells = Query(db, R"sql(
SELECT l.violation_steps, sum(t.violation_steps), l.shield_interventions,
       sum(t.shield_interventions), l.total_steps, sum(t.steps)
FROM cell c JOIN closed_loop_summary l ON l.cell_id = c.id JOIN trial t ON t.cell_id = c.id
GROUP BY c.id ORDER BY c.cell_index)sql");
  ASSERT_EQ(cells.size(), 2u);
  for (const auto& row : cells) {
    EXPECT_EQ(row[0], row[1]);
    EXPECT_EQ(row[2], row[3]);
    EXPECT_EQ(row[4], row[5]);
  }
  const auto gaps = Reals(db, R"sql(
SELECT l.return_mean - avg(t.return) FROM cell c JOIN closed_loop_summary l ON l.cell_id = c.id
JOIN trial t ON t.cell_id = c.id GROUP BY c.id)sql");
  for (const double g : gaps) EXPECT_LT(std::abs(g), 1e-9);
  const auto episode = Reals(db, R"sql(
SELECT t.return - (SELECT sum(s.reward) FROM step s WHERE s.cell_id = t.cell_id AND s.trial = 0)
FROM trial t WHERE t.trial = 0)sql");
  ASSERT_EQ(episode.size(), 2u);
  for (const double g : episode) EXPECT_LT(std::abs(g), 1e-9);
}

}  // namespace
