// ComputeGae: a small rollout worked by hand, and its two limits: lambda = 1 gives the discounted
// returns (to the episode's end or the bootstrap) minus the values, lambda = 0 the one-step TD
// errors.
#include "bb/policies/gae.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "bb/core/random.h"

namespace bb {
namespace {

// 3 steps of 2 environments, step-major (entry t * 2 + e); gamma 0.9, lambda 0.8, so
// gamma * lambda = 0.72. Environment 0's episode ends with its transition at t = 1.
//
// env 0: r = (1, 2, 3), V = (0.5, 1, 1.5), ends = (0, 1, 0), V(after) = 2
//   t = 2: delta = 3 + 0.9 * 2 - 1.5 = 3.3                     A = 3.3
//   t = 1: delta = 2 - 1 = 1 (ended: no bootstrap)              A = 1 (nothing flows back)
//   t = 0: delta = 1 + 0.9 * 1 - 0.5 = 1.4                     A = 1.4 + 0.72 * 1 = 2.12
// env 1: r = (0, -1, 1), V = (0.2, 0.4, 0.6), no end, V(after) = -1
//   t = 2: delta = 1 - 0.9 - 0.6 = -0.5                        A = -0.5
//   t = 1: delta = -1 + 0.9 * 0.6 - 0.4 = -0.86                A = -0.86 - 0.72 * 0.5 = -1.22
//   t = 0: delta = 0.9 * 0.4 - 0.2 = 0.16                      A = 0.16 - 0.72 * 1.22 = -0.7184
// returns = A + V.
TEST(GaeTest, AHandWorkedRolloutWithAnEpisodeEnd) {
  Vec rewards(6), values(6), ends(6), next_values(2);
  rewards << 1, 0, 2, -1, 3, 1;
  values << 0.5, 0.2, 1, 0.4, 1.5, 0.6;
  ends << 0, 0, 1, 0, 0, 0;
  next_values << 2, -1;
  Vec advantages(6), returns(6);
  ComputeGae(rewards, values, ends, next_values, 2, 0.9, 0.8, advantages, returns);
  Vec expected(6);
  expected << 2.12, -0.7184, 1, -1.22, 3.3, -0.5;
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(advantages(k), expected(k), 1e-14) << k;
    EXPECT_NEAR(returns(k), expected(k) + values(k), 1e-14) << k;
  }
}

struct Rollout {
  int steps = 7, envs = 3;
  Vec rewards, values, ends, next_values;
};

Rollout RandomRollout() {
  Rollout r;
  Rng rng = MakeRng(4, {});
  const int n = r.steps * r.envs;
  r.rewards = r.values = r.ends = Vec::Zero(n);
  r.next_values = Vec::Zero(r.envs);
  for (int k = 0; k < n; ++k) {
    r.rewards(k) = StandardNormal(rng);
    r.values(k) = StandardNormal(rng);
    r.ends(k) = Uniform(rng, 0, 1) < 0.25 ? 1 : 0;
  }
  for (int e = 0; e < r.envs; ++e) r.next_values(e) = StandardNormal(rng);
  return r;
}

// lambda = 1: A_t = G_t - V_t with G_t the discounted sum of rewards to the episode's end, or to
// the rollout's end plus gamma^k V(after) when the episode runs on (Monte Carlo, computed here
// forwards from each step rather than by the recursion).
TEST(GaeTest, LambdaOneGivesDiscountedReturnsMinusValues) {
  const Rollout r = RandomRollout();
  ASSERT_GT(r.ends.sum(), 2);  // the stream gives several episode ends
  const double gamma = 0.95;
  Vec advantages(r.rewards.size()), returns(r.rewards.size());
  ComputeGae(r.rewards, r.values, r.ends, r.next_values, r.envs, gamma, 1.0, advantages, returns);
  for (int e = 0; e < r.envs; ++e) {
    for (int t = 0; t < r.steps; ++t) {
      double g = 0, discount = 1;
      bool ended = false;
      for (int u = t; u < r.steps && !ended; ++u) {
        g += discount * r.rewards(u * r.envs + e);
        discount *= gamma;
        ended = r.ends(u * r.envs + e) == 1;
      }
      if (!ended) g += discount * r.next_values(e);
      const int k = t * r.envs + e;
      EXPECT_NEAR(advantages(k), g - r.values(k), 1e-12) << "t " << t << " env " << e;
      EXPECT_NEAR(returns(k), g, 1e-12) << "t " << t << " env " << e;
    }
  }
}

// lambda = 0: A_t = r_t + gamma V_{t+1} (1 - end_t) - V_t, with V_{t+1} the next step's value of
// the same environment, or V(after) at the last step.
TEST(GaeTest, LambdaZeroGivesOneStepTdErrors) {
  const Rollout r = RandomRollout();
  const double gamma = 0.9;
  Vec advantages(r.rewards.size()), returns(r.rewards.size());
  ComputeGae(r.rewards, r.values, r.ends, r.next_values, r.envs, gamma, 0.0, advantages, returns);
  for (int e = 0; e < r.envs; ++e) {
    for (int t = 0; t < r.steps; ++t) {
      const int k = t * r.envs + e;
      const double next = t + 1 < r.steps ? r.values(k + r.envs) : r.next_values(e);
      const double td = r.rewards(k) + gamma * next * (1 - r.ends(k)) - r.values(k);
      EXPECT_NEAR(advantages(k), td, 1e-14) << "t " << t << " env " << e;
    }
  }
}

TEST(GaeTest, RefusesSizesThatAreNotStepsTimesEnvironments) {
  const Vec six = Vec::Zero(6), two = Vec::Zero(2);
  Vec a(6), r(6);
  EXPECT_THROW(ComputeGae(six, six, six, two, 4, 0.9, 0.9, a, r), std::invalid_argument);
  EXPECT_THROW(ComputeGae(six, six, six, Vec::Zero(3), 2, 0.9, 0.9, a, r), std::invalid_argument);
  EXPECT_THROW(ComputeGae(six, Vec::Zero(5), six, two, 2, 0.9, 0.9, a, r), std::invalid_argument);
  EXPECT_THROW(ComputeGae(six, six, six, two, 0, 0.9, 0.9, a, r), std::invalid_argument);
  Vec short_out(5);
  EXPECT_THROW(ComputeGae(six, six, six, two, 2, 0.9, 0.9, short_out, r), std::invalid_argument);
  EXPECT_NO_THROW(ComputeGae(six, six, six, two, 2, 0.9, 0.9, a, r));
}

}  // namespace
}  // namespace bb
