// core's outward-rounded interval steps against cases worked by hand.
#include "bb/core/interval_box.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace bb {
namespace {

SparseMat Sparse(const Mat& m) {
  SparseMat s = m.sparseView();
  s.makeCompressed();
  return s;
}

// |computed - exact| within a relative 1e-13: the slack is a few ulps, never more.
void ExpectJustAbove(double computed, double exact) {
  EXPECT_GE(computed, exact);
  EXPECT_LE(computed, exact + 1e-13 * std::max(1.0, std::abs(exact)));
}

TEST(IntervalBoxTest, PredictIsAbsAHPlusQWithAFewUlpsOfSlack) {
  Mat a(2, 2);
  a << 0.5, -0.25, 0.0, 2.0;
  Mat b(2, 1);
  b << 1.0, 0.0;
  const Vec c = (Vec(2) << 1.0, -1.0).finished();
  const Vec h = (Vec(2) << 0.2, 0.1).finished();
  const Vec u = (Vec(1) << 3.0).finished();
  const Vec q = (Vec(2) << 0.01, 0.02).finished();
  Vec c_out(2);
  Vec h_out(2);
  IntervalPredict(Sparse(a), Sparse(b), c, h, u, q, c_out, h_out);
  EXPECT_DOUBLE_EQ(c_out(0), 0.5 + 0.25 + 3.0);
  EXPECT_DOUBLE_EQ(c_out(1), -2.0);
  ExpectJustAbove(h_out(0), 0.5 * 0.2 + 0.25 * 0.1 + 0.01);
  ExpectJustAbove(h_out(1), 2.0 * 0.1 + 0.02);
}

TEST(IntervalBoxTest, SelectionRowIsTheExactIntervalIntersection) {
  // x in [-0.6, 0.6], |x - 0.5| <= 0.2: [0.3, 0.6].
  Vec c = Vec::Zero(1);
  Vec h = Vec::Constant(1, 0.6);
  ASSERT_TRUE(IntervalIntersectStrips(Sparse(Mat::Identity(1, 1)), Vec::Constant(1, 0.5),
                                      Vec::Constant(1, 0.2), c, h));
  ExpectJustAbove(c(0) + h(0), 0.6);
  EXPECT_LE(c(0) - h(0), 0.3);
  EXPECT_GE(c(0) - h(0), 0.3 - 1e-13);
}

TEST(IntervalBoxTest, NegativeCoefficientFlipsTheStrip) {
  // -2 x in [1, 3] -> x in [-1.5, -0.5]; the box [-1, 1] leaves [-1, -0.5].
  Vec c = Vec::Zero(1);
  Vec h = Vec::Ones(1);
  ASSERT_TRUE(IntervalIntersectStrips(Sparse(Mat::Constant(1, 1, -2.0)), Vec::Constant(1, 2.0),
                                      Vec::Constant(1, 1.0), c, h));
  EXPECT_LE(c(0) - h(0), -1.0);
  EXPECT_GE(c(0) - h(0), -1.0 - 1e-13);
  ExpectJustAbove(c(0) + h(0), -0.5);
}

TEST(IntervalBoxTest, GeneralRowPropagatesTheOthersInterval) {
  // x1 + x2 in [1.4, 1.6] over [-1, 1]^2: each x_i in [1.4 - 1, 1] = [0.4, 1].
  Vec c = Vec::Zero(2);
  Vec h = Vec::Ones(2);
  const Mat row = Mat::Ones(1, 2);
  ASSERT_TRUE(
      IntervalIntersectStrips(Sparse(row), Vec::Constant(1, 1.5), Vec::Constant(1, 0.1), c, h));
  for (int i = 0; i < 2; ++i) {
    EXPECT_LE(c(i) - h(i), 0.4);
    EXPECT_GE(c(i) - h(i), 0.4 - 1e-13);
    ExpectJustAbove(c(i) + h(i), 1.0);
  }
}

TEST(IntervalBoxTest, EmptyIntersectionIsReported) {
  Vec c = Vec::Zero(1);
  Vec h = Vec::Ones(1);
  EXPECT_FALSE(IntervalIntersectStrips(Sparse(Mat::Identity(1, 1)), Vec::Constant(1, 5.0),
                                       Vec::Constant(1, 1.0), c, h));
  // A row of zeros is consistent only when 0 is in its strip.
  Vec c2 = Vec::Zero(1);
  Vec h2 = Vec::Ones(1);
  SparseMat zero_row(1, 1);
  EXPECT_FALSE(
      IntervalIntersectStrips(zero_row, Vec::Constant(1, 2.0), Vec::Constant(1, 1.0), c2, h2));
  EXPECT_TRUE(
      IntervalIntersectStrips(zero_row, Vec::Constant(1, 0.5), Vec::Constant(1, 1.0), c2, h2));
}

TEST(IntervalBoxTest, TangentStripKeepsAResolvableWidth) {
  // [1, 3] meets [-1, 1] in the single point 1; the box keeps a width of 2^-44 |c|.
  Vec c = Vec::Zero(1);
  Vec h = Vec::Ones(1);
  ASSERT_TRUE(IntervalIntersectStrips(Sparse(Mat::Identity(1, 1)), Vec::Constant(1, 2.0),
                                      Vec::Constant(1, 1.0), c, h));
  EXPECT_NEAR(c(0), 1.0, 1e-12);
  EXPECT_GE(h(0), 0x1p-44);
  EXPECT_LE(BoxNormalisedDistance(c, h, Vec::Ones(1)), 1.0);
}

TEST(IntervalBoxTest, RoundingNeverLosesTheExactEndpoints) {
  // 0.1 + 0.2 rounds above 0.3: the strip's ends must still contain the exact values. Many
  // random decimal cases: the computed box always contains the interval computed in long
  // double arithmetic (64-bit mantissa: 11 more bits than the doubles involved).
  for (int k = 1; k < 2000; ++k) {
    const double centre = 0.1 * k;
    const double radius = 0.3 / k;
    const double y = centre * 0.7;
    const double r = radius * 1.3;
    Vec c = Vec::Constant(1, centre);
    Vec h = Vec::Constant(1, radius);
    const double s = 0.7;
    ASSERT_TRUE(IntervalIntersectStrips(Sparse(Mat::Constant(1, 1, s)), Vec::Constant(1, y),
                                        Vec::Constant(1, r), c, h));
    const long double lo =
        std::max(static_cast<long double>(centre) - radius, (static_cast<long double>(y) - r) / s);
    const long double hi =
        std::min(static_cast<long double>(centre) + radius, (static_cast<long double>(y) + r) / s);
    EXPECT_LE(static_cast<long double>(c(0)) - h(0), lo) << k;
    EXPECT_GE(static_cast<long double>(c(0)) + h(0), hi) << k;
  }
}

TEST(IntervalBoxTest, NormalisedDistanceConventions) {
  const Vec c = Vec::Zero(2);
  const Vec h = (Vec(2) << 1.0, 0.0).finished();
  EXPECT_DOUBLE_EQ(BoxNormalisedDistance(c, h, (Vec(2) << 0.5, 0.0).finished()), 0.5);
  EXPECT_EQ(BoxNormalisedDistance(c, h, (Vec(2) << 0.0, 1e-300).finished()),
            std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(BoxNormalisedDistance(
      c, h, (Vec(2) << std::numeric_limits<double>::quiet_NaN(), 0.0).finished())));
}

}  // namespace
}  // namespace bb
