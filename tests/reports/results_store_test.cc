// The results database: its schema is created and versioned, a database of another version or a
// file that is not one is refused with a message naming it (and left as it was), and cells are
// stored with their numbers exact.
#include "bb/reports/results_store.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "bb/core/error.h"
#include "bb/core/instruction_set.h"
#include "bb/reports/json_report.h"
#include "sample_report.h"
#include "support/temp_dir.h"

namespace bb {
namespace {

namespace fs = std::filesystem;

// A read-only connection for checking what the store wrote.
class Reader {
  // Runs `sql` and reads its first row (which must exist) with `read`.
  template <typename F>
  auto WithRow(const std::string& sql, F&& read) {
    sqlite3_stmt* stmt = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt, nullptr), SQLITE_OK)
        << sql << ": " << sqlite3_errmsg(db_);
    EXPECT_EQ(sqlite3_step(stmt), SQLITE_ROW) << sql;
    auto value = read(stmt);
    sqlite3_finalize(stmt);
    return value;
  }

 public:
  explicit Reader(const fs::path& path) {
    EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  ~Reader() { sqlite3_close(db_); }

  // The first row's column `column` of `sql`, by type; the row must exist.
  std::int64_t Int(const std::string& sql, int column = 0) {
    return WithRow(sql, [&](sqlite3_stmt* s) { return sqlite3_column_int64(s, column); });
  }
  double Real(const std::string& sql, int column = 0) {
    return WithRow(sql, [&](sqlite3_stmt* s) { return sqlite3_column_double(s, column); });
  }
  std::string Text(const std::string& sql, int column = 0) {
    return WithRow(sql, [&](sqlite3_stmt* s) {
      const unsigned char* text = sqlite3_column_text(s, column);
      return text ? std::string(reinterpret_cast<const char*>(text)) : std::string("NULL");
    });
  }
  int Type(const std::string& sql, int column = 0) {
    return WithRow(sql, [&](sqlite3_stmt* s) { return sqlite3_column_type(s, column); });
  }

 private:
  sqlite3* db_ = nullptr;
};

ExperimentInfo SampleExperiment() {
  ExperimentInfo info;
  info.run = testing::SampleReport().run;
  info.suite_text = "name: unit\n";
  info.git_commit = "0123456789ab";
  return info;
}

// Writes a database whose user_version is `version` (and one table), without the store.
void WriteForeignDatabase(const fs::path& path, int version) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  const std::string sql =
      "CREATE TABLE t (x INTEGER); PRAGMA user_version = " + std::to_string(version) + ";";
  ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
}

TEST(ResultsStoreTest, CreatesAVersionedSchemaAndReopensIt) {
  testing::TempDir dir("bb-store");
  const fs::path path = dir.path() / "results.sqlite";
  {
    ResultsStore store(path);
    store.Close();
  }
  EXPECT_FALSE(fs::exists(path.string() + "-wal"));
  EXPECT_FALSE(fs::exists(path.string() + "-shm"));
  {
    Reader reader(path);
    EXPECT_EQ(reader.Int("PRAGMA user_version"), kResultsSchemaVersion);
    EXPECT_EQ(reader.Int("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name IN "
                         "('experiment', 'cell', 'cell_summary', 'closed_loop_summary')"),
              4);
  }
  // A second run appends to the same database.
  ResultsStore again(path);
  EXPECT_EQ(again.BeginExperiment(SampleExperiment()), 1);
  EXPECT_EQ(again.BeginExperiment(SampleExperiment()), 2);
}

TEST(ResultsStoreTest, WritesInWalModeWhileOpen) {
  testing::TempDir dir("bb-store");
  const fs::path path = dir.path() / "results.sqlite";
  ResultsStore store(path);
  store.BeginExperiment(SampleExperiment());
  Reader reader(path);
  EXPECT_EQ(reader.Text("PRAGMA journal_mode"), "wal");
  EXPECT_EQ(reader.Text("SELECT status FROM experiment"), "running");
}

TEST(ResultsStoreTest, RefusesAnotherSchemaVersionNamingTheFile) {
  testing::TempDir dir("bb-store");
  for (const int version : {0, 1, 2, 7}) {
    const fs::path path = dir.path() / ("v" + std::to_string(version) + ".sqlite");
    WriteForeignDatabase(path, version);
    const std::string before = testing::Slurp(path);
    try {
      ResultsStore store(path);
      ADD_FAILURE() << "version " << version << " was accepted";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      EXPECT_NE(what.find(path.string()), std::string::npos) << what;
      EXPECT_NE(what.find("schema version " + std::to_string(version)), std::string::npos) << what;
    }
    EXPECT_EQ(testing::Slurp(path), before) << "version " << version;
    EXPECT_FALSE(fs::exists(path.string() + "-wal"));
  }
}

TEST(ResultsStoreTest, RefusesAFileThatIsNotADatabase) {
  testing::TempDir dir("bb-store");
  const fs::path path = dir.path() / "notes.sqlite";
  testing::WriteFile(path, "these are my notes, not a database\n");
  try {
    ResultsStore store(path);
    ADD_FAILURE() << "a text file was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
  }
  EXPECT_EQ(testing::Slurp(path), "these are my notes, not a database\n");
}

TEST(ResultsStoreTest, StoresTheExperimentAndEachCellWithExactNumbers) {
  testing::TempDir dir("bb-store");
  const fs::path path = dir.path() / "results.sqlite";
  const Report report = testing::SampleReport();
  {
    ResultsStore store(path);
    const std::int64_t id = store.BeginExperiment(SampleExperiment());
    for (std::size_t i = 0; i < report.cells.size(); ++i) {
      store.AddCell(id, static_cast<int>(i), report.cells[i], {});
    }
    store.EndExperiment(id, ExperimentStatus::kFinished, "2024-05-01T12:00:01Z", 0.25);
    store.Close();
  }
  Reader reader(path);
  EXPECT_EQ(reader.Text("SELECT status FROM experiment"), "finished");
  EXPECT_EQ(reader.Text("SELECT ended_at FROM experiment"), "2024-05-01T12:00:01Z");
  EXPECT_EQ(reader.Text("SELECT git_commit FROM experiment"), "0123456789ab");
  EXPECT_EQ(reader.Text("SELECT suite_text FROM experiment"), "name: unit\n");
  // The largest seed comes back as its two's complement.
  EXPECT_EQ(static_cast<std::uint64_t>(reader.Int("SELECT seed FROM experiment")), report.run.seed);
  EXPECT_EQ(reader.Type("SELECT cores FROM experiment"), SQLITE_INTEGER);
  EXPECT_NE(reader.Text("SELECT compiler FROM experiment"), "");
  // The build's own, whatever the run info says (a property of the binary, like the compiler).
  EXPECT_EQ(reader.Text("SELECT instruction_set FROM experiment"), InstructionSet());

  EXPECT_EQ(reader.Int("SELECT count(*) FROM cell"),
            static_cast<std::int64_t>(report.cells.size()));
  for (std::size_t i = 0; i < report.cells.size(); ++i) {
    const ReportCell& cell = report.cells[i];
    const CellSummary& s = cell.summary;
    if (!cell.error.empty()) {
      // A failed cell: its settings and error, no statistics.
      const std::string where = " FROM cell WHERE cell_index = " + std::to_string(i);
      EXPECT_EQ(reader.Text("SELECT error" + where), cell.error);
      EXPECT_EQ(reader.Text("SELECT estimator" + where), s.estimator);
      EXPECT_EQ(
          reader.Int("SELECT count(*) FROM cell_summary WHERE cell_id = (SELECT id" + where + ")"),
          0);
      continue;
    }
    const std::string row =
        "SELECT c.scenario, c.estimator, c.estimator_type, s.trials, s.total_steps, s.misses, "
        "s.containment_rate, s.ci_low, s.max_distance, s.mean_trace, s.rmse, s.ns_p99, "
        "s.guarantee_held, s.guarantee, c.error, c.missing_probability, c.scenario_params "
        "FROM cell c JOIN cell_summary s ON s.cell_id = c.id WHERE c.cell_index = " +
        std::to_string(i);
    EXPECT_EQ(reader.Text(row, 0), s.scenario);
    EXPECT_EQ(reader.Text(row, 1), s.estimator);
    EXPECT_EQ(reader.Text(row, 2), cell.estimator_type);
    EXPECT_EQ(reader.Int(row, 3), s.trials);
    EXPECT_EQ(reader.Int(row, 4), s.steps);
    EXPECT_EQ(reader.Int(row, 5), s.misses);
    EXPECT_EQ(reader.Real(row, 6), s.containment_rate);
    EXPECT_EQ(reader.Real(row, 7), s.ci_low);
    EXPECT_EQ(reader.Real(row, 8), s.max_distance);  // infinity included
    if (std::isnan(s.mean_trace)) {
      EXPECT_EQ(reader.Type(row, 9), SQLITE_NULL);
    } else {
      EXPECT_EQ(reader.Real(row, 9), s.mean_trace);
    }
    if (std::isnan(s.rmse)) {
      EXPECT_EQ(reader.Type(row, 10), SQLITE_NULL);
    } else {
      EXPECT_EQ(reader.Real(row, 10), s.rmse);
    }
    EXPECT_EQ(reader.Real(row, 11), s.ns_p99);
    EXPECT_EQ(reader.Int(row, 12), s.guarantee_held ? 1 : 0);
    EXPECT_EQ(reader.Text(row, 13), std::string(ToString(s.guarantee)));
    EXPECT_EQ(reader.Text(row, 14), "NULL");
    EXPECT_EQ(reader.Real(row, 15), cell.missing_probability);
    EXPECT_EQ(reader.Text(row, 16), ReportParamsJson(cell.scenario_params).dump());
    EXPECT_EQ(reader.Type(row, 3), SQLITE_INTEGER);
    EXPECT_EQ(reader.Type(row, 6), SQLITE_FLOAT);
  }
  // The first miss of the cell that has one.
  EXPECT_EQ(reader.Text("SELECT first_miss_reason || ' ' || first_miss_trial || ' ' || "
                        "first_miss_t FROM cell_summary WHERE first_miss_reason IS NOT NULL"),
            "miss 4 17");
}

TEST(ResultsStoreTest, StoresAClosedLoopCell) {
  testing::TempDir dir("bb-store");
  const fs::path path = dir.path() / "results.sqlite";
  ClosedLoopReportCell cell;
  cell.summary.task = "hike";
  cell.summary.noise = "uniform";
  cell.summary.estimator = "kf";
  cell.summary.policy = "greedy+shield";
  cell.summary.episodes = 5;
  cell.summary.steps = 123;
  cell.summary.return_mean = -1.0 / 3.0;
  cell.summary.return_ci_high = 0.1 + 0.2;
  cell.summary.shield_interventions = 7;
  cell.summary.policy_ns = 812.5;
  cell.summary.containment.trials = 5;
  cell.summary.containment.containment_rate = 0.75;
  cell.task_type = "mountain-hike";
  cell.task_params = {{"horizon", "40", ParamType::kInt}};
  cell.estimator_type = "kf";
  cell.policy_type = "greedy";
  cell.shield = true;
  cell.shield_params = {{"margin", "0.5", ParamType::kDouble}};
  {
    ExperimentInfo info = SampleExperiment();
    info.kind = ExperimentKind::kClosedLoop;
    ResultsStore store(path);
    const std::int64_t id = store.BeginExperiment(info);
    store.AddClosedLoopCell(id, 0, cell, {});
    store.Close();
  }
  Reader reader(path);
  EXPECT_EQ(reader.Text("SELECT kind FROM experiment"), "closed_loop");
  const std::string row =
      "SELECT c.kind, c.scenario, c.policy, c.shield, c.shield_params, l.episodes, l.total_steps, "
      "l.return_mean, l.return_ci_high, l.shield_interventions, l.policy_ns, s.containment_rate, "
      "c.scenario_params, c.missing_probability FROM cell c "
      "JOIN closed_loop_summary l ON l.cell_id = c.id JOIN cell_summary s ON s.cell_id = c.id";
  EXPECT_EQ(reader.Text(row, 0), "closed_loop");
  EXPECT_EQ(reader.Text(row, 1), "hike");
  EXPECT_EQ(reader.Text(row, 2), "greedy+shield");
  EXPECT_EQ(reader.Int(row, 3), 1);
  EXPECT_EQ(reader.Text(row, 4), R"({"margin":0.5})");
  EXPECT_EQ(reader.Int(row, 5), 5);
  EXPECT_EQ(reader.Int(row, 6), 123);
  EXPECT_EQ(reader.Real(row, 7), -1.0 / 3.0);
  EXPECT_EQ(reader.Real(row, 8), 0.1 + 0.2);
  EXPECT_EQ(reader.Int(row, 9), 7);
  EXPECT_EQ(reader.Real(row, 10), 812.5);
  EXPECT_EQ(reader.Real(row, 11), 0.75);
  EXPECT_EQ(reader.Text(row, 12), R"({"horizon":40})");
  EXPECT_EQ(reader.Type(row, 13), SQLITE_NULL);

  // Without an estimator there is no containment; a failed cell has no statistics at all.
  {
    ResultsStore store(path);
    ClosedLoopReportCell none = cell;
    none.summary.has_estimator = false;
    none.estimator_type = "none";
    store.AddClosedLoopCell(1, 1, none, {});
    ClosedLoopReportCell failed = cell;
    failed.error = "episode 3: boom";
    store.AddClosedLoopCell(1, 2, failed, {});
    store.Close();
  }
  Reader after(path);
  EXPECT_EQ(after.Int("SELECT count(*) FROM closed_loop_summary"), 2);
  EXPECT_EQ(after.Int("SELECT count(*) FROM cell_summary"), 1);
  EXPECT_EQ(after.Int("SELECT l.has_estimator FROM closed_loop_summary l JOIN cell c ON c.id = "
                      "l.cell_id WHERE c.cell_index = 1"),
            0);
  EXPECT_EQ(after.Text("SELECT error FROM cell WHERE cell_index = 2"), "episode 3: boom");
}

}  // namespace
}  // namespace bb
