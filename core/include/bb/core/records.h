// Typed records of what a run did, and the per-cell summary computed from them. Everything the
// reports show is derived from these (nothing is recomputed or re-measured in reports/).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bb/core/belief.h"
#include "bb/core/step_status.h"

namespace bb {

// One step t of one trial, after the update with y_t.
struct StepRecord {
  int t = 0;
  // Worst of the predict into t and the update at t; kDiverged when the belief is not finite.
  StepStatus status = StepStatus::kOk;
  double trace = 0;       // tr P of the belief set
  double distance = 0;    // normalised distance of the truth (NaN without truth or when undefined)
  bool contained = true;  // the verdict is kContained (containment.h); true without truth; false
                          // for a diverged belief
  bool unresolved = false;       // the verdict is kUnresolved (contained is then false)
  double squared_error = 0;      // |center - x|^2 (NaN without truth)
  std::int64_t nanoseconds = 0;  // wall time of predict + update for this step
};

// Where a cell first failed: the first step (lowest trial, then lowest t) that broke its promise.
struct MissLocation {
  std::int64_t trial = 0;  // 0-based trial index within the cell, in the accumulator's trial order
  int t = 0;               // the step
  double distance = 0;     // the truth's normalised distance there (NaN when undefined)
  // "miss" (the set did not contain the truth), "inconsistent" (a guaranteed estimator declared
  // data impossible that respect the bounds), "unresolved" (the check could not decide, see
  // containment.h) or "diverged" (the belief was not finite).
  std::string reason;
};

// A cell: one scenario x noise x estimator, over all its trials.
struct CellSummary {
  std::string scenario;   // suite label of the scenario entry
  std::string noise;      // noise generator name
  std::string estimator;  // suite label of the estimator entry
  Guarantee guarantee = Guarantee::kGuaranteed;
  double level = 1.0;

  std::int64_t trials = 0;
  std::int64_t steps = 0;   // in total, over all trials (written as total_steps in the files)
  std::int64_t misses = 0;  // steps whose finite set provably did not contain the truth
  // contained steps / steps: unresolved and diverged steps count as not contained.
  double containment_rate = 1.0;
  double ci_low = 0.0;  // Clopper-Pearson 95 % interval of the containment rate
  double ci_high = 1.0;
  double max_distance = 0;
  double mean_trace = 0;
  double max_trace = 0;
  double rmse = 0;  // sqrt(mean |center - x|^2) over the steps with a truth and a finite belief
  std::int64_t inconsistent_steps = 0;
  std::int64_t degenerate_steps = 0;
  std::int64_t solver_failed_steps = 0;
  std::int64_t diverged_steps = 0;    // beliefs that were not finite
  std::int64_t unresolved_steps = 0;  // steps whose containment the check could not decide
  double ns_median = 0;  // per-step wall time, from a bounded histogram (relative error < 0.4 %)
  double ns_p99 = 0;
  // Guaranteed: no miss, and no inconsistent, unresolved or diverged step. Confidence at level p:
  // p is not above the interval's upper end (unresolved and diverged steps count as misses there).
  bool guarantee_held = true;
  // The first miss; for a cell without one whose verdict still failed (a guaranteed cell with an
  // inconsistent, unresolved or diverged step; a confidence cell with an unresolved or diverged
  // step), the first such step. Empty when there is none of these.
  std::optional<MissLocation> first_miss;
};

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

}  // namespace bb
