// Running a suite: every cell (scenario entry x estimator entry, or closed loop task entry x
// estimator entry x policy entry) over its trials, on a thread pool.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bb/core/records.h"
#include "bb/core/trial_records.h"
#include "bb/estimators/registry.h"
#include "bb/suites/closed_loop_stats.h"
#include "bb/suites/suite.h"
#include "bb/suites/work_group.h"

namespace bb {

// One table row: scenarios[scenario] x estimators[estimator].
struct CellSpec {
  int scenario = 0;
  int estimator = 0;
};

// Scenario-major: (s0, e0), (s0, e1), ..., (s1, e0), ... — the order of the table and the files.
std::vector<CellSpec> ExpandCells(const Suite& suite);

// One closed-loop table row: tasks[task] x estimators[estimator] x policies[policy].
struct ClosedLoopCellSpec {
  int task = 0;
  int estimator = 0;
  int policy = 0;
};

// Task-major, then estimator, then policy: the order of the table and the files. A policy entry
// with `tasks` or `estimators` lists appears only with those entries.
std::vector<ClosedLoopCellSpec> ExpandClosedLoopCells(const Suite& suite);

struct CellResult {
  CellSpec cell;
  CellSummary summary;  // statistics meaningless when error is set
  // The per-trial rows and the recorded trials' step rows (Suite::record_steps), in trial order;
  // empty when error is set. The step rows go to RunOptions::on_cell_done and are released after
  // it returns (they are most of a recording run's memory); without that callback they stay.
  CellRecords records;
  // Empty when every trial ran; otherwise "trial K: <what()>" for the lowest failing trial K.
  std::string error;
};

struct ClosedLoopCellResult {
  ClosedLoopCellSpec cell;
  ClosedLoopCellSummary summary;  // statistics meaningless when error is set
  CellRecords records;            // as CellResult's, by episode (on_closed_loop_cell_done)
  // Empty when every episode ran; otherwise "episode K: <what()>" for the lowest failing K.
  std::string error;
};

struct RunOptions {
  // Worker threads; overrides suite.threads; neither: std::thread::hardware_concurrency().
  std::optional<int> threads;
  // Where estimator types are looked up; nullptr: BuiltinRegistry().
  const Registry* registry = nullptr;
  // The MPI ranks the run is spread over (work_group.h), each with `threads` workers; nullptr:
  // this process alone. Every rank calls RunSuite with the same suite and options (resumed cells
  // included: only their indices matter off rank 0); rank 0 alone merges, finishes the cells and
  // calls on_cell_done, and the SuiteRun of the other ranks has no cells. The figures, timings
  // aside, are bit-identical to a single process's for any rank and thread count.
  WorkGroup* group = nullptr;
  // Called after each work item (scenario entry x trial) with the number of items done and their
  // total, from the worker threads, concurrently; empty: none.
  std::function<void(std::int64_t done, std::int64_t total)> on_progress = nullptr;
  // Polled before each work item and every kStopPollSteps steps of a trial; once it returns true
  // the workers stop and RunSuite throws Interrupted (interrupted.h). Empty: never stops early.
  std::function<bool()> stop_requested = nullptr;
  // Called with each cell as soon as its last trial (episode) is merged, in table order, on the
  // thread that called RunSuite, between blocks (the workers wait meanwhile): results.sqlite
  // stores each finished cell at once, so a killed run keeps the cells it finished. An exception
  // it throws ends the run. Empty: none.
  std::function<void(const CellResult&)> on_cell_done = nullptr;
  std::function<void(const ClosedLoopCellResult&)> on_closed_loop_cell_done = nullptr;
  // Resuming an interrupted run: cells an earlier run finished, by their index in ExpandCells()
  // (ExpandClosedLoopCells()) order. A scenario (task) entry all of whose cells are here is not
  // run: its cells are taken from here, in table order, on_cell_done is not called for them, and
  // its work items count as done for on_progress. Entries with only some cells here run in full.
  std::map<std::size_t, CellResult> resumed_cells = {};
  std::map<std::size_t, ClosedLoopCellResult> resumed_closed_loop_cells = {};
};

inline constexpr int kStopPollSteps = 256;

struct SuiteRun {
  std::vector<CellResult> cells;  // ExpandCells() order; empty for a closed-loop suite
  std::vector<ClosedLoopCellResult> closed_loop_cells;  // ExpandClosedLoopCells() order
  int threads = 1;                                      // worker threads used (per rank)
  int ranks = 1;                                        // MPI ranks (RunOptions::group)
  std::string started_at;                               // UTC ISO 8601
  double wall_seconds = 0;
};

// The thread count RunSuite uses for these options: options.threads, else suite.threads, else the
// hardware threads; at most one per work item (scenario or task entry x trial); at least 1.
int ResolveThreads(const Suite& suite, const RunOptions& options);

// Work items are (scenario entry, trial). Each simulates its trajectory once
// (SimulateSuiteTrial, suite_trial.h) and runs every estimator (a fresh instance per trial) on that
// same trajectory: common random numbers, so estimators are compared on identical data, and a
// row's numbers do not change when other entries are added, removed or reordered. Each (cell,
// trial) is reduced to a CellAccumulator on its worker, and to the trial's row of figures
// (TrialFigures; CellResult::records); the step records are dropped after the trial, except, as
// step rows, those of the first Suite::record_steps trials. Items run in consecutive blocks of
// RunBlockItems(threads); after each block its accumulators are merged into the cells' in trial
// order and dropped, so memory does not grow with the number of trials, and every summary field
// except the timings (ns_median, ns_p99) is bit-identical for any thread count (the merge order
// never depends on it). A cell's guarantee is the one its estimator declares in the registry
// (EstimatorInfo::guarantee; the level, for a confidence set, is the belief's), and guarantee_held
// is CellAccumulator::Finish's verdict on it.
//
// A failure inside a cell (an exception from the simulation or the estimator) does not stop the
// run: the cell carries the error and the other cells complete. The suite must have passed
// ValidateSuite (ReadSuiteFile does that).
//
// A closed-loop suite (tasks) runs RunClosedLoopSuite instead; its work items are (task entry,
// episode), each running every cell of that task for that episode.
SuiteRun RunSuite(const Suite& suite, const RunOptions& options = {});

// The closed loop: each work item (task entry, episode k) runs episode k of every (estimator,
// policy) cell of the task with ClosedLoopEpisodeRunner (closed_loop.h) on the suite's seed, so
// every cell of a task sees the same noise (common random numbers: the task keys its noise by
// (task, seed, episode)) and the trajectories differ only through the actions. Each worker keeps
// its own tasks, estimators, policies and runners, built on first use. Episodes are reduced to
// ClosedLoopAccumulators on the workers and merged in episode order block by block, so every
// figure except the timings is bit-identical for any thread count. A failure in a cell stops only
// that cell ("episode K: ..."). The containment verdict is on the guarantee the estimator declares
// in the registry, as in the open loop.
SuiteRun RunClosedLoopSuite(const Suite& suite, const RunOptions& options = {});

// Work items per block for `threads` workers: enough that the barrier at the end of a block costs
// little, few enough that the block's accumulators stay small.
std::size_t RunBlockItems(int threads);

}  // namespace bb
