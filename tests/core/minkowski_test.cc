#include "bb/core/minkowski.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "bb/core/box.h"
#include "core/set_sampling.h"

namespace bb {
namespace {

using testing::FactoredSet;
using testing::InSet;
using testing::RandomSet;
using testing::ShapeKind;

double LogDet(const Mat& p) {
  Eigen::LLT<Mat> llt(p);
  if (llt.info() != Eigen::Success) return -std::numeric_limits<double>::infinity();
  return 2 * llt.matrixLLT().diagonal().array().log().sum();
}

Mat WeightedSum(const std::vector<Mat>& shapes, const Vec& alpha) {
  Mat sum = Mat::Zero(shapes[0].rows(), shapes[0].cols());
  for (size_t i = 0; i < shapes.size(); ++i) sum += shapes[i] / alpha(static_cast<int>(i));
  return sum;
}

Vec RandomSimplexPoint(Rng& rng, int k) {
  Vec alpha(k);
  for (int i = 0; i < k; ++i) alpha(i) = -std::log(1 - Uniform(rng, 0, 1)) + 1e-12;
  return alpha / alpha.sum();
}

TEST(SetCriterion, RoundTripsThroughStrings) {
  for (SetCriterion c : {SetCriterion::kMinTrace, SetCriterion::kMinDeterminant}) {
    EXPECT_EQ(SetCriterionFromString(ToString(c)), c);
  }
  EXPECT_EQ(ToString(SetCriterion::kMinTrace), "trace");
  EXPECT_EQ(ToString(SetCriterion::kMinDeterminant), "determinant");
  EXPECT_FALSE(SetCriterionFromString("volume").has_value());
}

TEST(MinkowskiSum, OneDimensionalSumOfIntervalsIsExact) {
  Rng rng = MakeRng(31, {});
  for (int trial = 0; trial < 100; ++trial) {
    const int k = 1 + trial % 6;
    const double scale = testing::RandomScale(rng);
    std::vector<Ellipsoid> terms;
    double center = 0, radius = 0;
    for (int i = 0; i < k; ++i) {
      const double c = scale * Uniform(rng, -1, 1);
      const double r = i == 0 && trial % 3 == 0 ? 0.0 : scale * Uniform(rng, 0, 1);
      terms.push_back(Ellipsoid(Vec::Constant(1, c), Mat::Constant(1, 1, r * r)));
      center += c;
      radius += r;
    }
    for (SetCriterion criterion : {SetCriterion::kMinTrace, SetCriterion::kMinDeterminant}) {
      const Ellipsoid sum = MinkowskiSum(terms, criterion);
      EXPECT_NEAR(sum.center()(0), center, 1e-14 * k * scale);
      EXPECT_NEAR(std::sqrt(sum.shape()(0, 0)), radius, 1e-13 * radius) << ToString(criterion);
    }
  }
}

TEST(MinkowskiSum, TwoDimensionalAxisAlignedMinTrace) {
  // E1 = diag(a1^2, b1^2), E2 = diag(a2^2, b2^2): P = (s1 + s2)(P1 / s1 + P2 / s2), s_i = sqrt(tr
  // P_i).
  const double a1 = 3, b1 = 1, a2 = 0.5, b2 = 2;
  const Ellipsoid e1(Vec::Zero(2), Mat((Vec(2) << a1 * a1, b1 * b1).finished().asDiagonal()));
  const Ellipsoid e2(Vec::Ones(2), Mat((Vec(2) << a2 * a2, b2 * b2).finished().asDiagonal()));
  const double s1 = std::sqrt(a1 * a1 + b1 * b1), s2 = std::sqrt(a2 * a2 + b2 * b2);
  const std::vector<Ellipsoid> terms = {e1, e2};
  const Ellipsoid sum = MinkowskiSum(terms);
  EXPECT_NEAR(sum.shape()(0, 0), (s1 + s2) * (a1 * a1 / s1 + a2 * a2 / s2), 1e-12);
  EXPECT_NEAR(sum.shape()(1, 1), (s1 + s2) * (b1 * b1 / s1 + b2 * b2 / s2), 1e-12);
  EXPECT_NEAR(sum.shape()(0, 1), 0.0, 1e-15);
  EXPECT_NEAR(sum.Trace(), (s1 + s2) * (s1 + s2), 1e-12);
  // It is the Lemma A.2 member at p = sqrt(tr P1 / tr P2), and no other p does better.
  const Ellipsoid family = MinkowskiSumFamily(e1, e2, s1 / s2);
  EXPECT_TRUE(family.shape().isApprox(sum.shape(), 1e-13));
  for (double p = 0.01; p < 100; p *= 1.1) {
    EXPECT_GE(MinkowskiFamilyShape(e1.shape(), e2.shape(), p).trace(), sum.Trace() * (1 - 1e-14));
  }
  EXPECT_THROW(MinkowskiFamilyShape(e1.shape(), e2.shape(), 0), std::invalid_argument);
}

TEST(MinkowskiSum, BoxAsAxisSegmentsIsTheBoxMinTraceEllipsoid) {
  const Vec q = (Vec(4) << 0.5, 2, 0, 1).finished();
  MinkowskiSumBuilder builder(4, 0, 4);
  for (int i = 0; i < 4; ++i) builder.AddAxisSegment(i, q(i));
  Mat shape(4, 4);
  builder.Finish(SetCriterion::kMinTrace, shape);
  const Ellipsoid expected = Box::Centered(Vec::Zero(4), q).MinTraceEnclosingEllipsoid();
  EXPECT_TRUE(shape.isApprox(expected.shape(), 1e-15));
  // The same axis segments given as general segments.
  MinkowskiSumBuilder general(4, 0, 4);
  for (int i = 0; i < 4; ++i) general.AddSegment(q(i) * Vec::Unit(4, i));
  Mat shape2(4, 4);
  general.Finish(SetCriterion::kMinTrace, shape2);
  EXPECT_TRUE(shape2.isApprox(shape, 1e-15));
}

TEST(MinkowskiSum, ContainsEverySumOfBoundaryPoints) {
  Rng rng = MakeRng(32, {});
  int checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 1 + trial % 12;
    const double scale = testing::RandomScale(rng);
    const int shapes = static_cast<int>(Uniform(rng, 0, 4));
    const int segments = static_cast<int>(Uniform(rng, 0, 3));
    const bool box = Uniform(rng, 0, 1) < 0.5;
    std::vector<FactoredSet> sets;
    for (int i = 0; i < shapes; ++i)
      sets.push_back(RandomSet(rng, n, testing::RandomKind(rng), scale));
    std::vector<Vec> segs;
    for (int i = 0; i < segments; ++i) segs.push_back(scale * testing::RandomGaussian(rng, n, 1));
    Vec q = Vec::Zero(n);
    if (box) {
      for (int i = 0; i < n; ++i)
        q(i) = Uniform(rng, 0, 1) < 0.2 ? 0.0 : scale * Uniform(rng, 0, 1);
    }
    MinkowskiSumBuilder builder(n, shapes, segments + n);
    Vec center = Vec::Zero(n);
    for (const auto& s : sets) {
      builder.AddShape(s.shape());
      center += s.center;
    }
    for (const auto& g : segs) builder.AddSegment(g);
    if (box) {
      for (int i = 0; i < n; ++i) builder.AddAxisSegment(i, q(i));
    }
    for (SetCriterion criterion : {SetCriterion::kMinTrace, SetCriterion::kMinDeterminant}) {
      Mat shape(n, n);
      builder.Finish(criterion, shape);
      const Ellipsoid bound = Ellipsoid::Unchecked(center, shape);
      for (int sample = 0; sample < 30; ++sample) {
        // A sum of boundary points of every term; segment and box terms at their end points
        // (the vertices of the box).
        Vec x = Vec::Zero(n);
        for (const auto& s : sets) x += testing::BoundaryPoint(rng, s);
        for (const auto& g : segs) x += (Uniform(rng, 0, 1) < 0.5 ? -1.0 : 1.0) * g;
        for (int i = 0; i < n; ++i) x(i) += (Uniform(rng, 0, 1) < 0.5 ? -1.0 : 1.0) * q(i);
        EXPECT_TRUE(InSet(bound, x)) << ToString(criterion) << " n=" << n << " scale=" << scale
                                     << " shapes=" << shapes << " segments=" << segments;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 20000);
}

TEST(MinkowskiSum, MinTraceAndMinDeterminantBeatEveryOtherWeight) {
  Rng rng = MakeRng(33, {});
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 1 + trial % 6;
    const int k = 2 + trial % 4;
    std::vector<Mat> shapes;
    MinkowskiSumBuilder builder(n, k, 0);
    for (int i = 0; i < k; ++i) {
      const Mat f =
          testing::RandomFactor(rng, n, i == 0 ? ShapeKind::kFull : testing::RandomKind(rng),
                                std::pow(10.0, Uniform(rng, -1, 1)));
      shapes.push_back(f * f.transpose());
      builder.AddShape(shapes.back());
    }
    Mat trace_shape(n, n), det_shape(n, n);
    builder.Finish(SetCriterion::kMinTrace, trace_shape);
    ASSERT_EQ(builder.Finish(SetCriterion::kMinDeterminant, det_shape),
              SetCriterion::kMinDeterminant);
    const double det_best = LogDet(det_shape);
    EXPECT_LE(det_best, LogDet(trace_shape) + 1e-12);
    int nonzero = 0;
    for (const Mat& s : shapes) nonzero += s.trace() > 0 ? 1 : 0;
    for (int sample = 0; sample < 300; ++sample) {
      Vec alpha = RandomSimplexPoint(rng, k);
      double total = 0;
      for (int i = 0; i < k; ++i) total += shapes[i].trace() > 0 ? alpha(i) : 0;
      for (int i = 0; i < k; ++i) {
        alpha(i) = shapes[i].trace() > 0 ? alpha(i) / total : 1;  // zero terms: any weight
      }
      const Mat other = WeightedSum(shapes, alpha);
      EXPECT_LE(trace_shape.trace(), other.trace() * (1 + 1e-12));
      EXPECT_LE(det_best, LogDet(other) + 1e-9);
    }
    // Small perturbations around the returned weights do not improve the determinant either.
    const Vec weights = builder.weights().head(k);
    for (int sample = 0; sample < 50 && nonzero >= 2; ++sample) {
      Vec alpha = weights;
      for (int i = 0; i < k; ++i) {
        alpha(i) = weights(i) > 0 ? weights(i) * std::exp(1e-3 * StandardNormal(rng)) : 1;
      }
      double total = 0;
      for (int i = 0; i < k; ++i) total += weights(i) > 0 ? alpha(i) : 0;
      for (int i = 0; i < k; ++i) {
        if (weights(i) > 0) alpha(i) /= total;
      }
      EXPECT_LE(det_best, LogDet(WeightedSum(shapes, alpha)) + 1e-9);
    }
  }
}

TEST(MinkowskiSum, TwoTermMinDeterminantSolvesThePEquation) {
  // derivations.md §1: p solves sum_i 1 / (l_i + p) = n / (p (p + 1)), l_i = eig(P1 P2^-1).
  Rng rng = MakeRng(34, {});
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 1 + trial % 7;
    const Mat f1 = testing::RandomFactor(rng, n, ShapeKind::kIllConditioned, 1.0);
    const Mat f2 = testing::RandomFactor(rng, n, ShapeKind::kFull, Uniform(rng, 0.1, 3));
    const Mat p1 = f1 * f1.transpose(), p2 = f2 * f2.transpose();
    Eigen::GeneralizedSelfAdjointEigenSolver<Mat> ges(p1, p2, Eigen::EigenvaluesOnly);
    const Vec l = ges.eigenvalues();
    auto residual = [&](double p) { return (1.0 / (l.array() + p)).sum() - n / (p * (p + 1)); };
    double lo = 1e-12, hi = 1e12;  // residual < 0 at lo, > 0 at hi
    for (int i = 0; i < 200; ++i) {
      const double mid = std::sqrt(lo * hi);
      (residual(mid) < 0 ? lo : hi) = mid;
    }
    const double p_star = std::sqrt(lo * hi);
    const Mat expected = MinkowskiFamilyShape(p1, p2, p_star);
    MinkowskiSumBuilder builder(n, 2, 0);
    builder.AddShape(p1);
    builder.AddShape(p2);
    Mat shape(n, n);
    builder.Finish(SetCriterion::kMinDeterminant, shape);
    EXPECT_NEAR(LogDet(shape), LogDet(expected), 1e-9) << "n=" << n;
    EXPECT_TRUE(shape.isApprox(expected, 1e-5)) << "n=" << n;
    // And the p-equation root is a minimum of the family's log det.
    EXPECT_LE(LogDet(expected), LogDet(MinkowskiFamilyShape(p1, p2, p_star * 1.01)));
    EXPECT_LE(LogDet(expected), LogDet(MinkowskiFamilyShape(p1, p2, p_star / 1.01)));
  }
}

TEST(MinkowskiSum, SingularSumFallsBackToMinTrace) {
  // Two segments in R^3 span a plane: det = 0 for every weight.
  MinkowskiSumBuilder builder(3, 1, 2);
  builder.AddSegment((Vec(3) << 1, 0, 0).finished());
  builder.AddSegment((Vec(3) << 0, 2, 0).finished());
  Mat det_shape(3, 3), trace_shape(3, 3);
  EXPECT_EQ(builder.Finish(SetCriterion::kMinDeterminant, det_shape), SetCriterion::kMinTrace);
  builder.Finish(SetCriterion::kMinTrace, trace_shape);
  EXPECT_EQ(det_shape, trace_shape);
  EXPECT_NEAR(trace_shape(0, 0), 3.0, 1e-15);  // (1 + 2) * 1
  EXPECT_NEAR(trace_shape(1, 1), 6.0, 1e-15);  // (1 + 2) * 2
  // Zero terms are skipped; no terms give the point {0}.
  builder.Clear();
  builder.AddShape(Mat::Zero(3, 3));
  builder.AddAxisSegment(2, 0.0);
  builder.Finish(SetCriterion::kMinTrace, trace_shape);
  EXPECT_TRUE(trace_shape.isZero(0));
  builder.Clear();
  builder.AddAxisSegment(1, 2.0);
  builder.Finish(SetCriterion::kMinDeterminant, trace_shape);
  EXPECT_NEAR(trace_shape(1, 1), 4.0, 1e-15);
}

TEST(MinkowskiSum, BuilderChecksItsCapacity) {
  MinkowskiSumBuilder builder(2, 1, 1);
  builder.AddShape(Mat::Identity(2, 2));
  EXPECT_THROW(builder.AddShape(Mat::Identity(2, 2)), std::invalid_argument);
  builder.AddAxisSegment(0, 1);
  EXPECT_THROW(builder.AddSegment(Vec::Ones(2)), std::invalid_argument);
  EXPECT_THROW(builder.AddAxisSegment(5, 1), std::invalid_argument);
  EXPECT_THROW(MinkowskiSumBuilder(2, 1, 1).AddShape(Mat::Identity(3, 3)), std::invalid_argument);
  std::vector<Ellipsoid> mixed = {Ellipsoid(2), Ellipsoid(3)};
  EXPECT_THROW(MinkowskiSum(mixed), std::invalid_argument);
  EXPECT_THROW(MinkowskiSum(std::span<const Ellipsoid>()), std::invalid_argument);
}

}  // namespace
}  // namespace bb
