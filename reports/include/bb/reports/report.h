// What a run produced, in the plain form the report writers take. suites/ fills it from a suite
// and its results; reports/ never sees a suite, an estimator or a scenario.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bb/core/params.h"
#include "bb/core/records.h"

namespace bb {

// One declared parameter with its validated, canonical text value (ParamValues::values()). The
// type says how JSON writes it: double and int as numbers, bool as true/false, choice as a string.
struct ReportParam {
  std::string name;
  std::string value;
  ParamType type = ParamType::kDouble;
};

// One row of the table: a scenario entry x estimator entry, with the settings that produced it.
struct ReportCell {
  CellSummary summary;  // labels and statistics (the statistics are meaningless when error is set)
  std::string scenario_type;  // registry name, e.g. "constant-velocity"
  std::vector<ReportParam> scenario_params;
  std::vector<ReportParam> noise_params;  // the generator's name is summary.noise
  double missing_probability = 0.0;
  std::string estimator_type;  // registry name, e.g. "sm-ellipsoid"
  std::vector<ReportParam> estimator_params;
  // Empty when the cell ran; otherwise the first failure (lowest trial index) that stopped it.
  std::string error;
};

// One closed-loop row: a task entry x estimator entry x policy entry, with its settings.
struct ClosedLoopReportCell {
  ClosedLoopCellSummary summary;  // labels and statistics (meaningless when error is set)
  std::string task_type;          // "safe-nav"
  std::vector<ReportParam> task_params;
  std::vector<ReportParam> noise_params;  // the generator's name is summary.noise
  std::string estimator_type;             // "none" for the raw-observation baseline
  std::vector<ReportParam> estimator_params;
  std::string policy_type;  // the wrapped policy's registry name, e.g. "greedy"
  std::vector<ReportParam> policy_params;
  bool shield = false;
  std::vector<ReportParam> shield_params;  // empty without a shield
  std::string error;  // empty when the cell ran; otherwise the lowest failing episode's error
};

struct HostInfo {
  std::string hostname;
  std::string os;        // "Linux 6.1.0-18-amd64 x86_64"
  unsigned cpus = 0;     // std::thread::hardware_concurrency()
  std::string compiler;  // compiler that built the reports library
  // The build's instruction set, bb::InstructionSet(): "native (x86-64-v4: avx512f avx2 fma)"
  std::string instruction_set;
};

struct RunInfo {
  std::string suite_name;
  std::string suite_file;  // as given on the command line
  std::string description;
  std::uint64_t seed = 0;
  std::int64_t trials = 0;
  std::int64_t steps = 0;
  int threads = 1;      // worker threads actually used (per MPI rank)
  int ranks = 1;        // MPI ranks the run was spread over
  std::string version;  // beliefbench version
  HostInfo host;
  std::string started_at;  // UTC, ISO 8601 ("2024-05-01T12:00:00Z")
  double wall_seconds = 0;
};

struct Report {
  RunInfo run;
  std::vector<ReportCell> cells;  // in table order; empty for a closed-loop suite
  std::vector<ClosedLoopReportCell> closed_loop_cells;  // in table order; a closed-loop suite's
  bool closed_loop() const { return !closed_loop_cells.empty(); }
};

}  // namespace bb
