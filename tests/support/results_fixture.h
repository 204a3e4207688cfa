// A results database built in a test through the SQLite C API, in the documented layout
// (docs/file-formats.md "Results database"), so that a reader's tests do not depend on the writer:
// schema version 1, 2 with the state dimensions and the trial and step tables, or 3 with the
// experiment's instruction set.
#pragma once

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <string>

namespace bb::testing {

// The tables of version 1, as docs/file-formats.md lists them.
inline constexpr const char* kResultsSchemaV1 = R"sql(
CREATE TABLE experiment (id INTEGER PRIMARY KEY, kind TEXT, suite_name TEXT, suite_file TEXT,
  suite_text TEXT, description TEXT, seed INTEGER, trials INTEGER, steps INTEGER, version TEXT,
  git_commit TEXT, build_type TEXT, compiler TEXT, host TEXT, os TEXT, cpu_model TEXT,
  cores INTEGER, threads INTEGER, started_at TEXT, ended_at TEXT, wall_seconds REAL, status TEXT);
CREATE TABLE cell (id INTEGER PRIMARY KEY, experiment_id INTEGER, cell_index INTEGER, kind TEXT,
  scenario TEXT, scenario_type TEXT, scenario_params TEXT, noise TEXT, noise_params TEXT,
  missing_probability REAL, estimator TEXT, estimator_type TEXT, estimator_params TEXT,
  policy TEXT, policy_type TEXT, policy_params TEXT, shield INTEGER, shield_params TEXT,
  error TEXT);
CREATE TABLE cell_summary (cell_id INTEGER PRIMARY KEY, guarantee TEXT, level REAL,
  trials INTEGER, total_steps INTEGER, misses INTEGER, containment_rate REAL, ci_low REAL,
  ci_high REAL, max_distance REAL, mean_trace REAL, max_trace REAL, rmse REAL,
  inconsistent_steps INTEGER, degenerate_steps INTEGER, solver_failed_steps INTEGER,
  diverged_steps INTEGER, unresolved_steps INTEGER, ns_median REAL, ns_p99 REAL,
  guarantee_held INTEGER, first_miss_trial INTEGER, first_miss_t INTEGER,
  first_miss_distance REAL, first_miss_reason TEXT);
CREATE TABLE closed_loop_summary (cell_id INTEGER PRIMARY KEY, has_estimator INTEGER,
  episodes INTEGER, total_steps INTEGER, return_mean REAL, return_std REAL, return_ci_low REAL,
  return_ci_high REAL, cost_mean REAL, violation_episodes INTEGER, violation_steps INTEGER,
  shield_interventions INTEGER, shield_infeasible_steps INTEGER, environment_ns REAL,
  estimator_ns REAL, policy_ns REAL);
)sql";

// What version 2 adds.
inline constexpr const char* kResultsSchemaV2Additions = R"sql(
ALTER TABLE cell ADD COLUMN state_dim INTEGER;
ALTER TABLE cell ADD COLUMN obs_dim INTEGER;
CREATE TABLE trial (cell_id INTEGER, trial INTEGER, steps INTEGER, misses INTEGER,
  inconsistent_steps INTEGER, unresolved_steps INTEGER, diverged_steps INTEGER,
  max_distance REAL, mean_trace REAL, rmse REAL, ns_mean REAL, return REAL, cost REAL,
  violation_steps INTEGER, shield_interventions INTEGER);
CREATE TABLE step (cell_id INTEGER, trial INTEGER, t INTEGER, trace REAL, distance REAL,
  contained INTEGER, error_norm REAL, ns REAL, reward REAL, cost REAL);
)sql";

// What version 3 adds (at the end of the row here; the reader goes by column names).
inline constexpr const char* kResultsSchemaV3Additions = R"sql(
ALTER TABLE experiment ADD COLUMN instruction_set TEXT;
)sql";

// The instruction set the version 3 fixture records.
inline constexpr const char* kFixtureInstructionSet = "x86-64-v3 (x86-64-v3: avx2 fma)";

inline void ExecSql(sqlite3* db, const std::string& sql) {
  char* message = nullptr;
  ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message), SQLITE_OK)
      << (message ? message : "") << "\n"
      << sql;
}

// Writes a database at `path` (which must not exist): one open-loop experiment "fixture" with
// cells 0 (scalar, uniform, sm-ellipsoid: held), 1 (scalar, uniform, kf: not held, NULL rmse),
// 2 (a failed cell) and one closed-loop cell 3 (hike, uniform, kf, greedy). With `version` 2 the
// cells have state dimensions (1, 1, -, 2) and cells 0 and 1 recorded two trials of three steps
// (trace of cell 0 at trial k, step t: 1 + t + k; cell 1 has a NULL trace at trial 1, t = 2).
// With `version` 3 the experiment also records kFixtureInstructionSet.
inline void WriteFixtureDatabase(const std::filesystem::path& path, int version) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ExecSql(db, kResultsSchemaV1);
  if (version >= 2) ExecSql(db, kResultsSchemaV2Additions);
  ExecSql(db, "PRAGMA user_version = " + std::to_string(version));
  ExecSql(db, R"sql(
INSERT INTO experiment VALUES (1, 'open_loop', 'fixture', 'suites/fixture.yaml', 'name: fixture',
  'a </script> test', 7, 2, 3, '0.1.0', 'abc123', 'Release', 'GCC 12', 'host1', 'Linux',
  'CPU X', 2, 1, '2026-01-01T00:00:00Z', '2026-01-01T00:00:01Z', 1.5, 'finished');
INSERT INTO cell (id, experiment_id, cell_index, kind, scenario, scenario_type, scenario_params,
  noise, noise_params, missing_probability, estimator, estimator_type, estimator_params, error)
VALUES (10, 1, 0, 'open_loop', 'scalar', 'scalar', '{}', 'uniform', '{}', 0, 'sm-ellipsoid',
        'sm-ellipsoid', '{}', NULL),
       (11, 1, 1, 'open_loop', 'scalar', 'scalar', '{}', 'uniform', '{}', 0, 'kf', 'kf', '{}',
        NULL),
       (12, 1, 2, 'open_loop', 'scalar', 'scalar', '{}', 'boundary', '{}', 0, 'pf', 'pf', '{}',
        'pf: exploded');
INSERT INTO cell (id, experiment_id, cell_index, kind, scenario, scenario_type, scenario_params,
  noise, noise_params, estimator, estimator_type, estimator_params, policy, policy_type,
  policy_params, shield)
VALUES (13, 1, 3, 'closed_loop', 'hike', 'mountain-hike', '{}', 'uniform', '{}', 'kf', 'kf',
        '{}', 'greedy', 'greedy', '{}', 0);
INSERT INTO cell_summary VALUES
  (10, 'guaranteed', NULL, 2, 6, 0, 1.0, 0.54, 1.0, 0.9, 2.5, 4.0, 0.3, 0, 0, 0, 0, 0, 800, 900,
   1, NULL, NULL, NULL, NULL),
  (11, 'confidence', 0.99, 2, 6, 2, 0.6666, 0.2, 0.95, 3.1, 0.5, 0.7, NULL, 0, 0, 0, 0, 0, 400,
   500, 0, 1, 2, 3.1, 'miss'),
  (13, 'confidence', 0.99, 2, 150, 0, 1.0, 0.97, 1.0, 0.5, 0.4, 0.6, 0.2, 0, 0, 0, 0, 0, 1000,
   1200, 1, NULL, NULL, NULL, NULL);
INSERT INTO closed_loop_summary VALUES
  (13, 1, 2, 150, -150.5, 10.0, -240.3, -60.7, 0.25, 1, 3, 0, 0, 100, 1000, 50);
)sql");
  if (version >= 2) {
    ExecSql(db, R"sql(
UPDATE cell SET state_dim = 1, obs_dim = 1 WHERE id IN (10, 11);
UPDATE cell SET state_dim = 2, obs_dim = 2 WHERE id = 13;
INSERT INTO trial (cell_id, trial, steps, misses, inconsistent_steps, unresolved_steps,
  diverged_steps, max_distance, mean_trace, rmse, ns_mean)
VALUES (10, 0, 3, 0, 0, 0, 0, 0.9, 2.0, 0.3, 800), (10, 1, 3, 0, 0, 0, 0, 0.8, 3.0, 0.3, 800),
       (11, 0, 3, 1, 0, 0, 0, 3.1, 0.5, 0.4, 400), (11, 1, 3, 1, 0, 0, 0, 2.0, 0.5, 0.4, 400);
INSERT INTO step (cell_id, trial, t, trace, distance, contained, error_norm, ns) VALUES
  (10, 1, 0, 2, 0.1, 1, 0.1, 800), (10, 1, 1, 3, 0.2, 1, 0.1, 800), (10, 1, 2, 4, 0.3, 1, 0.1, 800),
  (10, 0, 0, 1, 0.1, 1, 0.1, 800), (10, 0, 1, 2, 0.2, 1, 0.1, 800), (10, 0, 2, 3, 0.3, 1, 0.1, 800),
  (11, 0, 0, 0.5, 1.5, 0, 0.1, 400), (11, 0, 1, 0.5, 0.2, 1, 0.1, 400),
  (11, 0, 2, 0.5, 0.3, 1, 0.1, 400), (11, 1, 0, 0.5, 0.1, 1, 0.1, 400),
  (11, 1, 1, 0.5, 2.0, 0, 0.1, 400), (11, 1, 2, NULL, NULL, NULL, NULL, 400);
)sql");
  }
  if (version >= 3) {
    // Added after the rows, so that the INSERTs above stay those of every version.
    ExecSql(db, kResultsSchemaV3Additions);
    ExecSql(db, std::string("UPDATE experiment SET instruction_set = '") + kFixtureInstructionSet +
                    "'");
  }
  sqlite3_close(db);
}

}  // namespace bb::testing
