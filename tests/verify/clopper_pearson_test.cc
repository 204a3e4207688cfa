#include "bb/verify/clopper_pearson.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace bb {
namespace {

// Quantiles from Boost.Math are accurate to a few ulps; published reference values carry 7
// significant digits, so compare those at 5e-7 absolute.
constexpr double kTableTol = 5e-7;
// The defining tail equations are evaluated below by direct summation in double precision, which
// is good to ~1e-13 for n <= 200; 1e-9 leaves margin and still detects a wrong quantile.
constexpr double kTailTol = 1e-9;

// P(X = k) for X ~ Binomial(n, p), by lgamma (independent of Boost's incomplete beta).
double BinomialPmf(int k, int n, double p) {
  const double log_choose = std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0);
  return std::exp(log_choose + k * std::log(p) + (n - k) * std::log1p(-p));
}

double BinomialCdf(int x, int n, double p) {  // P(X <= x)
  double sum = 0;
  for (int k = 0; k <= x; ++k) sum += BinomialPmf(k, n, p);
  return sum;
}

TEST(ClopperPearson, TextbookFiveOfTen) {
  // R: binom.test(5, 10)$conf.int = 0.1870860 0.8129140.
  const ProportionInterval ci = ClopperPearson(5, 10);
  EXPECT_NEAR(ci.low, 0.1870860, kTableTol);
  EXPECT_NEAR(ci.high, 0.8129140, kTableTol);
}

TEST(ClopperPearson, ZeroSuccessesHasClosedForm) {
  // x = 0: low = 0 and high solves (1 - p)^n = alpha / 2.
  for (int n : {1, 10, 1000}) {
    const ProportionInterval ci = ClopperPearson(0, n);
    EXPECT_EQ(ci.low, 0.0);
    EXPECT_NEAR(ci.high, 1.0 - std::pow(0.025, 1.0 / n), 1e-12) << n;
  }
}

TEST(ClopperPearson, AllSuccessesHasClosedForm) {
  // x = n: high = 1 and low solves p^n = alpha / 2 (the "rule of three" region for large n).
  for (int n : {1, 10, 20000}) {
    const ProportionInterval ci = ClopperPearson(n, n);
    EXPECT_EQ(ci.high, 1.0);
    EXPECT_NEAR(ci.low, std::pow(0.025, 1.0 / n), 1e-12) << n;
  }
  // 0 misses in 20000 steps: the lower end is about 1 - 3.69 / 20000.
  EXPECT_NEAR(ClopperPearson(20000, 20000).low, 1.0 - 3.689 / 20000, 1e-6);
}

TEST(ClopperPearson, SolvesTheDefiningTailEquations) {
  // low: P(X >= x | p = low) = alpha/2; high: P(X <= x | p = high) = alpha/2.
  for (int n : {7, 50, 200}) {
    for (int x = 1; x < n; x += (n / 7)) {
      const ProportionInterval ci = ClopperPearson(x, n);
      EXPECT_NEAR(1.0 - BinomialCdf(x - 1, n, ci.low), 0.025, kTailTol) << x << "/" << n;
      EXPECT_NEAR(BinomialCdf(x, n, ci.high), 0.025, kTailTol) << x << "/" << n;
      EXPECT_LT(ci.low, static_cast<double>(x) / n);
      EXPECT_GT(ci.high, static_cast<double>(x) / n);
    }
  }
}

TEST(ClopperPearson, OtherConfidenceLevelsNarrowOrWiden) {
  const ProportionInterval ci90 = ClopperPearson(30, 40, 0.90);
  const ProportionInterval ci99 = ClopperPearson(30, 40, 0.99);
  EXPECT_GT(ci90.low, ci99.low);
  EXPECT_LT(ci90.high, ci99.high);
  EXPECT_NEAR(BinomialCdf(30, 40, ci90.high), 0.05, kTailTol);
}

TEST(ClopperPearson, NoTrialsIsUninformative) {
  const ProportionInterval ci = ClopperPearson(0, 0);
  EXPECT_EQ(ci.low, 0.0);
  EXPECT_EQ(ci.high, 1.0);
}

TEST(ClopperPearson, RejectsMisuse) {
  EXPECT_THROW(ClopperPearson(3, 2), std::invalid_argument);
  EXPECT_THROW(ClopperPearson(-1, 2), std::invalid_argument);
  EXPECT_THROW(ClopperPearson(1, 2, 1.0), std::invalid_argument);
  EXPECT_THROW(ClopperPearson(1, 2, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace bb
