// The no-allocation contracts of PPO's inner loop: the MLP's passes, the loss and its gradient,
// Adam, the gradient clipping, the running normaliser and GAE allocate nothing once their
// workspaces exist (the trainer calls them thousands of times per update).
#include <gtest/gtest.h>

#include <cmath>

#include "bb/core/random.h"
#include "bb/policies/actor_critic.h"
#include "bb/policies/adam.h"
#include "bb/policies/gae.h"
#include "bb/policies/mlp.h"
#include "bb/policies/ppo_loss.h"
#include "bb/policies/running_normalizer.h"
#include "support/alloc_counter.h"
#include "support/random_matrices.h"

namespace bb {
namespace {

using testing::AllocationScope;
using testing::RandomGaussian;

TEST(PpoAllocTest, MlpForwardAndBackward) {
  const Mlp mlp(6, {16, 16}, 2);
  Rng rng = MakeRng(1, {});
  const Vec params = 0.3 * RandomGaussian(rng, mlp.param_count(), 1).col(0);
  Mlp::Workspace ws(mlp, 32);
  const Mat x = RandomGaussian(rng, 6, 32);
  const Mat d_output = RandomGaussian(rng, 2, 32);
  Vec grad = Vec::Zero(mlp.param_count());
  Mat d_input = Mat::Zero(6, 32);
  Eigen::Ref<Mat> d_input_ref(d_input);
  AllocationScope scope;
  for (int k = 0; k < 5; ++k) {
    mlp.Forward(params.data(), x, ws);
    mlp.Backward(params.data(), x, d_output, ws, grad.data(), &d_input_ref);
    // A smaller batch in the same workspace, as the last minibatch of a rollout could be.
    mlp.Forward(params.data(), x.leftCols(7), ws);
    mlp.Backward(params.data(), x.leftCols(7), d_output.leftCols(7), ws, grad.data());
  }
  EXPECT_EQ(scope.count(), 0);
}

TEST(PpoAllocTest, LossAndGradient) {
  const ActorCritic agent(6, 2, {8, 8});
  Rng rng = MakeRng(2, {});
  Vec params;
  agent.Init(params, -0.5, rng);
  const int b = 16;
  const Mat inputs = RandomGaussian(rng, 6, b), actions = RandomGaussian(rng, 2, b);
  const Vec old_log_prob = -2 * Vec::Ones(b) + 0.1 * RandomGaussian(rng, b, 1).col(0);
  const Vec advantages = RandomGaussian(rng, b, 1).col(0);
  const Vec returns = RandomGaussian(rng, b, 1).col(0);
  const Vec old_values = RandomGaussian(rng, b, 1).col(0);
  const PpoMinibatch batch{inputs, actions, old_log_prob, advantages, returns, old_values};
  PpoLossWorkspace ws(agent, b);
  Vec grad = Vec::Zero(agent.param_count());
  const PpoCoefficients coefficients;
  PpoLossAndGradient(agent, params.data(), batch, coefficients, ws, grad.data());
  AllocationScope scope;
  double total = 0;
  for (int k = 0; k < 5; ++k) {
    total += PpoLossAndGradient(agent, params.data(), batch, coefficients, ws, grad.data()).total;
  }
  EXPECT_EQ(scope.count(), 0);
  EXPECT_TRUE(std::isfinite(total));
}

TEST(PpoAllocTest, AdamClippingNormaliserAndGae) {
  Rng rng = MakeRng(3, {});
  Vec params = RandomGaussian(rng, 50, 1).col(0);
  Vec grad = RandomGaussian(rng, 50, 1).col(0);
  Adam adam(50);
  RunningNormalizer norm(4, 10);
  const Mat batch = RandomGaussian(rng, 4, 3);
  Vec normalized(4);
  const Vec rewards = RandomGaussian(rng, 12, 1).col(0), values = RandomGaussian(rng, 12, 1).col(0);
  const Vec ends = Vec::Zero(12), next_values = Vec::Zero(3);
  Vec advantages(12), returns(12);
  AllocationScope scope;
  for (int k = 0; k < 5; ++k) {
    ClipGradientNorm(grad, 0.5);
    adam.Step(params, grad, 1e-3);
    norm.Update(batch);
    norm.Normalize(batch.col(0), normalized);
    ComputeGae(rewards, values, ends, next_values, 3, 0.99, 0.95, advantages, returns);
  }
  EXPECT_EQ(scope.count(), 0);
  EXPECT_EQ(adam.steps(), 5);
}

}  // namespace
}  // namespace bb
