// The SQLite results database (results.sqlite): one experiment row per run, one row per cell with
// its settings, the cell's summary as typed columns, one row per trial (episode) and, for the
// trials the suite records, one row per step. The schema is in docs/file-formats.md
// ("Results database") and versioned through SQLite's user_version (kResultsSchemaVersion).
//
// The database is written in place in WAL mode, one transaction per cell, so that a process that
// dies (even by SIGKILL) leaves a readable database holding every cell it finished. Close() (or
// the destructor) checkpoints the WAL into the main file and leaves no -wal or -shm file beside
// it, so a closed database is one self-contained file that can be moved.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "bb/core/trial_records.h"
#include "bb/reports/report.h"

struct sqlite3;

namespace bb {

inline constexpr int kResultsSchemaVersion = 3;

// What an experiment is: a suite run (open or closed loop), or a falsification search.
enum class ExperimentKind { kOpenLoop, kClosedLoop, kFalsify };
std::string_view ToString(ExperimentKind kind);

// What the experiment row records besides what RunInfo holds. reports/ cannot see suites/, so the
// caller passes the git commit and the suite file's text in.
struct ExperimentInfo {
  RunInfo run;             // suite name and file, seed, threads, version, host, start time
  std::string suite_text;  // the suite file's contents, as read (falsify: its command line)
  std::string git_commit;  // bb::GitCommit()
  ExperimentKind kind = ExperimentKind::kOpenLoop;
};

// One falsification search (`beliefbench falsify --results DIR`): what was searched, with which
// settings, and what the search found (suites/falsification.h's FalsificationResult).
struct FalsificationRow {
  std::string scenario;  // registry names, and the parameters as given on the command line
  std::map<std::string, std::string> scenario_params;
  std::string estimator;
  std::map<std::string, std::string> estimator_params;
  int horizon = 0;
  int budget = 0;
  std::uint64_t seed = 0;
  int starts = 0;  // generator starts used
  int dim = 0;     // decision variables
  int evaluations = 0;
  int nan_evaluations = 0;
  double value = 0;            // the largest normalised distance found
  int step = -1;               // where
  double generator_value = 0;  // the generator starts' largest (-infinity without starts)
  Guarantee guarantee = Guarantee::kGuaranteed;
  double level = 1;
  bool guarantee_broken = false;
  double seconds = 0;
  std::string counterexample;  // the worst trajectory as a data file (docs/file-formats.md)
};

// How an experiment ended.
enum class ExperimentStatus { kRunning, kFinished, kInterrupted };
std::string_view ToString(ExperimentStatus status);

class ResultsStore {
 public:
  // Opens `path`, creating it and its schema when it does not exist or is empty. InputError naming
  // the file when it cannot be opened, is not an SQLite database, or holds a schema version other
  // than kResultsSchemaVersion (nothing in it is changed then).
  explicit ResultsStore(const std::filesystem::path& path);
  ResultsStore(const ResultsStore&) = delete;
  ResultsStore& operator=(const ResultsStore&) = delete;
  ~ResultsStore();

  // Inserts the experiment row with status "running"; returns its id.
  std::int64_t BeginExperiment(const ExperimentInfo& info);
  // One cell with its summary, its trial rows and its step rows, in one transaction. `index` is
  // the cell's position in the table. A failed cell (error set) gets its cell row only.
  void AddCell(std::int64_t experiment, int index, const ReportCell& cell,
               const CellRecords& records);
  void AddClosedLoopCell(std::int64_t experiment, int index, const ClosedLoopReportCell& cell,
                         const CellRecords& records);
  // Sets the status and the end time (UTC ISO 8601), and adds `wall_seconds` to the experiment's
  // wall time (a resumed run's is the sum of its parts).
  void EndExperiment(std::int64_t experiment, ExperimentStatus status, std::string_view ended_at,
                     double wall_seconds);
  // The search of a falsify experiment, in one transaction.
  void AddFalsification(std::int64_t experiment, const FalsificationRow& row);
  // Resuming an interrupted experiment: its status back to "running" (no end time yet) and its
  // resumed_count up by one.
  void ResumeExperiment(std::int64_t experiment);
  // Deletes the cells at these table indices with all their rows (summaries, trials, steps), in
  // one transaction; indices without a stored cell are skipped.
  void DeleteCells(std::int64_t experiment, const std::vector<int>& indices);

  // Checkpoints the WAL and closes the database; InputError naming the file when that fails. At
  // most once; the destructor does it (ignoring errors) otherwise.
  void Close();

  const std::filesystem::path& path() const { return path_; }

 private:
  // Runs `sql` (statements without parameters); InputError naming the file on failure.
  void Exec(const char* sql);

  std::filesystem::path path_;
  sqlite3* db_ = nullptr;
};

// The model name of the first CPU in /proc/cpuinfo; "unknown" where there is none.
std::string CpuModel();

// The build type (CMAKE_BUILD_TYPE) and the full compiler version (__VERSION__) of this build.
std::string_view BuildType();
std::string_view CompilerVersion();

}  // namespace bb
