// Adam against two steps worked by hand from torch.optim.Adam's formulas, and the gradient-norm
// clipping of torch.nn.utils.clip_grad_norm_.
#include "bb/policies/adam.h"

#include <gtest/gtest.h>

#include <cmath>

namespace bb {
namespace {

// torch.optim.Adam (no weight decay, no amsgrad), step t:
//   m_t = beta1 m + (1 - beta1) g            v_t = beta2 v + (1 - beta2) g^2
//   p  -= lr / (1 - beta1^t) * m_t / (sqrt(v_t) / sqrt(1 - beta2^t) + eps)
// with beta1 = 0.9, beta2 = 0.999, eps = 1e-5 (CleanRL's), lr = 0.1, p0 = (1, -2),
// g1 = (0.5, -1), g2 = (-0.25, 2).
TEST(AdamTest, TwoStepsAsTorchComputesThem) {
  Adam adam(2);
  Vec p(2);
  p << 1, -2;
  Vec g(2);

  // Step 1: m1 = 0.1 g1 = (0.05, -0.1); v1 = 0.001 g1^2 = (0.00025, 0.001);
  // 1 - beta1 = 0.1, 1 - beta2 = 0.001, so the step is 0.1 / 0.1 = 1 and
  // sqrt(v1) / sqrt(0.001) = (0.5, 1): p1 = (1 - 0.05 / (0.5 + 1e-5), -2 + 0.1 / (1 + 1e-5)).
  g << 0.5, -1;
  adam.Step(p, g, 0.1);
  const double p1_0 = 1 - 0.05 / (0.5 + 1e-5);  // 0.900001999960...
  const double p1_1 = -2 + 0.1 / (1 + 1e-5);    // -1.900000999990...
  EXPECT_NEAR(p(0), p1_0, 1e-14);
  EXPECT_NEAR(p(1), p1_1, 1e-14);

  // Step 2: m2 = 0.9 m1 + 0.1 g2 = (0.045 - 0.025, -0.09 + 0.2) = (0.02, 0.11);
  // v2 = 0.999 v1 + 0.001 g2^2 = (0.00024975 + 0.0000625, 0.000999 + 0.004) = (0.00031225,
  // 0.004999); 1 - 0.9^2 = 0.19, 1 - 0.999^2 = 0.001999.
  g << -0.25, 2;
  adam.Step(p, g, 0.1);
  const double p2_0 = p1_0 - 0.1 / 0.19 * 0.02 / (std::sqrt(0.00031225 / 0.001999) + 1e-5);
  const double p2_1 = p1_1 - 0.1 / 0.19 * 0.11 / (std::sqrt(0.004999 / 0.001999) + 1e-5);
  // The decimal constants above are rounded once; Adam's 1 - beta^t and its products several
  // times: a few ulps of the O(1) values apart, 1e-12 is a wide margin and far below any wrong
  // term (a missing bias correction moves p2 by more than 0.01).
  EXPECT_NEAR(p(0), p2_0, 1e-12);  // 0.873368969863...
  EXPECT_NEAR(p(1), p2_1, 1e-12);  // -1.936611121185...
  EXPECT_EQ(adam.steps(), 2);
}

TEST(AdamTest, EpsilonAndBetasAreTheGivenOnes) {
  // One step with beta1 = 0.5, beta2 = 0.75, eps = 0.5 on g = 2: m1 = 1, v1 = 1, the bias
  // corrections 0.5 and 0.25 give a step of lr / 0.5 * 1 / (1 / 0.5 + 0.5) = 0.8 lr.
  Adam adam(1, 0.5, 0.75, 0.5);
  Vec p = Vec::Zero(1);
  adam.Step(p, Vec::Constant(1, 2.0), 1.0);
  EXPECT_NEAR(p(0), -0.8, 1e-15);
}

// torch: clip_coef = max_norm / (norm + 1e-6), applied only when below 1; returns the norm
// before clipping.
TEST(ClipGradientNormTest, ScalesOnlyAboveTheThreshold) {
  Vec g(2);
  g << 3, -4;  // norm 5
  const Vec original = g;
  EXPECT_EQ(ClipGradientNorm(g, 6), 5);
  EXPECT_TRUE((g.array() == original.array()).all());
  EXPECT_EQ(ClipGradientNorm(g, 5.00001), 5);  // above the norm by more than torch's 1e-6
  EXPECT_TRUE((g.array() == original.array()).all());

  EXPECT_EQ(ClipGradientNorm(g, 2.5), 5);
  EXPECT_NEAR(g(0), 3 * 2.5 / (5 + 1e-6), 1e-15);
  EXPECT_NEAR(g(1), -4 * 2.5 / (5 + 1e-6), 1e-15);
  EXPECT_NEAR(g.norm(), 2.5, 1e-6);

  Vec zero = Vec::Zero(3);
  EXPECT_EQ(ClipGradientNorm(zero, 0.5), 0);
  EXPECT_TRUE((zero.array() == 0).all());
}

}  // namespace
}  // namespace bb
