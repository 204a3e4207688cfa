#include "bb/reports/results_reader.h"

#include <fmt/format.h>
#include <sqlite3.h>

#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <system_error>
#include <utility>

#include "bb/core/error.h"
#include "bb/reports/results_store.h"

namespace bb {

// A database this beliefbench writes must be one it can report on.
static_assert(kResultsSchemaVersion >= kOldestReadableSchemaVersion &&
              kResultsSchemaVersion <= kNewestReadableSchemaVersion);

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A read-only connection; every failure is an InputError naming the file.
class ReadOnlyDatabase {
 public:
  explicit ReadOnlyDatabase(const std::filesystem::path& path) : path_(path) {
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
      const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      db_ = nullptr;
      Fail(message);
    }
    sqlite3_busy_timeout(db_, 5000);
  }
  ReadOnlyDatabase(const ReadOnlyDatabase&) = delete;
  ReadOnlyDatabase& operator=(const ReadOnlyDatabase&) = delete;
  ~ReadOnlyDatabase() { sqlite3_close(db_); }

  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError(path_.string(), fmt::format("results database: {}", what));
  }
  sqlite3* get() const { return db_; }

 private:
  std::filesystem::path path_;
  sqlite3* db_ = nullptr;
};

// One query, its rows read by column name.
class Query {
 public:
  Query(const ReadOnlyDatabase& db, const std::string& sql) : db_(db) {
    if (sqlite3_prepare_v2(db.get(), sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) {
      db.Fail(sqlite3_errmsg(db.get()));
    }
    for (int c = 0; c < sqlite3_column_count(stmt_); ++c) {
      columns_[sqlite3_column_name(stmt_, c)] = c;
    }
  }
  Query(const Query&) = delete;
  Query& operator=(const Query&) = delete;
  ~Query() { sqlite3_finalize(stmt_); }

  bool Next() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc != SQLITE_DONE) db_.Fail(sqlite3_errmsg(db_.get()));
    return false;
  }

  int ColumnCount() const { return sqlite3_column_count(stmt_); }
  std::string ColumnName(int c) const { return sqlite3_column_name(stmt_, c); }
  bool IsNull(int c) const { return sqlite3_column_type(stmt_, c) == SQLITE_NULL; }
  std::string TextAt(int c) const {
    if (sqlite3_column_type(stmt_, c) == SQLITE_FLOAT) {
      return fmt::format("{}", sqlite3_column_double(stmt_, c));
    }
    const unsigned char* text = sqlite3_column_text(stmt_, c);
    return text ? reinterpret_cast<const char*>(text) : "";
  }

  bool Has(const std::string& name) const { return columns_.count(name) > 0; }
  std::string Text(const std::string& name) const { return TextAt(Index(name)); }
  double Real(const std::string& name) const {
    const int c = Index(name);
    return IsNull(c) ? kNaN : sqlite3_column_double(stmt_, c);
  }
  std::int64_t Int(const std::string& name) const {
    return sqlite3_column_int64(stmt_, Index(name));
  }
  std::optional<std::int64_t> OptionalInt(const std::string& name) const {
    const int c = Index(name);
    if (IsNull(c)) return std::nullopt;
    return sqlite3_column_int64(stmt_, c);
  }

 private:
  int Index(const std::string& name) const {
    const auto at = columns_.find(name);
    if (at == columns_.end()) db_.Fail(fmt::format("no column '{}'", name));
    return at->second;
  }

  const ReadOnlyDatabase& db_;
  sqlite3_stmt* stmt_ = nullptr;
  std::map<std::string, int> columns_;
};

std::int64_t SingleInt(const ReadOnlyDatabase& db, const std::string& sql) {
  Query query(db, sql);
  if (!query.Next()) return 0;
  return query.IsNull(0) ? 0 : std::stoll(query.TextAt(0));
}

std::set<std::string> TableNames(const ReadOnlyDatabase& db) {
  std::set<std::string> names;
  Query query(db, "SELECT name FROM sqlite_master WHERE type = 'table'");
  while (query.Next()) names.insert(query.TextAt(0));
  return names;
}

ExperimentRecord ReadExperiment(const ReadOnlyDatabase& db) {
  Query query(db, "SELECT * FROM experiment ORDER BY id LIMIT 1");
  if (!query.Next()) db.Fail("holds no experiment (the run wrote nothing)");
  ExperimentRecord experiment;
  for (int c = 0; c < query.ColumnCount(); ++c) {
    experiment.columns.push_back({query.ColumnName(c), query.TextAt(c), query.IsNull(c)});
  }
  experiment.kind = query.Text("kind");
  experiment.suite_name = query.Text("suite_name");
  experiment.description = query.Text("description");
  return experiment;
}

ContainmentRecord ReadContainment(const Query& q) {
  ContainmentRecord s;
  s.guarantee = q.Text("guarantee");
  s.level = q.Real("level");
  s.trials = q.Int("trials");
  s.total_steps = q.Int("total_steps");
  s.misses = q.Int("misses");
  s.containment_rate = q.Real("containment_rate");
  s.ci_low = q.Real("ci_low");
  s.ci_high = q.Real("ci_high");
  s.max_distance = q.Real("max_distance");
  s.mean_trace = q.Real("mean_trace");
  s.max_trace = q.Real("max_trace");
  s.rmse = q.Real("rmse");
  s.inconsistent_steps = q.Int("inconsistent_steps");
  s.degenerate_steps = q.Int("degenerate_steps");
  s.solver_failed_steps = q.Int("solver_failed_steps");
  s.diverged_steps = q.Int("diverged_steps");
  s.unresolved_steps = q.Int("unresolved_steps");
  s.ns_median = q.Real("ns_median");
  s.ns_p99 = q.Real("ns_p99");
  s.guarantee_held = q.Int("guarantee_held") != 0;
  return s;
}

ClosedLoopRecord ReadClosedLoop(const Query& q) {
  ClosedLoopRecord s;
  s.has_estimator = q.Int("has_estimator") != 0;
  s.episodes = q.Int("episodes");
  s.total_steps = q.Int("total_steps");
  s.return_mean = q.Real("return_mean");
  s.return_std = q.Real("return_std");
  s.return_ci_low = q.Real("return_ci_low");
  s.return_ci_high = q.Real("return_ci_high");
  s.cost_mean = q.Real("cost_mean");
  s.violation_episodes = q.Int("violation_episodes");
  s.violation_steps = q.Int("violation_steps");
  s.shield_interventions = q.Int("shield_interventions");
  s.shield_infeasible_steps = q.Int("shield_infeasible_steps");
  s.environment_ns = q.Real("environment_ns");
  s.estimator_ns = q.Real("estimator_ns");
  s.policy_ns = q.Real("policy_ns");
  return s;
}

std::vector<CellRecord> ReadCells(const ReadOnlyDatabase& db) {
  std::vector<CellRecord> cells;
  Query query(db, "SELECT * FROM cell ORDER BY experiment_id, cell_index");
  while (query.Next()) {
    CellRecord cell;
    cell.id = query.Int("id");
    cell.index = query.Int("cell_index");
    cell.closed_loop = query.Text("kind") == "closed_loop";
    cell.scenario = query.Text("scenario");
    cell.scenario_type = query.Text("scenario_type");
    cell.noise = query.Text("noise");
    cell.estimator = query.Text("estimator");
    cell.estimator_type = query.Text("estimator_type");
    cell.policy = query.Text("policy");
    cell.policy_type = query.Text("policy_type");
    cell.policy_params = query.Text("policy_params");
    cell.shield = query.OptionalInt("shield").value_or(0) != 0;
    cell.error = query.Text("error");
    if (query.Has("state_dim")) cell.state_dim = query.OptionalInt("state_dim");
    if (query.Has("obs_dim")) cell.obs_dim = query.OptionalInt("obs_dim");
    cells.push_back(std::move(cell));
  }
  return cells;
}

}  // namespace

std::string ExperimentRecord::Value(const std::string& name) const {
  for (const ExperimentColumn& column : columns) {
    if (column.name == name) return column.null ? "" : column.value;
  }
  return "";
}

std::filesystem::path ResultsDatabasePath(const std::filesystem::path& input) {
  std::error_code ec;
  const auto status = std::filesystem::status(input, ec);
  if (!std::filesystem::exists(status)) {
    throw InputError(input.string(), "no such file or folder");
  }
  if (std::filesystem::is_directory(status)) {
    std::filesystem::path database = input / "results.sqlite";
    if (!std::filesystem::is_regular_file(database, ec)) {
      throw InputError(input.string(),
                       "holds no results.sqlite (not a `beliefbench run --out` folder)");
    }
    return database;
  }
  return input;
}

ResultsDatabase ReadResultsDatabase(const std::filesystem::path& path) {
  const ReadOnlyDatabase db(path);
  ResultsDatabase results;
  results.path = path;
  // The first read is where a file that is not a database fails ("file is not a database").
  const std::int64_t version = SingleInt(db, "PRAGMA user_version");
  const std::set<std::string> tables = TableNames(db);
  if (version == 0 && tables.empty()) db.Fail("is empty (no results tables)");
  if (version < kOldestReadableSchemaVersion || version > kNewestReadableSchemaVersion) {
    db.Fail(fmt::format("schema version {}, but this beliefbench reads versions {} to {}", version,
                        kOldestReadableSchemaVersion, kResultsSchemaVersion));
  }
  results.schema_version = static_cast<int>(version);
  std::vector<std::string> needed = {"experiment", "cell", "cell_summary", "closed_loop_summary"};
  if (version >= 2) {
    needed.emplace_back("trial");
    needed.emplace_back("step");
  }
  for (const std::string& table : needed) {
    if (tables.count(table) == 0) {
      db.Fail(fmt::format("schema version {} without its table '{}'", version, table));
    }
  }
  results.has_step_table = version >= 2;

  results.experiment = ReadExperiment(db);
  if (tables.count("falsification") != 0) {
    Query query(
        db, "SELECT * FROM falsification WHERE experiment_id = " + results.experiment.Value("id"));
    if (query.Next()) {
      for (int c = 0; c < query.ColumnCount(); ++c) {
        results.falsification.push_back({query.ColumnName(c), query.TextAt(c), query.IsNull(c)});
      }
    }
  }
  results.cells = ReadCells(db);
  std::map<std::int64_t, CellRecord*> by_id;
  for (CellRecord& cell : results.cells) by_id[cell.id] = &cell;

  {
    Query query(db, "SELECT * FROM cell_summary");
    while (query.Next()) {
      const auto at = by_id.find(query.Int("cell_id"));
      if (at != by_id.end()) at->second->containment = ReadContainment(query);
    }
  }
  {
    Query query(db, "SELECT * FROM closed_loop_summary");
    while (query.Next()) {
      const auto at = by_id.find(query.Int("cell_id"));
      if (at != by_id.end()) at->second->closed_loop_summary = ReadClosedLoop(query);
    }
  }
  if (version >= 2) {
    {
      Query query(db, "SELECT cell_id, count(*) AS n FROM trial GROUP BY cell_id");
      while (query.Next()) {
        const auto at = by_id.find(query.Int("cell_id"));
        if (at != by_id.end()) at->second->trial_rows = query.Int("n");
      }
    }
    Query query(db, "SELECT * FROM step ORDER BY cell_id, trial, t");
    while (query.Next()) {
      const auto at = by_id.find(query.Int("cell_id"));
      if (at == by_id.end()) continue;
      RecordedStep step;
      step.trial = query.Int("trial");
      step.t = query.Int("t");
      step.trace = query.Real("trace");
      step.distance = query.Real("distance");
      step.error_norm = query.Real("error_norm");
      step.ns = query.Real("ns");
      step.reward = query.Real("reward");
      step.cost = query.Real("cost");
      if (const auto contained = query.OptionalInt("contained")) step.contained = *contained != 0;
      at->second->steps.push_back(step);
    }
  }
  return results;
}

}  // namespace bb
