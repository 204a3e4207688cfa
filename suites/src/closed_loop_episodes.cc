#include "bb/suites/closed_loop_episodes.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <vector>

#include "bb/suites/closed_loop_setup.h"
#include "bb/suites/interrupted.h"
#include "bb/suites/parallel_for.h"
#include "bb/suites/runner.h"

namespace bb {
namespace {

// A worker's own parts and runner, built on its first episode and reused for the rest.
struct Worker {
  ClosedLoopParts parts;
  std::unique_ptr<ClosedLoopEpisodeRunner> runner;
};

}  // namespace

int ClosedLoopThreads(int threads, int episodes) {
  return std::clamp(threads, 1, std::max(episodes, 1));
}

ClosedLoopRun RunClosedLoopEpisodes(const Task& task, const EstimatorEntry& estimator,
                                    const PolicyEntry& policy, const ClosedLoopRunOptions& options,
                                    const ClosedLoopStepFormatter& formatter,
                                    const ClosedLoopEpisodeSink& sink) {
  const auto start = std::chrono::steady_clock::now();
  ClosedLoopRun run;
  run.threads = ClosedLoopThreads(options.threads, options.episodes);
  const auto episodes = static_cast<std::size_t>(std::max(options.episodes, 0));
  const std::size_t block_items = std::min(episodes, RunBlockItems(run.threads));
  const auto stop = [&] { return options.stop_requested && options.stop_requested(); };

  std::vector<Worker> workers(static_cast<std::size_t>(run.threads));
  // Slot i of a block holds episode block_start + i; written by that episode's worker only, read
  // after the block's join. The texts keep their capacity from block to block.
  std::vector<std::string> texts(block_items);
  std::vector<ClosedLoopAccumulator> stats(block_items);
  std::atomic<std::int64_t> done{0};

  for (std::size_t block_start = 0; block_start < episodes; block_start += block_items) {
    const std::size_t count = std::min(block_items, episodes - block_start);
    ParallelFor(count, run.threads, [&](std::size_t slot, int worker_index) {
      if (stop()) throw Interrupted();
      Worker& worker = workers[static_cast<std::size_t>(worker_index)];
      if (!worker.runner) {
        worker.parts = MakeClosedLoopParts(task, estimator, policy);
        worker.runner = std::make_unique<ClosedLoopEpisodeRunner>(
            task, worker.parts.estimator.get(), *worker.parts.policy, worker.parts.features);
      }
      const int episode = static_cast<int>(block_start + slot);
      std::string& text = texts[slot];
      text.clear();
      const auto observe = [&](const ClosedLoopStep& step) {
        if (formatter) formatter(episode, step, text);
        if ((step.t + 1) % kStopPollSteps == 0 && stop()) throw Interrupted();
      };
      stats[slot] = RunAccumulatedEpisode(*worker.runner, options.seed, episode, observe);
      const std::int64_t finished = done.fetch_add(1) + 1;
      if (options.on_progress) {
        options.on_progress(finished, static_cast<std::int64_t>(episodes));
      }
    });
    for (std::size_t slot = 0; slot < count; ++slot) {
      run.stats.Merge(stats[slot]);
      if (sink) sink(static_cast<int>(block_start + slot), texts[slot]);
    }
  }
  run.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

}  // namespace bb
