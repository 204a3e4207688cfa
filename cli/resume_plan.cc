#include "resume_plan.h"

#include <fmt/format.h>

#include "bb/core/error.h"
#include "bb/core/instruction_set.h"
#include "bb/reports/results_store_reader.h"
#include "bb/suites/version.h"
#include "bb/verify/summarize.h"

namespace bb::cli {
namespace {

// The stored cells by table index; a cell that failed or lacks a summary row it should have does
// not count as finished (a failed cell is run again: its guarantee and level are not stored).
std::map<int, const StoredCell*> FinishedCells(const StoredRun& run, bool closed_loop) {
  std::map<int, const StoredCell*> finished;
  for (const StoredCell& cell : run.cells) {
    if (!cell.error.empty()) continue;
    if (closed_loop ? !cell.closed_loop || (cell.closed_loop->has_estimator && !cell.summary)
                    : !cell.summary) {
      continue;
    }
    finished[cell.index] = &cell;
  }
  return finished;
}

}  // namespace

ResumePlan PlanResume(const Suite& suite, const std::string& suite_text,
                      const std::filesystem::path& database) {
  const StoredRun stored = ReadStoredRun(database);
  const StoredExperiment& e = stored.experiment;
  if (e.suite_text != suite_text) {
    throw InputError(database.string(),
                     fmt::format("--resume: the suite file {} has changed since the interrupted "
                                 "run; run it without --resume",
                                 suite.file));
  }
  if (e.version != Version() || e.git_commit != GitCommit()) {
    throw InputError(database.string(),
                     fmt::format("--resume: the interrupted run was made by beliefbench {} "
                                 "(commit {}), this is {} (commit {}); run without --resume",
                                 e.version, e.git_commit, Version(), GitCommit()));
  }
  // The same source built for another instruction set may round differently in the last bits
  // (docs/architecture.md, "Determinism"): one table must not mix the two.
  if (e.instruction_set != InstructionSet()) {
    throw InputError(database.string(),
                     fmt::format("--resume: the interrupted run was built for instruction set {}, "
                                 "this build is {}; run without --resume",
                                 e.instruction_set, InstructionSet()));
  }
  ResumePlan plan;
  plan.experiment = e.id;
  const bool closed_loop = !suite.tasks.empty();
  const std::map<int, const StoredCell*> finished = FinishedCells(stored, closed_loop);
  // The cells of each entry, as table indices (consecutive, in order).
  std::vector<std::vector<std::size_t>> entry_cells;
  std::vector<ClosedLoopCellSpec> closed_loop_specs;
  if (closed_loop) {
    closed_loop_specs = ExpandClosedLoopCells(suite);
    entry_cells.resize(suite.tasks.size());
    for (std::size_t c = 0; c < closed_loop_specs.size(); ++c) {
      entry_cells[static_cast<std::size_t>(closed_loop_specs[c].task)].push_back(c);
    }
  } else {
    entry_cells.resize(suite.scenarios.size());
    for (std::size_t s = 0; s < suite.scenarios.size(); ++s) {
      for (std::size_t k = 0; k < suite.estimators.size(); ++k) {
        entry_cells[s].push_back(s * suite.estimators.size() + k);
      }
    }
  }
  for (const std::vector<std::size_t>& cells : entry_cells) {
    bool complete = true;
    for (const std::size_t c : cells) complete = complete && finished.count(static_cast<int>(c));
    if (!complete) continue;
    plan.items_done += suite.trials;
    for (const std::size_t c : cells) {
      const StoredCell& cell = *finished.at(static_cast<int>(c));
      if (!closed_loop) {
        CellResult result;
        result.cell = {static_cast<int>(c / suite.estimators.size()),
                       static_cast<int>(c % suite.estimators.size())};
        result.summary = *cell.summary;
        plan.cells[c] = std::move(result);
        continue;
      }
      ClosedLoopCellResult result;
      result.cell = closed_loop_specs[c];
      result.summary = *cell.closed_loop;
      if (!result.summary.has_estimator) {
        // Without an estimator the runner's containment is that of no steps, labelled as the cell
        // (CellAccumulator::Finish of an empty accumulator); it is not stored, so make it again.
        const TaskEntry& task = suite.tasks[static_cast<std::size_t>(result.cell.task)];
        result.summary.containment = CellAccumulator().Finish(
            {task.name, task.noise,
             suite.estimators[static_cast<std::size_t>(result.cell.estimator)].name,
             Guarantee::kGuaranteed, 1.0});
      }
      plan.closed_loop_cells[c] = std::move(result);
    }
  }
  for (const StoredCell& cell : stored.cells) {
    const auto index = static_cast<std::size_t>(cell.index);
    if (!plan.cells.count(index) && !plan.closed_loop_cells.count(index)) {
      plan.stale.push_back(cell.index);
    }
  }
  return plan;
}

}  // namespace bb::cli
