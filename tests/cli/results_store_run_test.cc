// results.sqlite as `beliefbench run` writes it: one experiment, one row per cell with the same
// numbers as summary.csv, for an open-loop and a closed-loop suite, and replaced with the folder.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/small_suite.h"
#include "cli/sqlite_rows.h"
#include "support/cli_harness.h"

namespace {

namespace fs = std::filesystem;

using bb::testing::CsvFields;
using bb::testing::Lines;
using bb::testing::Slurp;
using bb::testing::WriteFile;

using bb::testing::Query;
using bb::testing::Reals;

// summary.csv as rows of named fields.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  const std::string& At(std::size_t row, const std::string& column) const {
    const auto at = std::find(header.begin(), header.end(), column);
    EXPECT_NE(at, header.end()) << column;
    return rows.at(row).at(static_cast<std::size_t>(at - header.begin()));
  }
};

Csv ReadCsv(const fs::path& path) {
  const std::vector<std::string> lines = Lines(Slurp(path));
  Csv csv;
  csv.header = CsvFields(lines.at(0));
  for (std::size_t i = 1; i < lines.size(); ++i) csv.rows.push_back(CsvFields(lines[i]));
  return csv;
}

class ResultsStoreRunTest : public bb::testing::CliFixture {
 protected:
  ResultsStoreRunTest() : CliFixture("bb-store-run") {}
};

TEST_F(ResultsStoreRunTest, OpenLoopCellsMatchSummaryCsv) {
  WriteFile(dir_ / "small.yaml", bb::testing::SmallSuite(3));
  const bb::testing::CliResult r = Run({"run", "small.yaml", "--out", "out", "--threads", "2"});
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path db = dir_ / "out" / "results.sqlite";
  ASSERT_TRUE(fs::exists(db)) << r.out;
  EXPECT_FALSE(fs::exists(db.string() + "-wal"));
  EXPECT_EQ(Query(db, "PRAGMA user_version"), (std::vector<std::vector<std::string>>{{"3"}}));
  // The build's instruction set, as --version prints it, and the same in results.json.
  EXPECT_EQ(Query(db, "SELECT instruction_set FROM experiment"),
            (std::vector<std::vector<std::string>>{{BB_INSTRUCTION_SET}}));
  EXPECT_EQ(nlohmann::json::parse(Slurp(dir_ / "out" / "results.json"))["host"]["instruction_set"],
            BB_INSTRUCTION_SET);

  const auto experiment =
      Query(db,
            "SELECT kind, suite_name, seed, trials, steps, threads, status, suite_text, "
            "ended_at IS NOT NULL FROM experiment");
  ASSERT_EQ(experiment.size(), 1u);
  EXPECT_EQ(experiment[0], (std::vector<std::string>{"open_loop", "small", "3", "3", "20", "2",
                                                     "finished", bb::testing::SmallSuite(3), "1"}));

  const Csv csv = ReadCsv(dir_ / "out" / "summary.csv");
  const auto cells = Query(db,
                           "SELECT c.scenario, c.noise, c.estimator, c.estimator_type, s.trials, "
                           "s.total_steps, s.misses, s.guarantee_held, s.guarantee FROM cell c "
                           "JOIN cell_summary s ON s.cell_id = c.id ORDER BY c.cell_index");
  ASSERT_EQ(cells.size(), csv.rows.size());
  ASSERT_EQ(cells.size(), 4u);
  const auto rates = Reals(db,
                           "SELECT s.containment_rate FROM cell c JOIN cell_summary s ON "
                           "s.cell_id = c.id ORDER BY c.cell_index");
  const auto traces = Reals(db,
                            "SELECT s.max_trace FROM cell c JOIN cell_summary s ON "
                            "s.cell_id = c.id ORDER BY c.cell_index");
  for (std::size_t i = 0; i < cells.size(); ++i) {
    EXPECT_EQ(cells[i][0], csv.At(i, "scenario"));
    EXPECT_EQ(cells[i][1], csv.At(i, "noise"));
    EXPECT_EQ(cells[i][2], csv.At(i, "estimator"));
    EXPECT_EQ(cells[i][3], csv.At(i, "estimator_type"));
    EXPECT_EQ(cells[i][4], csv.At(i, "trials"));
    EXPECT_EQ(cells[i][5], csv.At(i, "total_steps"));
    EXPECT_EQ(cells[i][6], csv.At(i, "misses"));
    EXPECT_EQ(cells[i][7] == "1", csv.At(i, "guarantee_held") == "true")
        << csv.At(i, "guarantee_held");
    EXPECT_EQ(cells[i][8], csv.At(i, "guarantee"));
    // summary.csv writes doubles round-trip exact: they parse back to the stored double.
    EXPECT_EQ(rates.at(i), std::stod(csv.At(i, "containment_rate")));
    EXPECT_EQ(traces.at(i), std::stod(csv.At(i, "max_trace")));
  }

  // A second run replaces the folder, database included: still one experiment.
  ASSERT_EQ(Run({"run", "small.yaml", "--out", "out", "--threads", "1"}).status, 0);
  EXPECT_EQ(Query(db, "SELECT count(*), max(threads) FROM experiment"),
            (std::vector<std::vector<std::string>>{{"1", "1"}}));
}

TEST_F(ResultsStoreRunTest, ClosedLoopCellsMatchSummaryCsv) {
  WriteFile(dir_ / "loop.yaml", R"(name: loop
seed: 7
trials: 2
tasks:
  - {name: nav, type: safe-nav, params: {horizon: 40}, noise: boundary}
estimators:
  - type: kf
  - type: none
policies:
  - type: greedy
  - {type: greedy, shield: {grid: 9}, estimators: [kf]}
)");
  const bb::testing::CliResult r = Run({"run", "loop.yaml", "--out", "out", "--threads", "2"});
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path db = dir_ / "out" / "results.sqlite";
  const Csv csv = ReadCsv(dir_ / "out" / "summary.csv");
  const auto cells =
      Query(db,
            "SELECT c.kind, c.scenario, c.estimator, c.policy, c.shield, l.episodes, "
            "l.total_steps, l.shield_interventions FROM cell c JOIN closed_loop_summary l ON "
            "l.cell_id = c.id ORDER BY c.cell_index");
  ASSERT_EQ(cells.size(), csv.rows.size());
  ASSERT_EQ(cells.size(), 3u);
  const auto returns = Reals(db,
                             "SELECT l.return_mean FROM cell c JOIN closed_loop_summary l ON "
                             "l.cell_id = c.id ORDER BY c.cell_index");
  for (std::size_t i = 0; i < cells.size(); ++i) {
    EXPECT_EQ(cells[i][0], "closed_loop");
    EXPECT_EQ(cells[i][1], csv.At(i, "task"));
    EXPECT_EQ(cells[i][2], csv.At(i, "estimator"));
    EXPECT_EQ(cells[i][3], csv.At(i, "policy"));
    EXPECT_EQ(cells[i][4] == "1", csv.At(i, "shield") == "true") << csv.At(i, "shield");
    EXPECT_EQ(cells[i][5], csv.At(i, "episodes"));
    EXPECT_EQ(cells[i][6], csv.At(i, "total_steps"));
    EXPECT_EQ(cells[i][7], csv.At(i, "shield_interventions"));
    EXPECT_EQ(returns.at(i), std::stod(csv.At(i, "return_mean")));
  }
  EXPECT_EQ(Query(db, "SELECT kind, status FROM experiment"),
            (std::vector<std::vector<std::string>>{{"closed_loop", "finished"}}));
}

}  // namespace
