// The PPO loss's analytic gradient against central finite differences, for every parameter
// block (each layer's weights and biases of the actor and the critic, and log_std) and for each
// term of the loss alone (surrogate, value with and without clipping, entropy), on minibatches
// whose ratios and value steps lie away from the clip kinks, and on ones where clipping is active.
#include <gtest/gtest.h>

#include <cmath>

#include "bb/core/random.h"
#include "bb/policies/actor_critic.h"
#include "bb/policies/ppo_loss.h"

namespace bb {
namespace {

struct Batch {
  Mat inputs, actions;
  Vec old_log_prob, advantages, returns, old_values;
  PpoMinibatch View() const {
    return {inputs, actions, old_log_prob, advantages, returns, old_values};
  }
};

// A minibatch near the current policy: old log-probabilities within +-spread of the new ones
// (ratios in [e^-spread, e^spread]), old values within +-value_spread of the new values.
Batch MakeBatch(const ActorCritic& agent, const Vec& params, int b, double spread,
                double value_spread, Rng& rng) {
  Batch batch;
  batch.inputs = Mat::Zero(agent.input_dim(), b);
  for (int j = 0; j < b; ++j) {
    for (int i = 0; i < agent.input_dim(); ++i) batch.inputs(i, j) = StandardNormal(rng);
  }
  Mlp::Workspace actor(agent.actor(), b), critic(agent.critic(), b);
  agent.actor().Forward(params.data() + agent.actor_offset(), batch.inputs, actor);
  agent.critic().Forward(params.data() + agent.critic_offset(), batch.inputs, critic);
  const Vec log_std = params.segment(agent.log_std_offset(), agent.action_dim());
  batch.actions = actor.output.leftCols(b);
  for (int j = 0; j < b; ++j) {
    for (int i = 0; i < agent.action_dim(); ++i) {
      batch.actions(i, j) += std::exp(log_std(i)) * StandardNormal(rng);
    }
  }
  Vec log_prob(b);
  ActorCritic::LogProb(batch.actions, actor.output.leftCols(b), log_std, log_prob);
  batch.old_log_prob = log_prob;
  batch.advantages = Vec(b);
  batch.returns = Vec(b);
  batch.old_values = Vec(b);
  for (int j = 0; j < b; ++j) {
    batch.old_log_prob(j) += Uniform(rng, -spread, spread);
    batch.advantages(j) = StandardNormal(rng);
    batch.old_values(j) = critic.output(0, j) + Uniform(rng, -value_spread, value_spread);
    batch.returns(j) = critic.output(0, j) + StandardNormal(rng);
  }
  return batch;
}

double Loss(const ActorCritic& agent, const Vec& params, const Batch& batch,
            const PpoCoefficients& c) {
  PpoLossWorkspace ws(agent, static_cast<int>(batch.inputs.cols()));
  Vec grad(agent.param_count());
  return PpoLossAndGradient(agent, params.data(), batch.View(), c, ws, grad.data()).total;
}

// Every entry of the analytic gradient against (L(p + h e_k) - L(p - h e_k)) / 2h. The loss is
// a smooth function away from the kinks, so the central difference's error is O(h^2 |L'''|) plus
// round-off O(eps |L| / h): with h = 1e-6 both stay below 1e-7 for losses of order 1, and the
// tolerance 1e-6 (relative to max(1, |g|)) leaves a factor 10.
void ExpectGradientMatches(const ActorCritic& agent, const Vec& params, const Batch& batch,
                           const PpoCoefficients& c) {
  PpoLossWorkspace ws(agent, static_cast<int>(batch.inputs.cols()));
  Vec grad(agent.param_count());
  PpoLossAndGradient(agent, params.data(), batch.View(), c, ws, grad.data());
  constexpr double kStep = 1e-6;
  constexpr double kTolerance = 1e-6;
  double largest = 0;
  for (int k = 0; k < agent.param_count(); ++k) {
    Vec plus = params, minus = params;
    plus(k) += kStep;
    minus(k) -= kStep;
    const double numeric =
        (Loss(agent, plus, batch, c) - Loss(agent, minus, batch, c)) / (2 * kStep);
    const double error = std::abs(numeric - grad(k)) / std::max(1.0, std::abs(grad(k)));
    largest = std::max(largest, std::abs(grad(k)));
    ASSERT_LT(error, kTolerance) << "parameter " << k << " (actor " << agent.actor_offset()
                                 << ", critic " << agent.critic_offset() << ", log_std "
                                 << agent.log_std_offset() << "): analytic " << grad(k)
                                 << ", numeric " << numeric;
  }
  EXPECT_GT(largest, 1e-4) << "the gradient is (nearly) zero: the check would pass trivially";
}

class PpoGradientTest : public ::testing::Test {
 protected:
  PpoGradientTest() : agent_(5, 2, {7, 6}), rng_(MakeRng(11, {1})) {
    agent_.Init(params_, -0.3, rng_);
    // Larger output weights than the 0.01 / 1 gains, so every block's gradient is sizeable.
    for (Eigen::Index k = 0; k < params_.size(); ++k) params_(k) += 0.3 * StandardNormal(rng_);
  }
  ActorCritic agent_;
  Rng rng_;
  Vec params_;
};

TEST_F(PpoGradientTest, SurrogateAloneInsideTheClipRange) {
  const Batch batch = MakeBatch(agent_, params_, 16, 0.1, 0.05, rng_);
  PpoCoefficients c;
  c.vf_coef = 0;
  c.ent_coef = 0;
  ExpectGradientMatches(agent_, params_, batch, c);
}

TEST_F(PpoGradientTest, SurrogateWithClippedRatios) {
  // Ratios in [e^-1, e], many outside [0.8, 1.2]; a sample sits on a kink with probability 0.
  const Batch batch = MakeBatch(agent_, params_, 16, 1.0, 0.05, rng_);
  PpoCoefficients c;
  c.vf_coef = 0;
  PpoLossWorkspace ws(agent_, 16);
  Vec grad(agent_.param_count());
  const PpoLoss loss = PpoLossAndGradient(agent_, params_.data(), batch.View(), c, ws, grad.data());
  EXPECT_GT(loss.clip_fraction, 0.2);
  ExpectGradientMatches(agent_, params_, batch, c);
}

TEST_F(PpoGradientTest, ValueAloneUnclippedAndClipped) {
  PpoCoefficients c;
  c.ent_coef = 0;
  c.vf_coef = 0.7;
  Batch batch = MakeBatch(agent_, params_, 16, 0.0, 0.5, rng_);
  batch.advantages.setZero();  // no surrogate term
  c.norm_adv = false;
  c.clip_vloss = false;
  ExpectGradientMatches(agent_, params_, batch, c);
  c.clip_vloss = true;  // value steps up to 0.5 against a clip of 0.2: both branches occur
  ExpectGradientMatches(agent_, params_, batch, c);
}

TEST_F(PpoGradientTest, EntropyAlone) {
  Batch batch = MakeBatch(agent_, params_, 8, 0.0, 0.0, rng_);
  batch.advantages.setZero();
  PpoCoefficients c;
  c.norm_adv = false;
  c.vf_coef = 0;
  c.ent_coef = 0.3;
  PpoLossWorkspace ws(agent_, 8);
  Vec grad(agent_.param_count());
  PpoLossAndGradient(agent_, params_.data(), batch.View(), c, ws, grad.data());
  // Only log_std moves the entropy: d(-0.3 H)/d log_std_i = -0.3.
  EXPECT_EQ(grad.head(agent_.log_std_offset()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_DOUBLE_EQ(grad(agent_.log_std_offset()), -0.3);
  ExpectGradientMatches(agent_, params_, batch, c);
}

TEST_F(PpoGradientTest, TheWholeLossWithDefaults) {
  const Batch batch = MakeBatch(agent_, params_, 32, 0.4, 0.4, rng_);
  PpoCoefficients c;
  c.ent_coef = 0.01;
  ExpectGradientMatches(agent_, params_, batch, c);
}

TEST(PpoLossTest, EntropyAndLogProbOfAKnownGaussian) {
  // N(0, diag(e^{2 s})): log p(0) = -sum s - k/2 log 2 pi; H = sum s + k/2 (1 + log 2 pi).
  Vec log_std(2);
  log_std << 0.5, -1.0;
  Mat a = Mat::Zero(2, 1), mean = Mat::Zero(2, 1);
  Vec out(1);
  ActorCritic::LogProb(a, mean, log_std, out);
  const double log2pi = std::log(2 * M_PI);
  EXPECT_NEAR(out(0), 0.5 - log2pi, 1e-14);
  EXPECT_NEAR(ActorCritic::Entropy(log_std), -0.5 + 1 + log2pi, 1e-14);
}

}  // namespace
}  // namespace bb
