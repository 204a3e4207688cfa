// A closed-loop cell's statistics over its episodes: the return, the safety cost, the shield's
// work, the time split, and the containment of the belief along the loop.
#pragma once

#include <cstdint>
#include <string>

#include "bb/core/records.h"
#include "bb/suites/closed_loop.h"
#include "bb/verify/summarize.h"

namespace bb {

// Confidence of the interval of the mean return.
inline constexpr double kReturnConfidence = 0.95;

// One closed-loop cell: task x noise x estimator x policy, over its episodes.
struct ClosedLoopCellSummary {
  std::string task;       // suite label of the task entry
  std::string noise;      // noise generator name
  std::string estimator;  // suite label of the estimator entry ("observation" for none)
  std::string policy;     // suite label of the policy entry
  bool has_estimator = true;

  std::int64_t episodes = 0;
  std::int64_t steps = 0;  // in total
  // The return (undiscounted sum of rewards per episode): mean, sample standard deviation (0 for
  // one episode) and the Student-t interval of the mean at kReturnConfidence (the mean itself
  // for one episode).
  double return_mean = 0;
  double return_std = 0;
  double return_ci_low = 0;
  double return_ci_high = 0;
  double cost_mean = 0;                   // safety cost per episode
  std::int64_t violation_episodes = 0;    // episodes with any step of positive cost
  std::int64_t violation_steps = 0;       // steps of positive cost, over all episodes
  std::int64_t shield_interventions = 0;  // steps whose action a shield changed
  std::int64_t shield_infeasible_steps = 0;
  // Mean wall time per step of each part (ClosedLoopSummary's split).
  double environment_ns = 0;
  double estimator_ns = 0;
  double policy_ns = 0;
  // The belief's containment along the loop, as an open-loop cell reports it (scenario = task);
  // its counts are 0 and its verdict true without an estimator.
  CellSummary containment;
};

// Accumulates one cell's episodes. As with CellAccumulator, AddEpisode in episode order and
// Merge-ing single-episode accumulators in that order give bit-identical results, so a threaded
// runner's figures do not depend on the thread count.
class ClosedLoopAccumulator {
 public:
  // One episode: its totals, and the containment records of its steps (a CellAccumulator of
  // that one episode, empty without an estimator).
  void AddEpisode(const ClosedLoopSummary& episode, const CellAccumulator& containment);
  void Merge(const ClosedLoopAccumulator& other);
  std::int64_t episodes() const { return episodes_; }

  // `labels` names the cell's containment part (scenario = the task's label).
  ClosedLoopCellSummary Finish(const CellLabels& labels, const std::string& policy,
                               bool has_estimator) const;

 private:
  std::int64_t episodes_ = 0;
  std::int64_t steps_ = 0;
  // The return's mean and sum of squared deviations, merged with Chan et al.'s pairwise update
  // (exact for one episode at a time, and numerically stable where sum and sum of squares are not).
  double return_mean_ = 0;
  double return_m2_ = 0;
  double cost_sum_ = 0;
  std::int64_t violation_episodes_ = 0;
  std::int64_t violation_steps_ = 0;
  std::int64_t shield_interventions_ = 0;
  std::int64_t shield_infeasible_ = 0;
  std::int64_t environment_ns_ = 0;
  std::int64_t estimator_ns_ = 0;
  std::int64_t policy_ns_ = 0;
  CellAccumulator containment_;
};

// Runs episode `episode` of `seed` on `runner` and returns it as a one-episode accumulator, its
// containment records fed step by step (O(1) memory per step); `observer` (may be empty) sees
// each step too.
ClosedLoopAccumulator RunAccumulatedEpisode(ClosedLoopEpisodeRunner& runner, std::uint64_t seed,
                                            int episode,
                                            const ClosedLoopObserver& observer = nullptr);

}  // namespace bb
