// Reading results.sqlite back (results_reader.h) from databases built through the SQLite C API in
// the documented layout: versions 1, 2 and 3, and each kind of bad file.
#include "bb/reports/results_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "bb/core/error.h"
#include "support/results_fixture.h"
#include "support/temp_dir.h"

namespace bb {
namespace {

using testing::TempDir;
using testing::WriteFixtureDatabase;

// The message of the InputError `read` throws ("" when it throws none).
template <typename F>
std::string InputErrorOf(F&& read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ResultsReaderTest, ReadsEveryTableOfVersion2) {
  TempDir dir("bb-reader");
  const auto path = dir.path() / "results.sqlite";
  WriteFixtureDatabase(path, 2);
  const ResultsDatabase r = ReadResultsDatabase(path);
  EXPECT_EQ(r.schema_version, 2);
  EXPECT_TRUE(r.has_step_table);
  EXPECT_EQ(r.experiment.kind, "open_loop");
  EXPECT_EQ(r.experiment.suite_name, "fixture");
  EXPECT_EQ(r.experiment.Value("cpu_model"), "CPU X");
  EXPECT_EQ(r.experiment.Value("wall_seconds"), "1.5");
  EXPECT_EQ(r.experiment.columns.size(), 22u);
  EXPECT_EQ(r.experiment.columns.front().name, "id");
  EXPECT_EQ(r.experiment.columns.back().name, "status");

  ASSERT_EQ(r.cells.size(), 4u);
  const CellRecord& sm = r.cells[0];
  EXPECT_EQ(sm.estimator, "sm-ellipsoid");
  ASSERT_TRUE(sm.containment.has_value());
  EXPECT_TRUE(sm.containment->guarantee_held);
  EXPECT_TRUE(std::isnan(sm.containment->level));  // NULL reads as NaN
  EXPECT_DOUBLE_EQ(sm.containment->ns_median, 800);
  EXPECT_EQ(sm.state_dim, 1);
  EXPECT_EQ(sm.trial_rows, 2);
  ASSERT_EQ(sm.steps.size(), 6u);
  // Ordered by trial, then t, whatever the insertion order.
  EXPECT_EQ(sm.steps[0].trial, 0);
  EXPECT_EQ(sm.steps[0].t, 0);
  EXPECT_DOUBLE_EQ(sm.steps[0].trace, 1);
  EXPECT_EQ(sm.steps[5].trial, 1);
  EXPECT_DOUBLE_EQ(sm.steps[5].trace, 4);
  EXPECT_TRUE(std::isnan(sm.steps[0].reward));

  const CellRecord& kf = r.cells[1];
  EXPECT_FALSE(kf.containment->guarantee_held);
  EXPECT_DOUBLE_EQ(kf.containment->level, 0.99);
  EXPECT_TRUE(std::isnan(kf.containment->rmse));
  EXPECT_TRUE(std::isnan(kf.steps.back().trace));
  EXPECT_FALSE(kf.steps.back().contained.has_value());
  EXPECT_EQ(kf.steps.front().contained, false);

  const CellRecord& failed = r.cells[2];
  EXPECT_EQ(failed.error, "pf: exploded");
  EXPECT_FALSE(failed.containment.has_value());
  EXPECT_FALSE(failed.state_dim.has_value());

  const CellRecord& loop = r.cells[3];
  EXPECT_TRUE(loop.closed_loop);
  EXPECT_EQ(loop.policy, "greedy");
  EXPECT_FALSE(loop.shield);
  ASSERT_TRUE(loop.closed_loop_summary.has_value());
  EXPECT_DOUBLE_EQ(loop.closed_loop_summary->return_mean, -150.5);
  EXPECT_DOUBLE_EQ(loop.closed_loop_summary->return_ci_low, -240.3);
  EXPECT_EQ(loop.closed_loop_summary->violation_episodes, 1);
  EXPECT_EQ(loop.state_dim, 2);
}

TEST(ResultsReaderTest, ReadsTheInstructionSetOfVersion3) {
  TempDir dir("bb-reader");
  const auto path = dir.path() / "v3.sqlite";
  WriteFixtureDatabase(path, 3);
  const ResultsDatabase r = ReadResultsDatabase(path);
  EXPECT_EQ(r.schema_version, 3);
  EXPECT_TRUE(r.has_step_table);
  EXPECT_EQ(r.experiment.columns.size(), 23u);
  EXPECT_EQ(r.experiment.Value("instruction_set"), testing::kFixtureInstructionSet);
  ASSERT_EQ(r.cells.size(), 4u);
  EXPECT_EQ(r.cells[0].steps.size(), 6u);
}

TEST(ResultsReaderTest, ReadsVersion1WithoutDimensionsOrSteps) {
  TempDir dir("bb-reader");
  const auto path = dir.path() / "v1.sqlite";
  WriteFixtureDatabase(path, 1);
  const ResultsDatabase r = ReadResultsDatabase(path);
  EXPECT_EQ(r.schema_version, 1);
  EXPECT_FALSE(r.has_step_table);
  ASSERT_EQ(r.cells.size(), 4u);
  EXPECT_FALSE(r.cells[0].state_dim.has_value());
  EXPECT_TRUE(r.cells[0].steps.empty());
  EXPECT_TRUE(r.cells[0].containment.has_value());
}

TEST(ResultsReaderTest, RefusesOtherVersionsNamingTheFile) {
  TempDir dir("bb-reader");
  const auto path = dir.path() / "future.sqlite";
  WriteFixtureDatabase(path, 2);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  testing::ExecSql(db, "PRAGMA user_version = 9");
  sqlite3_close(db);
  const std::string message = InputErrorOf([&] { ReadResultsDatabase(path); });
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_NE(message.find("schema version 9"), std::string::npos) << message;
}

TEST(ResultsReaderTest, RefusesAFileThatIsNotADatabase) {
  TempDir dir("bb-reader");
  const auto path = dir.path() / "results.sqlite";
  testing::WriteFile(path, "this is not SQLite, only some text that is long enough to look odd\n");
  const std::string message = InputErrorOf([&] { ReadResultsDatabase(path); });
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_NE(message.find("not a database"), std::string::npos) << message;
}

TEST(ResultsReaderTest, RefusesAnEmptyOrIncompleteDatabase) {
  TempDir dir("bb-reader");
  const auto empty = dir.path() / "empty.sqlite";
  testing::WriteFile(empty, "");
  EXPECT_NE(InputErrorOf([&] { ReadResultsDatabase(empty); }).find("is empty"), std::string::npos);

  const auto partial = dir.path() / "partial.sqlite";
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(partial.c_str(), &db), SQLITE_OK);
  testing::ExecSql(db, "CREATE TABLE experiment (id INTEGER); PRAGMA user_version = 1");
  sqlite3_close(db);
  EXPECT_NE(InputErrorOf([&] { ReadResultsDatabase(partial); }).find("without its table 'cell'"),
            std::string::npos);
}

TEST(ResultsReaderTest, FindsTheDatabaseOfAFolder) {
  TempDir dir("bb-reader");
  EXPECT_NE(InputErrorOf([&] { ResultsDatabasePath(dir.path()); }).find("holds no results.sqlite"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([&] { ResultsDatabasePath(dir.path() / "nope"); }).find("no such file"),
            std::string::npos);
  WriteFixtureDatabase(dir.path() / "results.sqlite", 1);
  EXPECT_EQ(ResultsDatabasePath(dir.path()), dir.path() / "results.sqlite");
  EXPECT_EQ(ResultsDatabasePath(dir.path() / "results.sqlite"), dir.path() / "results.sqlite");
}

}  // namespace
}  // namespace bb
