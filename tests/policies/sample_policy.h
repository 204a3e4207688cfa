// A policy file made in memory for the policy-file and learned-policy tests: the actor-critic of a
// planar point behind a set-membership estimator (set features [c, sqrt(diag P)] of a 2-D state,
// so 4 features and an input of 6), with random weights, biases and log_std (training leaves
// none of them at its initial value) and normaliser statistics from a few batches.
#pragma once

#include "bb/core/random.h"
#include "bb/policies/actor_critic.h"
#include "bb/policies/policy_file.h"
#include "support/random_matrices.h"

namespace bb::testing {

inline PolicyFile SamplePolicyFile(std::uint64_t seed = 1) {
  PolicyFile f;
  f.hidden = {5, 3};
  f.feature_dim = 4;
  f.input_dim = LearnedInputDim(f.feature_dim);
  f.action_dim = 2;
  f.features = FeatureKind::kSet;
  f.estimator = "sm-ellipsoid";
  f.estimator_params = {{"tolerance", "1e-09"}};
  f.task = "mountain-hike";
  f.task_params = {{"horizon", "30"}};
  f.noise = "boundary";
  f.noise_params = {};
  Rng rng = MakeRng(seed, {StableHash("sample-policy")});
  const ActorCritic agent = f.MakeAgent();
  f.params = 0.6 * RandomGaussian(rng, agent.param_count(), 1).col(0);
  f.params.segment(agent.log_std_offset(), agent.action_dim()) << -0.7, 0.3;
  RunningNormalizer norm(f.input_dim, 5);
  for (int batch = 0; batch < 3; ++batch) {
    Mat x = RandomGaussian(rng, f.input_dim, 4);
    x.array() = 2 * x.array() + 1;
    norm.Update(x);
  }
  f.normalizer = norm;
  f.seed = 9007199254740991;  // the largest seed the command line accepts
  f.steps = 123456;
  f.updates = 60;
  f.wall_seconds = 12.375;
  f.ppo_params = {{"num_steps", "2048"}, {"learning_rate", "0.0003"}};
  f.beliefbench_version = "0.1.0";
  f.git_commit = "abcdef123456";
  return f;
}

}  // namespace bb::testing
