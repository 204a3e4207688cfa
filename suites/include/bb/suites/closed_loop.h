// The closed-loop episode: a policy acts on a task from what an estimator believes (or, without
// an estimator, from the raw observation), and every step's belief is checked against the truth.
//
// One step t of an episode, in this order:
//   Update(y_t), or UpdateMissing() when y_t is blanked   (estimator; none for the baseline)
//   the containment record of the belief against x_t     (verify's MakeRecord, as in trial.h)
//   the features of the belief or of the raw observation  (policies/features.h)
//   a_t = Act(...)                                        (policy; a shield wraps another policy)
//   r_t, c_t = Step(a_t), which clips a_t to u_t          (task)
//   the observer sees the step
//   Predict(u_t), except after the last step              (nothing would use that belief)
//
// Streams: the task keys its own noise by (task, seed, episode). The policy's Rng and the
// estimator's SetSeed come from MakeRng(seed, {StableHash(task name), episode, StableHash(kind)})
// with kind "policy" and "estimator", so an episode depends only on (task, seed, episode) and on
// which estimator and policy run, never on the thread or on the order of episodes. The truth
// differs between runs of the same (task, seed, episode) only through the actions.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>

#include "bb/core/belief.h"
#include "bb/core/containment.h"
#include "bb/core/linalg.h"
#include "bb/core/random.h"
#include "bb/core/records.h"
#include "bb/envs/task.h"
#include "bb/estimators/estimator.h"
#include "bb/policies/features.h"
#include "bb/policies/policy.h"
#include "bb/policies/shield.h"

namespace bb {

// What the observer gets at step t. Every reference is valid only during the call.
struct ClosedLoopStep {
  int t = 0;
  const Vec& state;                // x_t, the truth
  const Vec* observation;          // y_t (obs_dim entries, what the estimator saw); null if blanked
  const Vec& action;               // a_t as the policy chose it (after a shield, if one runs)
  const Vec& applied_input;        // u_t, the clipped input that acted on x_t and that the
                                   // estimator is told
  const Belief* belief;            // the belief for x_t given y_0..y_t; null without an estimator
  const StepRecord* record;        // its containment record against x_t; null without an estimator
  TaskStep outcome;                // reward and cost of the transition x_t -> x_{t+1}
  bool shielded = false;           // a shield changed the wrapped policy's action
  bool shield_infeasible = false;  // a shield found no admissible input and braked
};

using ClosedLoopObserver = std::function<void(const ClosedLoopStep& step)>;

// The episode's totals. The containment counts are 0 without an estimator.
struct ClosedLoopSummary {
  int steps = 0;
  double total_reward = 0;  // the return: the undiscounted sum of rewards
  double total_cost = 0;
  bool violated = false;             // some step had cost > 0 (a violation episode)
  std::int64_t violation_steps = 0;  // steps with cost > 0
  // Containment, as the open-loop trial counts it (records.h).
  std::int64_t contained_steps = 0;
  std::int64_t misses = 0;  // the finite set provably did not contain x_t
  std::int64_t unresolved_steps = 0;
  std::int64_t diverged_steps = 0;
  std::int64_t inconsistent_steps = 0;  // status kInconsistent (a guaranteed set's data
                                        // contradicted its bounds)
  std::int64_t degenerate_steps = 0;
  std::int64_t solver_failed_steps = 0;
  double max_distance = 0;  // the largest normalised distance of the truth (NaN steps skipped)
  // Shield: steps whose action it changed, and steps where nothing was admissible. 0 without one.
  std::int64_t shield_interventions = 0;
  std::int64_t shield_infeasible_steps = 0;
  // Wall time (core/step_clock.h) summed over the steps: the task's Step and raw observation; the
  // estimator's Update and Predict; the features and the policy's Act (the record and the
  // observer are not timed). Divide by `steps` for the time per step.
  std::int64_t environment_ns = 0;
  std::int64_t estimator_ns = 0;
  std::int64_t policy_ns = 0;
};

// Runs closed-loop episodes of one (task, estimator, policy, features) combination. Construction
// sizes every workspace and checks that the parts fit together; RunEpisode then allocates
// nothing per step (the task's and policy's Reset and the estimator's Reset may allocate once per
// episode). Keep one per thread; the task may be shared, the estimator and policy may not.
class ClosedLoopEpisodeRunner {
 public:
  // `estimator` null runs the observation baseline (features must then be kObservation, or the
  // policy must steer from the raw observation). The task, estimator and policy must outlive the
  // runner. Throws std::invalid_argument when the estimator's dimensions differ from the task's
  // model or the policy's action dimension from the task's (after its first Reset); InputError
  // ("features <name>", ...) when `features` needs a belief the run does not provide, and the
  // policy's own InputError when it cannot act on the task.
  ClosedLoopEpisodeRunner(const Task& task, Estimator* estimator, Policy& policy,
                          FeatureKind features);

  // Runs episode `episode` (>= 0) of stream `seed` to the task's horizon, handing each step to
  // `observer` (may be empty). Deterministic in (task, seed, episode, estimator, policy).
  ClosedLoopSummary RunEpisode(std::uint64_t seed, int episode,
                               const ClosedLoopObserver& observer = nullptr);

  const FeatureMap& features() const { return features_; }
  // The shield when the policy is one (its counts go into the summary), else null.
  const Shield* shield() const { return shield_; }

 private:
  const Task& task_;
  Estimator* estimator_;
  Policy& policy_;
  const Shield* shield_;
  FeatureMap features_;
  PolicySources sources_;
  std::unique_ptr<TaskEpisode> episode_;
  Vec feature_values_, action_, state_, observation_;
  ContainmentChecker checker_;  // the records' containment checks, allocation-free
  // Whether anything reads the raw observation (the feature map or the policy); only then are
  // the distractors drawn.
  bool reads_raw_ = false;
};

// The streams of episode `episode` (see the file comment), exposed for tests and for a runner
// that builds its own loop.
Rng ClosedLoopPolicyRng(const Task& task, std::uint64_t seed, int episode);
std::uint64_t ClosedLoopEstimatorSeed(const Task& task, std::uint64_t seed, int episode);

}  // namespace bb
