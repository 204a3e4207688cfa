#include "bb/reports/results_store_reader.h"

#include <fmt/format.h>
#include <sqlite3.h>

#include <map>

#include "bb/core/error.h"
#include "bb/reports/results_store.h"
#include "sqlite_statement.h"

namespace bb {
namespace {

using reports_internal::Statement;

Guarantee ParseGuarantee(const std::string& text, const std::filesystem::path& path) {
  for (const Guarantee g : {Guarantee::kGuaranteed, Guarantee::kConfidence}) {
    if (ToString(g) == text) return g;
  }
  throw InputError(path.string(), fmt::format("results database: unknown guarantee '{}'", text));
}

// The cell_summary columns after cell_id, in kSchema's order, from column `first` on.
CellSummary ReadSummary(const Statement& row, int first, const std::filesystem::path& path) {
  int c = first;
  CellSummary s;
  s.guarantee = ParseGuarantee(row.ColumnText(c++), path);
  s.level = row.ColumnReal(c++);
  s.trials = row.ColumnInt(c++);
  s.steps = row.ColumnInt(c++);
  s.misses = row.ColumnInt(c++);
  s.containment_rate = row.ColumnReal(c++);
  s.ci_low = row.ColumnReal(c++);
  s.ci_high = row.ColumnReal(c++);
  s.max_distance = row.ColumnReal(c++);
  s.mean_trace = row.ColumnReal(c++);
  s.max_trace = row.ColumnReal(c++);
  s.rmse = row.ColumnReal(c++);
  s.inconsistent_steps = row.ColumnInt(c++);
  s.degenerate_steps = row.ColumnInt(c++);
  s.solver_failed_steps = row.ColumnInt(c++);
  s.diverged_steps = row.ColumnInt(c++);
  s.unresolved_steps = row.ColumnInt(c++);
  s.ns_median = row.ColumnReal(c++);
  s.ns_p99 = row.ColumnReal(c++);
  s.guarantee_held = row.ColumnInt(c++) != 0;
  if (!row.IsNull(c)) {
    MissLocation miss;
    miss.trial = row.ColumnInt(c);
    miss.t = static_cast<int>(row.ColumnInt(c + 1));
    miss.distance = row.ColumnReal(c + 2);
    miss.reason = row.ColumnText(c + 3);
    s.first_miss = miss;
  }
  return s;
}

ClosedLoopCellSummary ReadClosedLoop(const Statement& row, int first) {
  int c = first;
  ClosedLoopCellSummary s;
  s.has_estimator = row.ColumnInt(c++) != 0;
  s.episodes = row.ColumnInt(c++);
  s.steps = row.ColumnInt(c++);
  s.return_mean = row.ColumnReal(c++);
  s.return_std = row.ColumnReal(c++);
  s.return_ci_low = row.ColumnReal(c++);
  s.return_ci_high = row.ColumnReal(c++);
  s.cost_mean = row.ColumnReal(c++);
  s.violation_episodes = row.ColumnInt(c++);
  s.violation_steps = row.ColumnInt(c++);
  s.shield_interventions = row.ColumnInt(c++);
  s.shield_infeasible_steps = row.ColumnInt(c++);
  s.environment_ns = row.ColumnReal(c++);
  s.estimator_ns = row.ColumnReal(c++);
  s.policy_ns = row.ColumnReal(c++);
  return s;
}

// The read-only connection, closed however the reading ends.
struct Connection {
  sqlite3* db = nullptr;
  ~Connection() { sqlite3_close(db); }
};

}  // namespace

StoredRun ReadStoredRun(const std::filesystem::path& path) {
  const auto fail = [&](const std::string& what) {
    throw InputError(path.string(), fmt::format("results database: {}", what));
  };
  Connection connection;
  if (sqlite3_open_v2(path.c_str(), &connection.db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    fail(connection.db ? sqlite3_errmsg(connection.db) : "out of memory");
  }
  sqlite3* db = connection.db;
  sqlite3_busy_timeout(db, 5000);
  const std::int64_t version = Statement(db, path, "PRAGMA user_version").Step().value_or(0);
  // Version 0 is an empty file: a run stopped before its database had a schema.
  if (version == 0) fail("holds no results (its run stopped before it stored any)");
  if (version != kResultsSchemaVersion) {
    fail(fmt::format("schema version {}, but this beliefbench reads version {}", version,
                     kResultsSchemaVersion));
  }
  // The integrity check reads every page: a file damaged after its header is refused here rather
  // than half-read below.
  Statement check(db, path, "PRAGMA quick_check");
  if (!check.Next() || check.ColumnText(0) != "ok") fail("the file is damaged");

  StoredRun run;
  Statement experiment(db, path, R"sql(
SELECT id, kind, suite_text, version, git_commit, instruction_set, status, resumed_count
FROM experiment ORDER BY id DESC LIMIT 1)sql");
  if (!experiment.Next()) fail("holds no experiment");
  StoredExperiment& e = run.experiment;
  e.id = experiment.ColumnInt(0);
  e.kind = experiment.ColumnText(1);
  e.suite_text = experiment.ColumnText(2);
  e.version = experiment.ColumnText(3);
  e.git_commit = experiment.ColumnText(4);
  e.instruction_set = experiment.ColumnText(5);
  e.status = experiment.ColumnText(6);
  e.resumed_count = experiment.ColumnInt(7);

  Statement cells(db, path, R"sql(
SELECT c.cell_index, c.error, c.scenario, c.noise, c.estimator, c.policy,
       s.cell_id IS NOT NULL, s.guarantee, s.level, s.trials, s.total_steps, s.misses,
       s.containment_rate, s.ci_low, s.ci_high, s.max_distance, s.mean_trace, s.max_trace, s.rmse,
       s.inconsistent_steps, s.degenerate_steps, s.solver_failed_steps, s.diverged_steps,
       s.unresolved_steps, s.ns_median, s.ns_p99, s.guarantee_held, s.first_miss_trial,
       s.first_miss_t, s.first_miss_distance, s.first_miss_reason,
       l.cell_id IS NOT NULL, l.has_estimator, l.episodes, l.total_steps, l.return_mean,
       l.return_std, l.return_ci_low, l.return_ci_high, l.cost_mean, l.violation_episodes,
       l.violation_steps, l.shield_interventions, l.shield_infeasible_steps, l.environment_ns,
       l.estimator_ns, l.policy_ns
FROM cell c LEFT JOIN cell_summary s ON s.cell_id = c.id
     LEFT JOIN closed_loop_summary l ON l.cell_id = c.id
WHERE c.experiment_id = ? ORDER BY c.cell_index)sql");
  cells.Int(e.id);
  while (cells.Next()) {
    StoredCell cell;
    cell.index = static_cast<int>(cells.ColumnInt(0));
    cell.error = cells.ColumnText(1);
    const std::string scenario = cells.ColumnText(2);
    const std::string noise = cells.ColumnText(3);
    const std::string estimator = cells.ColumnText(4);
    if (cells.ColumnInt(6) != 0) {
      cell.summary = ReadSummary(cells, 7, path);
      cell.summary->scenario = scenario;
      cell.summary->noise = noise;
      cell.summary->estimator = estimator;
    }
    if (cells.ColumnInt(31) != 0) {
      cell.closed_loop = ReadClosedLoop(cells, 32);
      cell.closed_loop->task = scenario;
      cell.closed_loop->noise = noise;
      cell.closed_loop->estimator = estimator;
      cell.closed_loop->policy = cells.ColumnText(5);
      if (cell.summary) cell.closed_loop->containment = *cell.summary;
    }
    run.cells.push_back(std::move(cell));
  }
  return run;
}

}  // namespace bb
