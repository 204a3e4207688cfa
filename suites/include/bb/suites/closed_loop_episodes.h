// Many episodes of one closed-loop combination (task, estimator or none, policy) on a thread pool,
// with each episode's text handed back in episode order: the engine of `beliefbench simulate`.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "bb/envs/task.h"
#include "bb/suites/closed_loop.h"
#include "bb/suites/closed_loop_stats.h"
#include "bb/suites/suite.h"

namespace bb {

struct ClosedLoopRunOptions {
  std::uint64_t seed = 0;
  int episodes = 1;  // episodes 0 .. episodes - 1 of stream `seed`
  int threads = 1;   // workers (at least 1, at most one per episode)
  // Called after each episode with the number finished and the total, from the workers,
  // concurrently; empty: none.
  std::function<void(std::int64_t done, std::int64_t total)> on_progress = nullptr;
  // Polled before each episode and every kStopPollSteps steps of one; once it returns true the
  // workers stop and RunClosedLoopEpisodes throws Interrupted (interrupted.h). Empty: never.
  std::function<bool()> stop_requested = nullptr;
};

// Appends step `step` of episode `episode` to that episode's text. Called on the worker that runs
// the episode, concurrently for different episodes.
using ClosedLoopStepFormatter =
    std::function<void(int episode, const ClosedLoopStep& step, std::string& text)>;
// Receives each episode's text once the episode and every one before it are done, on the calling
// thread, in episode order.
using ClosedLoopEpisodeSink = std::function<void(int episode, const std::string& text)>;

struct ClosedLoopRun {
  ClosedLoopAccumulator stats;  // every episode, merged in episode order
  int threads = 1;              // workers used
  double wall_seconds = 0;
};

// The worker count for `threads` requested and `episodes`: at least 1, at most one per episode.
int ClosedLoopThreads(int threads, int episodes);

// Runs the episodes of `estimator` and `policy` on `task` (shared by the workers; each builds its
// own parts with MakeClosedLoopParts and keeps one ClosedLoopEpisodeRunner). Episodes run in
// consecutive blocks of RunBlockItems(threads): each episode's text and one-episode accumulator
// are kept until its block is done, then merged and handed to `sink` in episode order and
// dropped, so memory holds one block of episodes whatever their number, and the text and every
// figure but the timings are identical for any thread count. InputError as MakeClosedLoopParts
// for parts that do not fit (build them once first to report it before any output is opened);
// the first exception of a worker otherwise, after the workers have stopped.
ClosedLoopRun RunClosedLoopEpisodes(const Task& task, const EstimatorEntry& estimator,
                                    const PolicyEntry& policy, const ClosedLoopRunOptions& options,
                                    const ClosedLoopStepFormatter& formatter,
                                    const ClosedLoopEpisodeSink& sink);

}  // namespace bb
