// A closed-loop cell's statistics over its episodes: the return, the safety cost, the shield's
// work, the time split, and the containment of the belief along the loop.
#pragma once

#include <cstdint>
#include <string>

#include "bb/core/records.h"
#include "bb/core/serialize_fields.h"
#include "bb/suites/closed_loop.h"
#include "bb/verify/summarize.h"

namespace bb {

// Confidence of the interval of the mean return.
inline constexpr double kReturnConfidence = 0.95;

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

  // An accumulator of one episode as the figures of episode `episode`: its return, cost,
  // violation steps and shield interventions, and (with an estimator) its containment figures
  // (CellAccumulator::AsTrial).
  TrialFigures AsEpisode(std::int64_t episode, bool has_estimator) const;

  // Every member, for Boost.Serialization (see CellAccumulator::serialize).
  template <typename Archive>
  void serialize(Archive& archive, unsigned /*version*/) {
    SerializeFields(archive, episodes_, steps_, return_mean_, return_m2_, cost_sum_,
                    violation_episodes_, violation_steps_, shield_interventions_,
                    shield_infeasible_, environment_ns_, estimator_ns_, policy_ns_, containment_);
  }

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
