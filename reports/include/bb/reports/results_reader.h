// Reading a results database (results.sqlite, docs/file-formats.md "Results database") back into
// plain structs, for `beliefbench report`. The database is opened read-only and never changed.
// Schema version 1 has no state dimensions and no per-trial or per-step tables; version 2 adds
// them; version 3 adds the experiment's instruction_set. A NULL number reads as NaN, a NULL text
// as "".
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace bb {

// The schema versions the reader understands: 1, 2 with the state dimensions and the `trial` and
// `step` tables, and 3 with experiment.instruction_set (read with the other experiment columns).
inline constexpr int kOldestReadableSchemaVersion = 1;
inline constexpr int kNewestReadableSchemaVersion = 3;

// One column of the experiment row, as SQLite's text of it (a REAL in its shortest round-trip
// form); `null` for a NULL.
struct ExperimentColumn {
  std::string name;
  std::string value;
  bool null = false;
};

struct ExperimentRecord {
  std::vector<ExperimentColumn> columns;  // every column, in table order
  std::string kind;                       // open_loop, closed_loop or falsify
  std::string suite_name;
  std::string description;

  // The value of column `name`, "" when there is none or it is NULL.
  std::string Value(const std::string& name) const;
};

// cell_summary: containment along the cell's trials (episodes).
struct ContainmentRecord {
  std::string guarantee;  // "guaranteed", "confidence", "none"
  double level = 0;       // NaN when the estimator declares none
  std::int64_t trials = 0;
  std::int64_t total_steps = 0;
  std::int64_t misses = 0;
  double containment_rate = 0;
  double ci_low = 0;
  double ci_high = 0;
  double max_distance = 0;
  double mean_trace = 0;
  double max_trace = 0;
  double rmse = 0;
  std::int64_t inconsistent_steps = 0;
  std::int64_t degenerate_steps = 0;
  std::int64_t solver_failed_steps = 0;
  std::int64_t diverged_steps = 0;
  std::int64_t unresolved_steps = 0;
  double ns_median = 0;
  double ns_p99 = 0;
  bool guarantee_held = false;
};

// closed_loop_summary.
struct ClosedLoopRecord {
  bool has_estimator = false;
  std::int64_t episodes = 0;
  std::int64_t total_steps = 0;
  double return_mean = 0;
  double return_std = 0;
  double return_ci_low = 0;
  double return_ci_high = 0;
  double cost_mean = 0;
  std::int64_t violation_episodes = 0;
  std::int64_t violation_steps = 0;
  std::int64_t shield_interventions = 0;
  std::int64_t shield_infeasible_steps = 0;
  double environment_ns = 0;
  double estimator_ns = 0;
  double policy_ns = 0;
};

// One recorded step (schema 2, table `step`); a closed-loop step has a reward and a cost, an
// open-loop one NaN for both.
struct RecordedStep {
  std::int64_t trial = 0;
  std::int64_t t = 0;
  double trace = 0;
  double distance = 0;
  double error_norm = 0;
  double ns = 0;
  double reward = 0;
  double cost = 0;
  std::optional<bool> contained;
};

struct CellRecord {
  std::int64_t id = 0;
  std::int64_t index = 0;  // cell_index: the row in the run's table
  bool closed_loop = false;
  std::string scenario;  // the task's label for a closed-loop cell
  std::string scenario_type;
  std::string noise;
  std::string estimator;
  std::string estimator_type;
  std::string policy;  // "" for an open-loop cell
  std::string policy_type;
  std::string policy_params;  // JSON text, "" for an open-loop cell
  bool shield = false;
  std::string error;                      // "" when the cell ran
  std::optional<std::int64_t> state_dim;  // schema 2
  std::optional<std::int64_t> obs_dim;
  std::optional<ContainmentRecord> containment;
  std::optional<ClosedLoopRecord> closed_loop_summary;
  std::int64_t trial_rows = 0;      // rows of the `trial` table (schema 2)
  std::vector<RecordedStep> steps;  // ordered by trial, then t
};

struct ResultsDatabase {
  std::filesystem::path path;  // the file, as given (or the folder's results.sqlite)
  int schema_version = 0;
  ExperimentRecord experiment;
  std::vector<CellRecord> cells;  // by cell_index
  bool has_step_table = false;    // schema 2: whether steps could have been recorded at all
  // An experiment of kind `falsify` (`beliefbench falsify --results`): every column of its
  // `falsification` row, as text; empty for a run.
  std::vector<ExperimentColumn> falsification;
};

// Where the database of `input` is: `input` itself when it is a file, `input`/results.sqlite when
// it is a folder. InputError naming `input` for a folder without results.sqlite and for a path
// that does not exist.
std::filesystem::path ResultsDatabasePath(const std::filesystem::path& input);

// Reads the whole database. InputError naming the file when it cannot be opened, is not an SQLite
// database, holds a schema version outside [kOldestReadableSchemaVersion,
// kNewestReadableSchemaVersion], lacks a table of that version, or holds no experiment row.
ResultsDatabase ReadResultsDatabase(const std::filesystem::path& path);

}  // namespace bb
