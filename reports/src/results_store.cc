#include "bb/reports/results_store.h"

#include <fmt/format.h>
#include <sqlite3.h>

#include <cmath>
#include <fstream>
#include <optional>
#include <utility>

#include "bb/core/error.h"
#include "bb/core/instruction_set.h"
#include "bb/reports/json_report.h"
#include "sqlite_statement.h"

namespace bb {
namespace {

// Version 3 (version 3 added experiment.instruction_set). Numbers are REAL or INTEGER, booleans
// INTEGER 0/1, parameters JSON text; a NaN is stored as NULL (SQLite has no NaN). Open- and
// closed-loop cells share `cell` and `cell_summary` (a closed-loop cell's containment along the
// loop); `closed_loop_summary` holds what only a closed-loop cell has. `trial` has one row per
// trial (episode) of a cell that ran, `step` one per step of the trials the suite records
// (record_steps).
constexpr const char* kSchema = R"sql(
CREATE TABLE experiment (
  id INTEGER PRIMARY KEY,
  kind TEXT NOT NULL CHECK (kind IN ('open_loop', 'closed_loop', 'falsify')),
  suite_name TEXT NOT NULL,
  suite_file TEXT NOT NULL,
  suite_text TEXT NOT NULL,
  description TEXT NOT NULL,
  seed INTEGER NOT NULL,
  trials INTEGER NOT NULL,
  steps INTEGER NOT NULL,
  version TEXT NOT NULL,
  git_commit TEXT NOT NULL,
  build_type TEXT NOT NULL,
  compiler TEXT NOT NULL,
  instruction_set TEXT NOT NULL,
  host TEXT NOT NULL,
  os TEXT NOT NULL,
  cpu_model TEXT NOT NULL,
  cores INTEGER NOT NULL,
  threads INTEGER NOT NULL,
  started_at TEXT NOT NULL,
  ended_at TEXT,
  wall_seconds REAL,
  status TEXT NOT NULL CHECK (status IN ('running', 'finished', 'interrupted')),
  resumed_count INTEGER NOT NULL DEFAULT 0
);
CREATE TABLE cell (
  id INTEGER PRIMARY KEY,
  experiment_id INTEGER NOT NULL REFERENCES experiment (id),
  cell_index INTEGER NOT NULL,
  kind TEXT NOT NULL CHECK (kind IN ('open_loop', 'closed_loop')),
  scenario TEXT NOT NULL,
  scenario_type TEXT NOT NULL,
  scenario_params TEXT NOT NULL,
  noise TEXT NOT NULL,
  noise_params TEXT NOT NULL,
  missing_probability REAL,
  estimator TEXT NOT NULL,
  estimator_type TEXT NOT NULL,
  estimator_params TEXT NOT NULL,
  policy TEXT,
  policy_type TEXT,
  policy_params TEXT,
  shield INTEGER,
  shield_params TEXT,
  error TEXT,
  state_dim INTEGER,
  obs_dim INTEGER,
  UNIQUE (experiment_id, cell_index)
);
CREATE TABLE cell_summary (
  cell_id INTEGER PRIMARY KEY REFERENCES cell (id),
  guarantee TEXT NOT NULL,
  level REAL,
  trials INTEGER NOT NULL,
  total_steps INTEGER NOT NULL,
  misses INTEGER NOT NULL,
  containment_rate REAL,
  ci_low REAL,
  ci_high REAL,
  max_distance REAL,
  mean_trace REAL,
  max_trace REAL,
  rmse REAL,
  inconsistent_steps INTEGER NOT NULL,
  degenerate_steps INTEGER NOT NULL,
  solver_failed_steps INTEGER NOT NULL,
  diverged_steps INTEGER NOT NULL,
  unresolved_steps INTEGER NOT NULL,
  ns_median REAL,
  ns_p99 REAL,
  guarantee_held INTEGER NOT NULL,
  first_miss_trial INTEGER,
  first_miss_t INTEGER,
  first_miss_distance REAL,
  first_miss_reason TEXT
);
CREATE TABLE closed_loop_summary (
  cell_id INTEGER PRIMARY KEY REFERENCES cell (id),
  has_estimator INTEGER NOT NULL,
  episodes INTEGER NOT NULL,
  total_steps INTEGER NOT NULL,
  return_mean REAL,
  return_std REAL,
  return_ci_low REAL,
  return_ci_high REAL,
  cost_mean REAL,
  violation_episodes INTEGER NOT NULL,
  violation_steps INTEGER NOT NULL,
  shield_interventions INTEGER NOT NULL,
  shield_infeasible_steps INTEGER NOT NULL,
  environment_ns REAL,
  estimator_ns REAL,
  policy_ns REAL
);
CREATE TABLE trial (
  cell_id INTEGER NOT NULL REFERENCES cell (id),
  trial INTEGER NOT NULL,
  steps INTEGER NOT NULL,
  misses INTEGER,
  inconsistent_steps INTEGER,
  unresolved_steps INTEGER,
  diverged_steps INTEGER,
  max_distance REAL,
  mean_trace REAL,
  rmse REAL,
  ns_mean REAL,
  return REAL,
  cost REAL,
  violation_steps INTEGER,
  shield_interventions INTEGER,
  PRIMARY KEY (cell_id, trial)
);
CREATE TABLE step (
  cell_id INTEGER NOT NULL REFERENCES cell (id),
  trial INTEGER NOT NULL,
  t INTEGER NOT NULL,
  trace REAL,
  distance REAL,
  contained INTEGER,
  error_norm REAL,
  ns REAL,
  reward REAL,
  cost REAL,
  PRIMARY KEY (cell_id, trial, t)
);
CREATE TABLE falsification (
  experiment_id INTEGER PRIMARY KEY REFERENCES experiment (id),
  scenario TEXT NOT NULL,
  scenario_params TEXT NOT NULL,
  estimator TEXT NOT NULL,
  estimator_params TEXT NOT NULL,
  horizon INTEGER NOT NULL,
  budget INTEGER NOT NULL,
  seed INTEGER NOT NULL,
  starts INTEGER NOT NULL,
  dim INTEGER NOT NULL,
  evaluations INTEGER NOT NULL,
  nan_evaluations INTEGER NOT NULL,
  value REAL,
  step INTEGER,
  generator_value REAL,
  guarantee TEXT NOT NULL,
  level REAL,
  guarantee_broken INTEGER NOT NULL,
  seconds REAL,
  counterexample TEXT NOT NULL
);
)sql";

using reports_internal::Statement;
using reports_internal::Transaction;

std::string ParamsText(const std::vector<ReportParam>& params) {
  return ReportParamsJson(params).dump();
}

constexpr const char* kInsertCell = R"sql(
INSERT INTO cell (experiment_id, cell_index, kind, scenario, scenario_type, scenario_params, noise,
                  noise_params, missing_probability, estimator, estimator_type, estimator_params,
                  policy, policy_type, policy_params, shield, shield_params, error, state_dim,
                  obs_dim)
VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?) RETURNING id)sql";

// A dimension, NULL when unknown (0: the scenario or task could not be built).
void BindDimension(Statement& insert, int dim) {
  if (dim > 0) {
    insert.Int(dim);
  } else {
    insert.Null();
  }
}

constexpr const char* kInsertSummary = R"sql(
INSERT INTO cell_summary (cell_id, guarantee, level, trials, total_steps, misses, containment_rate,
                          ci_low, ci_high, max_distance, mean_trace, max_trace, rmse,
                          inconsistent_steps, degenerate_steps, solver_failed_steps,
                          diverged_steps, unresolved_steps, ns_median, ns_p99, guarantee_held,
                          first_miss_trial, first_miss_t, first_miss_distance, first_miss_reason)
VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?))sql";

void InsertSummary(sqlite3* db, const std::filesystem::path& path, std::int64_t cell_id,
                   const CellSummary& s) {
  Statement insert(db, path, kInsertSummary);
  insert.Int(cell_id)
      .Text(ToString(s.guarantee))
      .Real(s.level)
      .Int(s.trials)
      .Int(s.steps)
      .Int(s.misses)
      .Real(s.containment_rate)
      .Real(s.ci_low)
      .Real(s.ci_high)
      .Real(s.max_distance)
      .Real(s.mean_trace)
      .Real(s.max_trace)
      .Real(s.rmse)
      .Int(s.inconsistent_steps)
      .Int(s.degenerate_steps)
      .Int(s.solver_failed_steps)
      .Int(s.diverged_steps)
      .Int(s.unresolved_steps)
      .Real(s.ns_median)
      .Real(s.ns_p99)
      .Int(s.guarantee_held ? 1 : 0);
  if (s.first_miss) {
    insert.Int(s.first_miss->trial)
        .Int(s.first_miss->t)
        .Real(s.first_miss->distance)
        .Text(s.first_miss->reason);
  } else {
    insert.Null().Null().Null().Null();
  }
  insert.Step();
}

// The cell's trial rows and step rows, in the cell's transaction. `closed_loop`: the return,
// cost, violation and shield columns and the steps' reward and cost are filled (NULL otherwise).
void InsertRecords(sqlite3* db, const std::filesystem::path& path, std::int64_t cell_id,
                   const CellRecords& records, bool closed_loop) {
  Statement trial(db, path, R"sql(
INSERT INTO trial (cell_id, trial, steps, misses, inconsistent_steps, unresolved_steps,
                   diverged_steps, max_distance, mean_trace, rmse, ns_mean, return, cost,
                   violation_steps, shield_interventions)
VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?))sql");
  for (const TrialFigures& f : records.trials) {
    trial.Reset();
    trial.Int(cell_id).Int(f.trial).Int(f.steps);
    if (f.has_containment) {
      trial.Int(f.misses)
          .Int(f.inconsistent_steps)
          .Int(f.unresolved_steps)
          .Int(f.diverged_steps)
          .Real(f.max_distance)
          .Real(f.mean_trace)
          .Real(f.rmse)
          .Real(f.ns_mean);
    } else {
      trial.Null().Null().Null().Null().Null().Null().Null().Null();
    }
    if (closed_loop) {
      trial.Real(f.total_return).Real(f.cost).Int(f.violation_steps).Int(f.shield_interventions);
    } else {
      trial.Null().Null().Null().Null();
    }
    trial.Step();
  }
  Statement step(db, path, R"sql(
INSERT INTO step (cell_id, trial, t, trace, distance, contained, error_norm, ns, reward, cost)
VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?))sql");
  for (const StepFigures& r : records.steps) {
    step.Reset();
    step.Int(cell_id).Int(r.trial).Int(r.t).Real(r.trace).Real(r.distance);
    if (r.contained >= 0) {
      step.Int(r.contained);
    } else {
      step.Null();
    }
    step.Real(r.error_norm).Real(r.ns);
    if (closed_loop) {
      step.Real(r.reward).Real(r.cost);
    } else {
      step.Null().Null();
    }
    step.Step();
  }
}

}  // namespace

std::string_view ToString(ExperimentKind kind) {
  switch (kind) {
    case ExperimentKind::kOpenLoop:
      return "open_loop";
    case ExperimentKind::kClosedLoop:
      return "closed_loop";
    case ExperimentKind::kFalsify:
      return "falsify";
  }
  return "open_loop";
}

std::string_view ToString(ExperimentStatus status) {
  switch (status) {
    case ExperimentStatus::kRunning:
      return "running";
    case ExperimentStatus::kFinished:
      return "finished";
    case ExperimentStatus::kInterrupted:
      return "interrupted";
  }
  return "running";
}

ResultsStore::ResultsStore(const std::filesystem::path& path) : path_(path) {
  const auto fail = [&](const std::string& what) {
    throw InputError(path_.string(), fmt::format("results database: {}", what));
  };
  if (sqlite3_open_v2(path_.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    fail(message);
  }
  try {
    sqlite3_busy_timeout(db_, 5000);
    // The version is read before anything is written: a database of another version is left
    // exactly as it was (switching to WAL would already change its header).
    const std::int64_t version = Statement(db_, path_, "PRAGMA user_version").Step().value_or(0);
    const std::int64_t tables =
        Statement(db_, path_, "SELECT count(*) FROM sqlite_master").Step().value_or(0);
    if (version != kResultsSchemaVersion && (version != 0 || tables != 0)) {
      fail(fmt::format("schema version {}, but this beliefbench reads version {}", version,
                       kResultsSchemaVersion));
    }
    // WAL: a reader never sees a half-written transaction, and a committed one is in the WAL file
    // at once, so it survives a killed process. synchronous = NORMAL syncs only at checkpoints
    // (and at Close): a power loss may lose the last cells, but a commit costs no fsync (FULL made
    // 400 tiny cells take 1.3 s instead of 0.1 s).
    Exec("PRAGMA journal_mode = WAL");
    Exec("PRAGMA synchronous = NORMAL");
    Exec("PRAGMA foreign_keys = ON");
    if (version == 0) {
      Transaction transaction(db_, path_);
      Exec(kSchema);
      Exec(fmt::format("PRAGMA user_version = {}", kResultsSchemaVersion).c_str());
      transaction.Commit();
    }
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

ResultsStore::~ResultsStore() {
  if (db_) sqlite3_close(db_);
}

void ResultsStore::Exec(const char* sql) {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string what = message ? message : sqlite3_errmsg(db_);
    sqlite3_free(message);
    throw InputError(path_.string(), fmt::format("results database: {}", what));
  }
}

void ResultsStore::Close() {
  if (!db_) return;
  // The last connection to close checkpoints the WAL into the database and deletes the -wal and
  // -shm files; switching back to the rollback journal makes that explicit and leaves one file.
  Exec("PRAGMA journal_mode = DELETE");
  const int rc = sqlite3_close(db_);
  db_ = nullptr;
  if (rc != SQLITE_OK) throw InputError(path_.string(), "results database: cannot close it");
}

std::int64_t ResultsStore::BeginExperiment(const ExperimentInfo& info) {
  const RunInfo& run = info.run;
  Transaction transaction(db_, path_);
  Statement insert(db_, path_, R"sql(
INSERT INTO experiment (kind, suite_name, suite_file, suite_text, description, seed, trials, steps,
                        version, git_commit, build_type, compiler, instruction_set, host, os,
                        cpu_model, cores, threads, started_at, status)
VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?) RETURNING id)sql");
  // SQLite's INTEGER is signed: a seed above 2^63 - 1 is stored as its two's complement.
  const std::optional<std::int64_t> id = insert.Text(ToString(info.kind))
                                             .Text(run.suite_name)
                                             .Text(run.suite_file)
                                             .Text(info.suite_text)
                                             .Text(run.description)
                                             .Int(static_cast<std::int64_t>(run.seed))
                                             .Int(run.trials)
                                             .Int(run.steps)
                                             .Text(run.version)
                                             .Text(info.git_commit)
                                             .Text(BuildType())
                                             .Text(CompilerVersion())
                                             .Text(InstructionSet())
                                             .Text(run.host.hostname)
                                             .Text(run.host.os)
                                             .Text(CpuModel())
                                             .Int(run.host.cpus)
                                             .Int(run.threads)
                                             .Text(run.started_at)
                                             .Text(ToString(ExperimentStatus::kRunning))
                                             .Step();
  transaction.Commit();
  return id.value_or(0);
}

void ResultsStore::AddCell(std::int64_t experiment, int index, const ReportCell& cell,
                           const CellRecords& records) {
  const CellSummary& s = cell.summary;
  Transaction transaction(db_, path_);
  Statement insert_cell(db_, path_, kInsertCell);
  insert_cell.Int(experiment)
      .Int(index)
      .Text("open_loop")
      .Text(s.scenario)
      .Text(cell.scenario_type)
      .Text(ParamsText(cell.scenario_params))
      .Text(s.noise)
      .Text(ParamsText(cell.noise_params))
      .Real(cell.missing_probability)
      .Text(s.estimator)
      .Text(cell.estimator_type)
      .Text(ParamsText(cell.estimator_params))
      .Null()
      .Null()
      .Null()
      .Null()
      .Null()
      .OptionalText(cell.error);
  BindDimension(insert_cell, records.state_dim);
  BindDimension(insert_cell, records.obs_dim);
  const std::int64_t cell_id = insert_cell.Step().value_or(0);
  // A failed cell's statistics mean nothing (summary.csv leaves them empty): no summary row, no
  // trial or step rows.
  if (cell.error.empty()) {
    InsertSummary(db_, path_, cell_id, s);
    InsertRecords(db_, path_, cell_id, records, /*closed_loop=*/false);
  }
  transaction.Commit();
}

void ResultsStore::AddClosedLoopCell(std::int64_t experiment, int index,
                                     const ClosedLoopReportCell& cell, const CellRecords& records) {
  const ClosedLoopCellSummary& s = cell.summary;
  Transaction transaction(db_, path_);
  Statement insert_cell(db_, path_, kInsertCell);
  insert_cell.Int(experiment)
      .Int(index)
      .Text("closed_loop")
      .Text(s.task)
      .Text(cell.task_type)
      .Text(ParamsText(cell.task_params))
      .Text(s.noise)
      .Text(ParamsText(cell.noise_params))
      .Null()
      .Text(s.estimator)
      .Text(cell.estimator_type)
      .Text(ParamsText(cell.estimator_params))
      .Text(s.policy)
      .Text(cell.policy_type)
      .Text(ParamsText(cell.policy_params))
      .Int(cell.shield ? 1 : 0);
  if (cell.shield) {
    insert_cell.Text(ParamsText(cell.shield_params));
  } else {
    insert_cell.Null();
  }
  insert_cell.OptionalText(cell.error);
  BindDimension(insert_cell, records.state_dim);
  BindDimension(insert_cell, records.obs_dim);
  const std::int64_t cell_id = insert_cell.Step().value_or(0);
  // No summary rows for a failed cell; no containment without an estimator (`none`).
  if (!cell.error.empty()) {
    transaction.Commit();
    return;
  }
  if (s.has_estimator) InsertSummary(db_, path_, cell_id, s.containment);
  Statement(db_, path_, R"sql(
INSERT INTO closed_loop_summary (cell_id, has_estimator, episodes, total_steps, return_mean,
                                 return_std, return_ci_low, return_ci_high, cost_mean,
                                 violation_episodes, violation_steps, shield_interventions,
                                 shield_infeasible_steps, environment_ns, estimator_ns, policy_ns)
VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?))sql")
      .Int(cell_id)
      .Int(s.has_estimator ? 1 : 0)
      .Int(s.episodes)
      .Int(s.steps)
      .Real(s.return_mean)
      .Real(s.return_std)
      .Real(s.return_ci_low)
      .Real(s.return_ci_high)
      .Real(s.cost_mean)
      .Int(s.violation_episodes)
      .Int(s.violation_steps)
      .Int(s.shield_interventions)
      .Int(s.shield_infeasible_steps)
      .Real(s.environment_ns)
      .Real(s.estimator_ns)
      .Real(s.policy_ns)
      .Step();
  InsertRecords(db_, path_, cell_id, records, /*closed_loop=*/true);
  transaction.Commit();
}

void ResultsStore::EndExperiment(std::int64_t experiment, ExperimentStatus status,
                                 std::string_view ended_at, double wall_seconds) {
  Transaction transaction(db_, path_);
  Statement(db_, path_,
            "UPDATE experiment SET status = ?, ended_at = ?, "
            "wall_seconds = COALESCE(wall_seconds, 0) + ? "
            "WHERE id = ?")
      .Text(ToString(status))
      .Text(ended_at)
      .Real(wall_seconds)
      .Int(experiment)
      .Step();
  transaction.Commit();
}

void ResultsStore::AddFalsification(std::int64_t experiment, const FalsificationRow& row) {
  const auto params = [](const std::map<std::string, std::string>& values) {
    nlohmann::ordered_json out = nlohmann::ordered_json::object();
    for (const auto& [name, value] : values) out[name] = value;
    return out.dump();
  };
  Transaction transaction(db_, path_);
  Statement insert(db_, path_, R"sql(
INSERT INTO falsification (experiment_id, scenario, scenario_params, estimator, estimator_params,
                           horizon, budget, seed, starts, dim, evaluations, nan_evaluations, value,
                           step, generator_value, guarantee, level, guarantee_broken, seconds,
                           counterexample)
VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?))sql");
  insert.Int(experiment)
      .Text(row.scenario)
      .Text(params(row.scenario_params))
      .Text(row.estimator)
      .Text(params(row.estimator_params))
      .Int(row.horizon)
      .Int(row.budget)
      .Int(static_cast<std::int64_t>(row.seed))
      .Int(row.starts)
      .Int(row.dim)
      .Int(row.evaluations)
      .Int(row.nan_evaluations)
      .Real(row.value);
  if (row.step >= 0) {
    insert.Int(row.step);
  } else {
    insert.Null();
  }
  insert.Real(row.generator_value)
      .Text(ToString(row.guarantee))
      .Real(row.level)
      .Int(row.guarantee_broken ? 1 : 0)
      .Real(row.seconds)
      .Text(row.counterexample)
      .Step();
  transaction.Commit();
}

void ResultsStore::ResumeExperiment(std::int64_t experiment) {
  Transaction transaction(db_, path_);
  Statement(db_, path_,
            "UPDATE experiment SET status = ?, ended_at = NULL, "
            "resumed_count = resumed_count + 1 WHERE id = ?")
      .Text(ToString(ExperimentStatus::kRunning))
      .Int(experiment)
      .Step();
  transaction.Commit();
}

void ResultsStore::DeleteCells(std::int64_t experiment, const std::vector<int>& indices) {
  if (indices.empty()) return;
  Transaction transaction(db_, path_);
  Statement find(db_, path_, "SELECT id FROM cell WHERE experiment_id = ? AND cell_index = ?");
  for (const int index : indices) {
    find.Reset();
    const std::optional<std::int64_t> id = find.Int(experiment).Int(index).Step();
    if (!id) continue;
    for (const char* sql :
         {"DELETE FROM step WHERE cell_id = ?", "DELETE FROM trial WHERE cell_id = ?",
          "DELETE FROM closed_loop_summary WHERE cell_id = ?",
          "DELETE FROM cell_summary WHERE cell_id = ?", "DELETE FROM cell WHERE id = ?"}) {
      Statement(db_, path_, sql).Int(*id).Step();
    }
  }
  transaction.Commit();
}

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) != 0) continue;
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    const std::size_t start = line.find_first_not_of(" \t", colon + 1);
    if (start != std::string::npos) return line.substr(start);
  }
  return "unknown";
}

std::string_view BuildType() { return BB_BUILD_TYPE; }

std::string_view CompilerVersion() {
  // GCC's __VERSION__ is the bare number ("12.2.0"); Clang's names itself.
#if defined(__clang__) || !defined(__GNUC__)
  return __VERSION__;
#else
  return "GCC " __VERSION__;
#endif
}

}  // namespace bb
