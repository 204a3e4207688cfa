#include "bb/suites/runner.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <stdexcept>
#include <thread>

#include "bb/core/error.h"
#include "bb/core/random.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/registry.h"
#include "bb/reports/host_info.h"
#include "bb/suites/interrupted.h"
#include "bb/suites/parallel_for.h"
#include "bb/suites/suite_trial.h"
#include "bb/suites/trial.h"
#include "bb/verify/summarize.h"
#include "block_runner.h"
#include "cell_progress.h"
#include "entry_finisher.h"

namespace bb {
namespace {

// What one estimator did in one trial, reduced on the worker (see CellAccumulator), and a cell
// while the blocks are merged: its trials so far, in order.
using TrialOutcome = suites_internal::CellProgress<CellAccumulator>;
using CellState = suites_internal::CellProgress<CellAccumulator>;

// A worker's scenarios, noise generators and the scenarios' input schedules (the same in every
// trial), built on first use and reused across its trials. Each worker builds its own so that
// nothing mutable is shared between threads.
struct WorkerCache {
  std::vector<std::unique_ptr<Scenario>> scenarios;
  std::vector<std::unique_ptr<NoiseGenerator>> noises;
  std::vector<Mat> inputs;
};

}  // namespace

std::vector<CellSpec> ExpandCells(const Suite& suite) {
  std::vector<CellSpec> cells;
  for (int s = 0; s < static_cast<int>(suite.scenarios.size()); ++s) {
    for (int e = 0; e < static_cast<int>(suite.estimators.size()); ++e) cells.push_back({s, e});
  }
  return cells;
}

int ResolveThreads(const Suite& suite, const RunOptions& options) {
  int threads = static_cast<int>(std::thread::hardware_concurrency());
  if (suite.threads) threads = *suite.threads;
  if (options.threads) threads = *options.threads;
  const std::size_t entries = suite.tasks.empty() ? suite.scenarios.size() : suite.tasks.size();
  const std::size_t items = entries * static_cast<std::size_t>(suite.trials);
  return static_cast<int>(std::clamp<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)), 1,
                                                  std::max<std::size_t>(items, 1)));
}

std::size_t RunBlockItems(int threads) {
  // Four items per worker: at the block's barrier a worker waits at most for the slowest item of
  // the others, a quarter of its share.
  return 4 * static_cast<std::size_t>(std::max(threads, 1));
}

SuiteRun RunSuite(const Suite& suite, const RunOptions& options) {
  if (!suite.tasks.empty()) return RunClosedLoopSuite(suite, options);
  if (suite.trials < 1 || suite.steps < 1 || suite.scenarios.empty() || suite.estimators.empty()) {
    throw std::invalid_argument(
        "RunSuite: the suite needs trials, steps, scenarios and estimators "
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
  const std::size_t scenario_count = suite.scenarios.size();
  const std::size_t estimator_count = suite.estimators.size();
  const auto trials = static_cast<std::size_t>(suite.trials);
  const std::size_t items = scenario_count * trials;
  // Entries an interrupted run finished are not run again; the others' items, in order, are.
  std::vector<bool> resumed(scenario_count, false);
  std::vector<std::size_t> run_items;
  for (std::size_t s = 0; s < scenario_count; ++s) {
    resumed[s] = true;
    for (std::size_t e = 0; e < estimator_count; ++e) {
      resumed[s] = resumed[s] && options.resumed_cells.count(s * estimator_count + e) > 0;
    }
    for (std::size_t k = 0; k < trials && !resumed[s]; ++k) run_items.push_back(s * trials + k);
  }
  const std::size_t block_items =
      std::min(run_items.size(), RunBlockItems(run.threads * run.ranks));
  // The cells in ExpandCells() order, filled block by block; cell (s, e) at s * E + e.
  std::vector<CellState> cells(scenario_count * estimator_count);
  // block_outcomes[(item - block_start) * E + e]: written by exactly one work item of the block,
  // read after the block's join.
  std::vector<TrialOutcome> block_outcomes(block_items * estimator_count);
  std::vector<WorkerCache> caches(static_cast<std::size_t>(run.threads));
  std::atomic<std::int64_t> done{static_cast<std::int64_t>(items - run_items.size())};
  const suites_internal::BlockProgress progress{done, static_cast<std::int64_t>(items),
                                                options.on_progress};
  const auto stop = [&] { return options.stop_requested && options.stop_requested(); };

  const auto run_item = [&](std::size_t item, std::size_t slot, int worker) {
    if (stop()) throw Interrupted();
    const std::size_t s = item / trials;
    const auto k = static_cast<std::int64_t>(item % trials);
    const ScenarioEntry& entry = suite.scenarios[s];
    auto outcome = [&](std::size_t e) -> TrialOutcome& {
      return block_outcomes[slot * estimator_count + e];
    };
    WorkerCache& cache = caches[static_cast<std::size_t>(worker)];
    Trajectory trajectory;
    std::optional<SuiteTrialStreams> streams;
    const Scenario* scenario = nullptr;
    try {
      if (cache.scenarios.empty()) {
        cache.scenarios.resize(scenario_count);
        cache.noises.resize(scenario_count);
        cache.inputs.resize(scenario_count);
      }
      if (!cache.scenarios[s]) {
        cache.scenarios[s] = MakeScenario(entry.type, entry.params, entry.where);
        cache.noises[s] = MakeNoiseGenerator(entry.noise, entry.noise_params, entry.where);
        cache.inputs[s] = InputSchedule(*cache.scenarios[s], suite.steps);
      }
      scenario = cache.scenarios[s].get();
      for (std::size_t e = 0; e < estimator_count; ++e) {
        outcome(e).records.state_dim = scenario->model().state_dim();
        outcome(e).records.obs_dim = scenario->model().obs_dim();
      }
      streams.emplace(OpenSuiteTrialStreams(suite, s, k));
      trajectory = SimulateSuiteTrial(suite, s, streams->trajectory, *scenario, *cache.noises[s],
                                      cache.inputs[s]);
    } catch (...) {
      const std::string message =
          "simulating the scenario: " + ExceptionMessage(std::current_exception());
      for (std::size_t e = 0; e < estimator_count; ++e) outcome(e).error = message;
      return;
    }
    for (std::size_t e = 0; e < estimator_count; ++e) {
      TrialOutcome& out = outcome(e);
      try {
        const SuiteTrialClaim claim =
            RunSuiteTrial(suite, s, e, k, streams->estimator_seeds[e], registry, *scenario,
                          trajectory, out.stats, out.records, options.stop_requested);
        out.guarantee = claim.guarantee;
        out.level = claim.level;
      } catch (const Interrupted&) {
        throw;
      } catch (...) {
        out.stats = CellAccumulator();
        out.records.trials.clear();
        out.records.steps.clear();
        out.error = ExceptionMessage(std::current_exception());
      }
    }
  };

  // Finishes the cells of scenario entry s (consecutive in ExpandCells() order), in order.
  const auto finish_scenario = [&](std::size_t s) {
    const ScenarioEntry& scenario = suite.scenarios[s];
    for (std::size_t e = 0; e < estimator_count; ++e) {
      const std::size_t index = s * estimator_count + e;
      if (resumed[s]) {
        run.cells.push_back(options.resumed_cells.at(index));
        continue;
      }
      const EstimatorEntry& estimator = suite.estimators[e];
      CellState& cell = cells[index];
      CellResult result;
      result.cell = {static_cast<int>(s), static_cast<int>(e)};
      result.error = std::move(cell.error);
      result.summary = cell.stats.Finish(
          {scenario.name, scenario.noise, estimator.name, cell.guarantee, cell.level});
      result.records = std::move(cell.records);
      run.cells.push_back(std::move(result));
      if (options.on_cell_done) {
        options.on_cell_done(run.cells.back());
        ReleaseStepRows(run.cells.back().records);
      }
    }
  };
  suites_internal::InOrderFinisher finisher(resumed, trials);
  if (merges) finisher.FinishReady(finish_scenario);

  for (std::size_t block_start = 0; block_start < run_items.size(); block_start += block_items) {
    const std::size_t count = std::min(block_items, run_items.size() - block_start);
    for (TrialOutcome& out : block_outcomes) out = TrialOutcome();
    suites_internal::RunBlock(
        options.group, count, run.threads, estimator_count, block_outcomes,
        [&](std::size_t slot, int worker) {
          run_item(run_items[block_start + slot], slot, worker);
        },
        progress);
    if (!merges) continue;
    // Merge in item order: (scenario, trial) ascending, so each cell sees its trials in order.
    for (std::size_t slot = 0; slot < count; ++slot) {
      const std::size_t item = run_items[block_start + slot];
      const std::size_t s = item / trials;
      const std::size_t k = item % trials;
      for (std::size_t e = 0; e < estimator_count; ++e) {
        const TrialOutcome& out = block_outcomes[slot * estimator_count + e];
        suites_internal::MergeItem(cells[s * estimator_count + e], out, k, "trial");
      }
      finisher.Merged(s);
    }
    finisher.FinishReady(finish_scenario);
  }

  run.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

}  // namespace bb
