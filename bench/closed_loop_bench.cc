// The cost of the closed loop against the estimator it runs. Names, parsed by main.cc for the ratio
// target of docs/benchmarks.md:
//   loop/mountain-hike/sm-ellipsoid/greedy          one step of ClosedLoopEpisodeRunner
//   loop/mountain-hike/sm-ellipsoid/estimator-only  one Update + Predict of the same estimator
// Both on mountain-hike with the task's defaults and uniform noise, built the way a suite builds
// them (closed_loop_setup.h). The estimator-only benchmark replays the observations and inputs
// that the loop itself produced, episode by episode, so both see the same data; both reset the
// estimator at every episode and skip the predict after an episode's last step, as the runner
// does. One benchmark iteration is one step: an episode is a batch of horizon() iterations.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bb/envs/task.h"
#include "bb/suites/closed_loop.h"
#include "bb/suites/closed_loop_setup.h"

namespace bb {
namespace {

constexpr std::uint64_t kSeed = 20240501;
// Episodes cycled through: enough that the figures do not hang on one trajectory, few enough
// that their recorded data stays in cache as the loop's own workspaces do.
constexpr int kEpisodes = 16;

struct LoopFixture {
  std::unique_ptr<Task> task;
  ClosedLoopParts parts;
};

LoopFixture MakeLoopFixture() {
  LoopFixture f;
  f.task = MakeTaskFromEntry(TaskEntry{.name = "mountain-hike",
                                       .type = "mountain-hike",
                                       .params = {},
                                       .noise = "uniform",
                                       .noise_params = {},
                                       .where = "bench"});
  f.parts = MakeClosedLoopParts(
      *f.task,
      EstimatorEntry{
          .name = "sm-ellipsoid", .type = "sm-ellipsoid", .params = {}, .where = "bench"},
      PolicyEntry{.name = "greedy",
                  .type = "greedy",
                  .params = {},
                  .shield = false,
                  .shield_params = {},
                  .tasks = {},
                  .estimators = {},
                  .where = "bench"});
  return f;
}

void BM_LoopStep(benchmark::State& state) {
  LoopFixture f = MakeLoopFixture();
  ClosedLoopEpisodeRunner runner(*f.task, f.parts.estimator.get(), *f.parts.policy,
                                 f.parts.features);
  int episode = 0;
  double environment_ns = 0, estimator_ns = 0, policy_ns = 0;
  while (state.KeepRunningBatch(f.task->horizon())) {
    const ClosedLoopSummary summary = runner.RunEpisode(kSeed, episode);
    benchmark::DoNotOptimize(summary.total_reward);
    environment_ns += static_cast<double>(summary.environment_ns);
    estimator_ns += static_cast<double>(summary.estimator_ns);
    policy_ns += static_cast<double>(summary.policy_ns);
    episode = (episode + 1) % kEpisodes;
  }
  // The runner's own time split (wall time per step; the rest of a step is the episode's reset,
  // the containment record, the clock readings and the bookkeeping).
  state.counters["env_ns"] = benchmark::Counter(environment_ns, benchmark::Counter::kAvgIterations);
  state.counters["estimator_ns"] =
      benchmark::Counter(estimator_ns, benchmark::Counter::kAvgIterations);
  state.counters["policy_ns"] = benchmark::Counter(policy_ns, benchmark::Counter::kAvgIterations);
}

// What the estimator saw in one episode of the loop: y_t (or none) and the input u_t it was told.
struct RecordedEpisode {
  Mat observations;  // obs_dim x horizon
  std::vector<bool> observed;
  Mat inputs;  // input_dim x horizon; column t is u_t (the last column is never used)
};

std::vector<RecordedEpisode> RecordEpisodes(LoopFixture& f) {
  ClosedLoopEpisodeRunner runner(*f.task, f.parts.estimator.get(), *f.parts.policy,
                                 f.parts.features);
  const int horizon = f.task->horizon();
  std::vector<RecordedEpisode> episodes(kEpisodes);
  for (int k = 0; k < kEpisodes; ++k) {
    RecordedEpisode& e = episodes[static_cast<std::size_t>(k)];
    e.observations = Mat::Zero(f.task->obs_dim(), horizon);
    e.observed.assign(static_cast<std::size_t>(horizon), false);
    e.inputs = Mat::Zero(f.task->model().input_dim(), horizon);
    runner.RunEpisode(kSeed, k, [&e](const ClosedLoopStep& step) {
      if (step.observation != nullptr) e.observations.col(step.t) = *step.observation;
      e.observed[static_cast<std::size_t>(step.t)] = step.observation != nullptr;
      e.inputs.col(step.t) = step.applied_input;
    });
  }
  return episodes;
}

void BM_EstimatorOnlyStep(benchmark::State& state) {
  LoopFixture f = MakeLoopFixture();
  const std::vector<RecordedEpisode> episodes = RecordEpisodes(f);
  Estimator& estimator = *f.parts.estimator;
  const Ellipsoid& initial = f.task->model().initial_set();
  const int horizon = f.task->horizon();
  std::size_t k = 0;
  while (state.KeepRunningBatch(horizon)) {
    const RecordedEpisode& e = episodes[k];
    estimator.Reset(initial);
    for (int t = 0; t < horizon; ++t) {
      if (e.observed[static_cast<std::size_t>(t)]) {
        estimator.Update(e.observations.col(t));
      } else {
        estimator.UpdateMissing();
      }
      if (t + 1 < horizon) estimator.Predict(e.inputs.col(t));
    }
    benchmark::DoNotOptimize(estimator.belief().set.shape().data());
    k = (k + 1) % episodes.size();
  }
}

BENCHMARK(BM_LoopStep)->Name("loop/mountain-hike/sm-ellipsoid/greedy");
BENCHMARK(BM_EstimatorOnlyStep)->Name("loop/mountain-hike/sm-ellipsoid/estimator-only");

}  // namespace
}  // namespace bb
