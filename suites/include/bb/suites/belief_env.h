// A closed-loop task seen step by step as a learning environment: the observation is the learned
// policy's input (learned_input.h) built from an estimator's belief, or from the raw observation
// without an estimator. PPO steps several of them together; an episode here is the same episode
// ClosedLoopEpisodeRunner runs (the same streams for a given task, seed and episode, the same
// order of Update, features, action, Step and Predict), so a policy trained here meets in
// evaluation exactly the inputs it was trained on.
//
// Reset and Step perform no allocation beyond the task's and the estimator's own per-episode
// Reset.
#pragma once

#include <cstdint>
#include <memory>

#include "bb/core/linalg.h"
#include "bb/envs/task.h"
#include "bb/estimators/estimator.h"
#include "bb/policies/features.h"

namespace bb {

struct BeliefEnvStep {
  double reward = 0;
  double cost = 0;
  bool done = false;  // the horizon was reached (every episode ends this way: a truncation)
};

class BeliefEnv {
 public:
  // `estimator` null: the observation map on the raw observation. The features follow the
  // estimator's belief form (`features`); see ClosedLoopParts. The task must outlive the env.
  BeliefEnv(const Task& task, std::unique_ptr<Estimator> estimator, FeatureKind features);

  int input_dim() const { return static_cast<int>(input_.size()); }
  FeatureKind features() const { return map_.kind(); }
  int feature_dim() const { return map_.dim(); }

  // Starts episode `episode` of stream `seed` and writes the input for its first step.
  void Reset(std::uint64_t seed, int episode);
  // Acts, then brings the belief to the next step and writes its input. After the last step
  // (done) input() is the final state's, for the value bootstrap of the truncated episode.
  BeliefEnvStep Step(const VecRef& action);
  const Vec& input() const { return input_; }

  // steady_clock time spent in the task (Reset, Step, raw observations) and in the estimator
  // since construction.
  std::int64_t environment_ns() const { return environment_ns_; }
  std::int64_t estimator_ns() const { return estimator_ns_; }

 private:
  void Observe();  // the update with y_t (or the missing update), the features and the input

  const Task& task_;
  std::unique_ptr<Estimator> estimator_;
  FeatureMap map_;
  std::unique_ptr<TaskEpisode> episode_;
  Vec features_, input_;
  std::int64_t environment_ns_ = 0;
  std::int64_t estimator_ns_ = 0;
};

}  // namespace bb
