#include "bb/suites/runner.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <thread>

#include "bb/core/random.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/registry.h"
#include "bb/reports/host_info.h"
#include "bb/suites/parallel_for.h"
#include "bb/suites/trial.h"
#include "bb/verify/summarize.h"

namespace bb {
namespace {

// What one estimator did in one trial, reduced on the worker (see CellAccumulator).
struct TrialOutcome {
  CellAccumulator stats;
  Guarantee guarantee = Guarantee::kGuaranteed;
  double level = 1.0;
  std::string error;  // empty: ran
};

// A worker's scenarios and noise generators, built on first use and reused across its trials.
// Each worker builds its own so that nothing mutable is shared between threads.
struct WorkerCache {
  std::vector<std::unique_ptr<Scenario>> scenarios;
  std::vector<std::unique_ptr<NoiseGenerator>> noises;
};

std::string What(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "unknown exception";
  }
}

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
  const std::size_t items = suite.scenarios.size() * static_cast<std::size_t>(suite.trials);
  return static_cast<int>(std::clamp<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)), 1,
                                                  std::max<std::size_t>(items, 1)));
}

SuiteRun RunSuite(const Suite& suite, const RunOptions& options) {
  if (suite.trials < 1 || suite.steps < 1 || suite.scenarios.empty() || suite.estimators.empty()) {
    throw std::invalid_argument(
        "RunSuite: the suite needs trials, steps, scenarios and estimators "
        "(use ReadSuiteFile or ValidateSuite)");
  }
  const auto start = std::chrono::steady_clock::now();
  SuiteRun run;
  run.started_at = UtcTimestamp();
  run.threads = ResolveThreads(suite, options);

  const Registry& registry = options.registry ? *options.registry : BuiltinRegistry();
  const std::size_t scenario_count = suite.scenarios.size();
  const std::size_t estimator_count = suite.estimators.size();
  const auto trials = static_cast<std::size_t>(suite.trials);
  // outcomes[(s * E + e) * trials + k]: written by exactly one work item, read after the join.
  std::vector<TrialOutcome> outcomes(scenario_count * estimator_count * trials);
  std::vector<WorkerCache> caches(static_cast<std::size_t>(run.threads));

  const std::size_t items = scenario_count * trials;
  ParallelFor(items, run.threads, [&](std::size_t item, int worker) {
    const std::size_t s = item / trials;
    const std::size_t k = item % trials;
    const ScenarioEntry& entry = suite.scenarios[s];
    auto outcome = [&](std::size_t e) -> TrialOutcome& {
      return outcomes[(s * estimator_count + e) * trials + k];
    };
    WorkerCache& cache = caches[static_cast<std::size_t>(worker)];
    Trajectory trajectory;
    const Scenario* scenario = nullptr;
    try {
      if (cache.scenarios.empty()) {
        cache.scenarios.resize(scenario_count);
        cache.noises.resize(scenario_count);
      }
      if (!cache.scenarios[s]) {
        cache.scenarios[s] = MakeScenario(entry.type, entry.params, entry.where);
        cache.noises[s] = MakeNoiseGenerator(entry.noise, entry.noise_params, entry.where);
      }
      scenario = cache.scenarios[s].get();
      Rng rng = MakeRng(suite.seed, {StableHash(fmt::format("{}/{}", entry.name, entry.noise)),
                                     static_cast<std::uint64_t>(k)});
      trajectory =
          Simulate(*scenario, *cache.noises[s],
                   {.steps = suite.steps, .missing_probability = entry.missing_probability}, rng);
    } catch (...) {
      const std::string message = "simulating the scenario: " + What(std::current_exception());
      for (std::size_t e = 0; e < estimator_count; ++e) outcome(e).error = message;
      return;
    }
    for (std::size_t e = 0; e < estimator_count; ++e) {
      const EstimatorEntry& est_entry = suite.estimators[e];
      TrialOutcome& out = outcome(e);
      try {
        const std::unique_ptr<Estimator> estimator =
            registry.Create(est_entry.type, scenario->model(), est_entry.params);
        // The estimator's own stream (pf) is keyed like the trajectory's, plus the entry's name:
        // the same for any thread count, and independent of the other entries.
        estimator->SetSeed(MakeRng(suite.seed, {StableHash(fmt::format("{}/{}/{}", entry.name,
                                                                      entry.noise, est_entry.name)),
                                                static_cast<std::uint64_t>(k)})());
        out.stats.AddTrial(RunTrial(*estimator, trajectory, scenario->model().initial_set()));
        // The verdict is on the guarantee the estimator declares in the registry (what it
        // promises), not on what its belief says about itself; the level is the belief's (a
        // confidence estimator's parameter), 1 for a guarantee.
        out.guarantee = registry.Info(est_entry.type).guarantee;
        out.level = out.guarantee == Guarantee::kGuaranteed ? 1.0 : estimator->belief().level;
      } catch (...) {
        out.stats = CellAccumulator();
        out.error = What(std::current_exception());
      }
    }
  });

  for (const CellSpec& cell : ExpandCells(suite)) {
    const ScenarioEntry& scenario = suite.scenarios[static_cast<std::size_t>(cell.scenario)];
    const EstimatorEntry& estimator = suite.estimators[static_cast<std::size_t>(cell.estimator)];
    const std::size_t base = (static_cast<std::size_t>(cell.scenario) * estimator_count +
                              static_cast<std::size_t>(cell.estimator)) *
                             trials;
    CellResult result;
    result.cell = cell;
    CellAccumulator acc;
    for (std::size_t k = 0; k < trials; ++k) {
      TrialOutcome& out = outcomes[base + k];
      if (!out.error.empty()) {
        result.error = fmt::format("trial {}: {}", k, out.error);
        break;
      }
      acc.Merge(out.stats);
      out.stats = CellAccumulator();  // free the timings early
    }
    const TrialOutcome& first = outcomes[base];
    result.summary =
        acc.Finish({scenario.name, scenario.noise, estimator.name, first.guarantee, first.level});
    run.cells.push_back(std::move(result));
  }
  run.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

}  // namespace bb
