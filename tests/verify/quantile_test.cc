#include "bb/verify/quantile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace bb {
namespace {

TEST(Quantile, MedianOfOddAndEvenSamples) {
  EXPECT_DOUBLE_EQ(Quantile({5, 1, 3}, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(Quantile({4, 1, 3, 2}, 0.5), 2.5);
}

TEST(Quantile, InterpolatesBetweenOrderStatistics) {
  // 1..100: h = 99 * 0.99 = 98.01, between x_(98) = 99 and x_(99) = 100.
  std::vector<std::int64_t> v;
  for (int i = 100; i >= 1; --i) v.push_back(i);
  EXPECT_NEAR(Quantile(v, 0.99), 99.01, 1e-12);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Quantile(v, 1.0), 100.0);
  const std::vector<double> both = Quantiles(v, {0.5, 0.99});
  EXPECT_DOUBLE_EQ(both[0], 50.5);
  EXPECT_NEAR(both[1], 99.01, 1e-12);
}

TEST(Quantile, SingleValueAndEmpty) {
  EXPECT_DOUBLE_EQ(Quantile({7}, 0.99), 7.0);
  EXPECT_TRUE(std::isnan(Quantile({}, 0.5)));
}

TEST(Quantile, RejectsLevelsOutsideTheUnitInterval) {
  EXPECT_THROW(Quantile({1, 2}, 1.5), std::invalid_argument);
  EXPECT_THROW(Quantile({1, 2}, -0.1), std::invalid_argument);
}

}  // namespace
}  // namespace bb
