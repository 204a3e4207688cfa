// RunningNormalizer: Chan's batch merges against the population statistics of every sample with
// the prior, the clipped normalisation, and the checks on stored statistics.
#include "bb/policies/running_normalizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "bb/core/random.h"
#include "support/random_matrices.h"

namespace bb {
namespace {

// Gymnasium's RunningMeanStd starts as a pseudo-batch of weight 1e-4 with mean 0 and variance 1;
// merging batches with Chan et al.'s update is exact algebra, so after any sequence of batches the
// statistics are those of the weighted union of that prior and every sample:
//   count = 1e-4 + N
//   mean  = (1e-4 * 0 + sum x) / count
//   var   = (1e-4 * (1 + (0 - mean)^2) + sum (x - mean)^2) / count      (population variance)
TEST(RunningNormalizerTest, BatchesMergeToThePopulationStatisticsWithThePrior) {
  Rng rng = MakeRng(21, {});
  RunningNormalizer norm(2, 10);
  const std::vector<int> sizes = {3, 1, 5, 2};
  Mat all(2, 0);
  for (const int b : sizes) {
    Mat batch = testing::RandomGaussian(rng, 2, b);
    batch.row(0) = 4 + 3 * batch.row(0).array();  // mean 4, std 3: far from the prior
    batch.row(1) = -0.5 + 0.1 * batch.row(1).array();
    norm.Update(batch);
    Mat grown(2, all.cols() + b);
    grown << all, batch;
    all = grown;
  }
  const double prior = 1e-4;
  const double n = static_cast<double>(all.cols());
  EXPECT_NEAR(norm.count(), prior + n, 1e-12);
  for (int i = 0; i < 2; ++i) {
    const double mean = all.row(i).sum() / (prior + n);
    const double var =
        (prior * (1 + mean * mean) + (all.row(i).array() - mean).square().sum()) / (prior + n);
    // The merges round differently from this direct sum; both are within a few ulps of the
    // exact value, and 1e-12 relative keeps far below the prior's own effect (about 1e-5 here).
    EXPECT_NEAR(norm.mean()(i), mean, 1e-12 * std::abs(mean)) << i;
    EXPECT_NEAR(norm.var()(i), var, 1e-12 * var) << i;
  }
  // Without the prior the mean would be the plain sample mean: the test sees the difference.
  EXPECT_GT(std::abs(norm.mean()(0) - all.row(0).mean()), 1e-7);
}

TEST(RunningNormalizerTest, NormalizesAndClips) {
  Vec mean(3), var(3);
  mean << 1, -2, 0;
  var << 4, 0, 1;
  const RunningNormalizer norm(mean, var, 5, 2.5);
  Vec x(3);
  x << 2, -2 + 1e-3, -100;
  Vec out(3);
  norm.Normalize(x, out);
  EXPECT_DOUBLE_EQ(out(0), 1 / std::sqrt(4 + 1e-8));
  // A zero variance is floored at 1e-8: 1e-3 / 1e-4 = 10, clipped to 2.5.
  EXPECT_EQ(out(1), 2.5);
  EXPECT_EQ(out(2), -2.5);
  // In place.
  norm.Normalize(x, x);
  EXPECT_EQ(x(2), -2.5);
  EXPECT_DOUBLE_EQ(x(0), out(0));
}

TEST(RunningNormalizerTest, RefusesBadStatistics) {
  const Vec one = Vec::Ones(2);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(RunningNormalizer(Vec::Zero(0), Vec::Zero(0), 1, 1), std::invalid_argument);
  EXPECT_THROW(RunningNormalizer(Vec::Zero(2), Vec::Ones(3), 1, 1), std::invalid_argument);
  EXPECT_THROW(RunningNormalizer(Vec::Zero(2), -one, 1, 1), std::invalid_argument);
  EXPECT_THROW(RunningNormalizer(Vec::Constant(2, nan), one, 1, 1), std::invalid_argument);
  EXPECT_THROW(RunningNormalizer(Vec::Zero(2), Vec::Constant(2, nan), 1, 1), std::invalid_argument);
  EXPECT_THROW(RunningNormalizer(Vec::Zero(2), one, 0, 1), std::invalid_argument);
  EXPECT_THROW(RunningNormalizer(Vec::Zero(2), one, -1, 1), std::invalid_argument);
  EXPECT_THROW(RunningNormalizer(Vec::Zero(2), one, nan, 1), std::invalid_argument);
  EXPECT_THROW(RunningNormalizer(Vec::Zero(2), one, std::numeric_limits<double>::infinity(), 1),
               std::invalid_argument);
  EXPECT_THROW(RunningNormalizer(Vec::Zero(2), one, 1, 0), std::invalid_argument);
  EXPECT_THROW(RunningNormalizer(Vec::Zero(2), one, 1, nan), std::invalid_argument);
  EXPECT_NO_THROW(RunningNormalizer(Vec::Zero(2), Vec::Zero(2), 1e-4, 1e-3));

  RunningNormalizer norm(2, 10);
  EXPECT_THROW(norm.Update(Mat::Zero(3, 2)), std::invalid_argument);
  EXPECT_THROW(norm.Update(Mat::Zero(2, 0)), std::invalid_argument);
}

}  // namespace
}  // namespace bb
