// The closed-loop half of RunSuite: (task entry, episode) work items over a thread pool.
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "bb/core/error.h"
#include "bb/reports/host_info.h"
#include "bb/suites/closed_loop.h"
#include "bb/suites/closed_loop_setup.h"
#include "bb/suites/closed_loop_stats.h"
#include "bb/suites/interrupted.h"
#include "bb/suites/parallel_for.h"
#include "bb/suites/runner.h"
#include "block_runner.h"
#include "cell_progress.h"
#include "entry_finisher.h"

namespace bb {
namespace {

// One cell's episode, reduced on the worker, and a cell while the blocks are merged: its
// episodes so far, in order.
using EpisodeOutcome = suites_internal::CellProgress<ClosedLoopAccumulator>;
using CellState = suites_internal::CellProgress<ClosedLoopAccumulator>;

// One cell's parts on one worker, built on first use and reused across its episodes.
struct WorkerCell {
  ClosedLoopParts parts;
  std::unique_ptr<ClosedLoopEpisodeRunner> runner;
  Guarantee guarantee = Guarantee::kGuaranteed;
  double level = 1.0;
};

// A worker's tasks and cells: nothing mutable is shared between threads (a task is immutable,
// but each worker builds its own so that no worker waits for another's set-up).
struct WorkerCache {
  std::vector<std::unique_ptr<Task>> tasks;        // by task entry
  std::vector<std::unique_ptr<WorkerCell>> cells;  // by ExpandClosedLoopCells() index
};

bool Listed(const std::vector<std::string>& labels, const std::string& label) {
  return labels.empty() || std::find(labels.begin(), labels.end(), label) != labels.end();
}

}  // namespace

std::vector<ClosedLoopCellSpec> ExpandClosedLoopCells(const Suite& suite) {
  std::vector<ClosedLoopCellSpec> cells;
  for (int t = 0; t < static_cast<int>(suite.tasks.size()); ++t) {
    const std::string& task = suite.tasks[static_cast<std::size_t>(t)].name;
    for (int e = 0; e < static_cast<int>(suite.estimators.size()); ++e) {
      const std::string& estimator = suite.estimators[static_cast<std::size_t>(e)].name;
      for (int p = 0; p < static_cast<int>(suite.policies.size()); ++p) {
        const PolicyEntry& policy = suite.policies[static_cast<std::size_t>(p)];
        if (Listed(policy.tasks, task) && Listed(policy.estimators, estimator)) {
          cells.push_back({t, e, p});
        }
      }
    }
  }
  return cells;
}

SuiteRun RunClosedLoopSuite(const Suite& suite, const RunOptions& options) {
  const std::vector<ClosedLoopCellSpec> specs = ExpandClosedLoopCells(suite);
  if (suite.trials < 1 || suite.tasks.empty() || specs.empty()) {
    throw std::invalid_argument(
        "RunClosedLoopSuite: the suite needs trials, tasks, estimators and policies "
        "(use ReadSuiteFile or ValidateSuite)");
  }
  const auto start = std::chrono::steady_clock::now();
  SuiteRun run;
  run.started_at = UtcTimestamp();
  run.threads = ResolveThreads(suite, options);
  run.ranks = options.group ? options.group->size() : 1;
  // Off rank 0 a rank only runs its share of each block: rank 0 merges and finishes the cells.
  const bool merges = !options.group || options.group->is_root();

  const Registry& registry = options.registry ? *options.registry : BuiltinRegistry();
  const std::size_t task_count = suite.tasks.size();
  const auto episodes = static_cast<std::size_t>(suite.trials);
  const std::size_t items = task_count * episodes;
  // The cells of each task entry, as indices into specs (ascending).
  std::vector<std::vector<std::size_t>> cells_of_task(task_count);
  for (std::size_t c = 0; c < specs.size(); ++c) {
    cells_of_task[static_cast<std::size_t>(specs[c].task)].push_back(c);
  }
  // Entries an interrupted run finished are not run again; the others' items, in order, are.
  std::vector<bool> resumed(task_count, false);
  std::vector<std::size_t> run_items;
  for (std::size_t t = 0; t < task_count; ++t) {
    resumed[t] = std::all_of(cells_of_task[t].begin(), cells_of_task[t].end(), [&](std::size_t c) {
      return options.resumed_closed_loop_cells.count(c) > 0;
    });
    for (std::size_t k = 0; k < episodes && !resumed[t]; ++k) run_items.push_back(t * episodes + k);
  }
  const std::size_t block_items =
      std::min(run_items.size(), RunBlockItems(run.threads * run.ranks));
  std::size_t width = 0;  // the most cells any task has: a block slot's share of outcomes
  for (const auto& cells : cells_of_task) width = std::max(width, cells.size());

  std::vector<CellState> cells(specs.size());
  // block_outcomes[slot * width + j]: the j-th cell of the slot's task, written by that slot's
  // work item only, read after the block's join.
  std::vector<EpisodeOutcome> block_outcomes(block_items * width);
  std::vector<WorkerCache> caches(static_cast<std::size_t>(run.threads));
  std::atomic<std::int64_t> done{static_cast<std::int64_t>(items - run_items.size())};
  const suites_internal::BlockProgress progress{done, static_cast<std::int64_t>(items),
                                                options.on_progress};
  const auto stop = [&] { return options.stop_requested && options.stop_requested(); };

  const auto cell_on = [&](WorkerCache& cache, std::size_t c) -> WorkerCell& {
    if (cache.tasks.empty()) {
      cache.tasks.resize(task_count);
      cache.cells.resize(specs.size());
    }
    if (!cache.cells[c]) {
      const ClosedLoopCellSpec& spec = specs[c];
      const auto t = static_cast<std::size_t>(spec.task);
      if (!cache.tasks[t]) cache.tasks[t] = MakeTaskFromEntry(suite.tasks[t]);
      const EstimatorEntry& estimator = suite.estimators[static_cast<std::size_t>(spec.estimator)];
      auto cell = std::make_unique<WorkerCell>();
      cell->parts =
          MakeClosedLoopParts(*cache.tasks[t], estimator,
                              suite.policies[static_cast<std::size_t>(spec.policy)], registry);
      cell->runner = std::make_unique<ClosedLoopEpisodeRunner>(
          *cache.tasks[t], cell->parts.estimator.get(), *cell->parts.policy, cell->parts.features);
      if (cell->parts.estimator) {
        // The verdict is on what the registry declares; the level is the belief's.
        cell->guarantee = registry.Info(estimator.type).guarantee;
        cell->level =
            cell->guarantee == Guarantee::kGuaranteed ? 1.0 : cell->parts.estimator->belief().level;
      }
      cache.cells[c] = std::move(cell);
    }
    return *cache.cells[c];
  };

  const auto run_item = [&](std::size_t item, std::size_t slot, int worker) {
    const std::size_t t = item / episodes;
    const auto k = static_cast<int>(item % episodes);
    WorkerCache& cache = caches[static_cast<std::size_t>(worker)];
    const std::vector<std::size_t>& task_cells = cells_of_task[t];
    const bool record_steps = k < suite.record_steps;
    for (std::size_t j = 0; j < task_cells.size(); ++j) {
      if (stop()) throw Interrupted();
      EpisodeOutcome& out = block_outcomes[slot * width + j];
      try {
        WorkerCell& cell = cell_on(cache, task_cells[j]);
        const Task& task = *cache.tasks[t];
        out.records.state_dim = task.state_dim();
        out.records.obs_dim = task.obs_dim();
        // Only a recorded episode has an observer: it costs the others nothing.
        ClosedLoopObserver observer = nullptr;
        if (record_steps) {
          observer = [&](const ClosedLoopStep& step) {
            StepFigures row;
            if (step.record != nullptr) row = MakeStepFigures(*step.record, k);
            row.trial = k;
            row.t = step.t;
            row.reward = step.outcome.reward;
            row.cost = step.outcome.cost;
            out.records.steps.push_back(row);
          };
        }
        out.stats = RunAccumulatedEpisode(*cell.runner, suite.seed, k, observer);
        out.records.trials.push_back(out.stats.AsEpisode(k, cell.parts.estimator != nullptr));
        out.guarantee = cell.guarantee;
        out.level = cell.level;
      } catch (...) {
        out.stats = ClosedLoopAccumulator();
        out.records.trials.clear();
        out.records.steps.clear();
        out.error = ExceptionMessage(std::current_exception());
      }
    }
  };

  // Finishes the cells of task entry t (consecutive in ExpandClosedLoopCells() order), in order.
  const auto finish_task = [&](std::size_t t) {
    for (const std::size_t c : cells_of_task[t]) {
      if (resumed[t]) {
        run.closed_loop_cells.push_back(options.resumed_closed_loop_cells.at(c));
        continue;
      }
      const ClosedLoopCellSpec& spec = specs[c];
      const TaskEntry& task = suite.tasks[static_cast<std::size_t>(spec.task)];
      const EstimatorEntry& estimator = suite.estimators[static_cast<std::size_t>(spec.estimator)];
      const PolicyEntry& policy = suite.policies[static_cast<std::size_t>(spec.policy)];
      CellState& cell = cells[c];
      ClosedLoopCellResult result;
      result.cell = spec;
      result.error = std::move(cell.error);
      result.summary =
          cell.stats.Finish({task.name, task.noise, estimator.name, cell.guarantee, cell.level},
                            policy.name, estimator.type != kNoEstimator);
      result.records = std::move(cell.records);
      run.closed_loop_cells.push_back(std::move(result));
      if (options.on_closed_loop_cell_done) {
        options.on_closed_loop_cell_done(run.closed_loop_cells.back());
        ReleaseStepRows(run.closed_loop_cells.back().records);
      }
    }
  };
  suites_internal::InOrderFinisher finisher(resumed, episodes);
  if (merges) finisher.FinishReady(finish_task);

  for (std::size_t block_start = 0; block_start < run_items.size(); block_start += block_items) {
    const std::size_t count = std::min(block_items, run_items.size() - block_start);
    for (EpisodeOutcome& out : block_outcomes) out = EpisodeOutcome();
    suites_internal::RunBlock(
        options.group, count, run.threads, width, block_outcomes,
        [&](std::size_t slot, int worker) {
          run_item(run_items[block_start + slot], slot, worker);
        },
        progress);
    if (!merges) continue;
    // Merge in item order: (task, episode) ascending, so each cell sees its episodes in order.
    for (std::size_t slot = 0; slot < count; ++slot) {
      const std::size_t item = run_items[block_start + slot];
      const std::size_t t = item / episodes;
      const std::size_t k = item % episodes;
      const std::vector<std::size_t>& task_cells = cells_of_task[t];
      for (std::size_t j = 0; j < task_cells.size(); ++j) {
        suites_internal::MergeItem(cells[task_cells[j]], block_outcomes[slot * width + j], k,
                                   "episode");
      }
      finisher.Merged(t);
    }
    finisher.FinishReady(finish_task);
  }

  run.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

}  // namespace bb
