// PPO training of a policy that acts on an estimator's belief (or on the raw observation): the
// SBRL controller of Wei et al. (2023), trained as its appendix C describes (PPO with GAE), with
// CleanRL's ppo_continuous_action.py as the reference implementation of every detail.
//
// One iteration: a rollout of num_steps steps of each of num_envs BeliefEnvs (actions sampled
// from the Gaussian policy, inputs normalised with running statistics updated as they arrive,
// rewards scaled by the running std of the discounted return, a truncated episode's last reward
// bootstrapped with gamma V(s_T)), GAE, then update_epochs passes of minibatch Adam steps on the
// clipped PPO loss with gradient-norm clipping.
//
// Deterministic: the whole run is a function of the setup and the seed (one thread; the streams:
// episodes of the training seed MakeRng(seed, {"ppo-episodes"})(), actions, initial weights and
// minibatch order each their own). No wall-clock value enters a decision.
#pragma once

#include <cstdint>
#include <deque>
#include <limits>
#include <memory>
#include <vector>

#include "bb/envs/task.h"
#include "bb/estimators/registry.h"
#include "bb/policies/actor_critic.h"
#include "bb/policies/adam.h"
#include "bb/policies/policy_file.h"
#include "bb/policies/ppo_config.h"
#include "bb/policies/ppo_loss.h"
#include "bb/policies/running_normalizer.h"
#include "bb/suites/belief_env.h"
#include "bb/suites/suite.h"

namespace bb {

struct PpoTrainingSetup {
  TaskEntry task;
  EstimatorEntry estimator;  // type kNoEstimator: the observation baseline
  RawParams ppo;
  std::uint64_t seed = 0;
  std::int64_t steps = 0;       // env steps; rounded down to whole rollouts (at least one)
  std::int64_t eval_every = 0;  // env steps between deterministic evaluations (0: none)
  int eval_episodes = 10;
};

// One row of the learning curve, after each iteration.
struct LearningCurveRow {
  std::int64_t steps = 0;
  double wall_seconds = 0;
  // Over the last (up to) 20 finished training episodes; NaN before the first ends.
  double mean_return = std::numeric_limits<double>::quiet_NaN();
  double mean_cost = std::numeric_limits<double>::quiet_NaN();
  std::int64_t episodes = 0;  // finished so far
  // The last epoch's means over its minibatches.
  double policy_loss = 0, value_loss = 0, entropy = 0, approx_kl = 0, clip_fraction = 0;
  double explained_variance = 0;
  double learning_rate = 0;
  // The deterministic evaluation after this iteration, NaN when none ran.
  double eval_return = std::numeric_limits<double>::quiet_NaN();
  double eval_cost = std::numeric_limits<double>::quiet_NaN();
};

// Where training time goes, summed over the run (steady_clock).
struct PpoTimeSplit {
  std::int64_t environment_ns = 0;
  std::int64_t estimator_ns = 0;
  std::int64_t policy_ns = 0;  // normalisation, forward passes, sampling during rollouts
  std::int64_t update_ns = 0;  // GAE and the minibatch epochs
  std::int64_t eval_ns = 0;
  double update_flops = 0;  // floating-point operations of the networks in the epochs (2 per
                            // multiply-add of the forward and backward products)
};

class PpoTrainer {
 public:
  // Builds the task, the num_envs estimators and the networks. InputError naming the entry or
  // "ppo: <name>" for any bad name or value, and for steps below one rollout.
  PpoTrainer(const PpoTrainingSetup& setup, const Registry& registry = BuiltinRegistry());
  ~PpoTrainer();

  const PpoConfig& config() const { return config_; }
  const Task& task() const { return *task_; }
  std::int64_t total_updates() const { return total_updates_; }
  std::int64_t updates_done() const { return updates_done_; }
  std::int64_t steps_done() const;
  std::int64_t total_steps() const;
  bool finished() const { return updates_done_ >= total_updates_; }

  // One rollout and update (and an evaluation when one is due); returns its curve row, which is
  // also appended to curve(). std::logic_error after the last.
  const LearningCurveRow& Iterate();
  const std::vector<LearningCurveRow>& curve() const { return curve_; }
  const PpoTimeSplit& time_split() const;

  // The policy as it stands, as a policy file (partial when not finished()).
  PolicyFile Snapshot() const;

  // Mean return and cost of `episodes` deterministic episodes of the current policy on stream
  // `seed`, through the closed-loop runner.
  std::pair<double, double> Evaluate(std::uint64_t seed, int episodes) const;

 private:
  void Rollout();
  void Update(double learning_rate, LearningCurveRow& row);

  const Registry& registry_;
  PpoTrainingSetup setup_;
  // Declared before config_, which the constructor's initialiser list parses into it.
  RawParams canonical_ppo_;
  PpoConfig config_;
  std::unique_ptr<Task> task_;
  FeatureKind features_ = FeatureKind::kObservation;
  std::vector<std::unique_ptr<BeliefEnv>> envs_;
  ActorCritic agent_;
  Vec params_, grad_;
  Adam adam_;
  RunningNormalizer obs_norm_, return_norm_;
  std::int64_t total_updates_ = 0, updates_done_ = 0;
  std::uint64_t episode_seed_ = 0, eval_seed_ = 0;
  int next_episode_ = 0;
  Rng action_rng_, shuffle_rng_;
  // The rollout, step-major (column t E + e).
  Mat inputs_, actions_;
  Vec log_probs_, rewards_, values_, ends_, advantages_, returns_, next_values_;
  Vec env_returns_, env_costs_, discounted_;      // per env: the running episode's sums
  std::deque<std::pair<double, double>> recent_;  // the last finished episodes' return, cost
  std::int64_t finished_episodes_ = 0;
  // Workspaces.
  Mlp::Workspace actor_ws_, critic_ws_, single_ws_;
  PpoLossWorkspace loss_ws_;
  Mat step_inputs_, single_input_, mb_inputs_, mb_actions_;
  Mat return_sample_ = Mat::Zero(1, 1);
  Vec mb_log_probs_, mb_advantages_, mb_returns_, mb_values_, step_log_probs_, noise_;
  std::vector<int> order_;
  std::vector<LearningCurveRow> curve_;
  mutable PpoTimeSplit split_;
  double start_seconds_ = 0;
};

// The training seed's derived streams, exposed so that docs and tests can name them.
std::uint64_t PpoEvaluationSeed(std::uint64_t seed);

}  // namespace bb
