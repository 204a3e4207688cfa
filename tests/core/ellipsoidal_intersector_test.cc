#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <sstream>
#include <vector>

#include "bb/core/intersection.h"
#include "core/intersection_reference.h"
#include "core/set_sampling.h"

namespace bb {
namespace {

using testing::DirectMember;
using testing::FactoredSet;
using testing::InSet;
using testing::LambdaGrid;
using testing::LogDet;
using testing::RandomSet;
using testing::RandomStripCase;
using testing::ShapeKind;
using testing::StripCase;

constexpr double kInf = std::numeric_limits<double>::infinity();

struct EllipsoidalCase {
  FactoredSet prior;
  Mat c_mat;
  Vec y;
  Mat r_mat;
  Vec z_true;
};

EllipsoidalCase RandomEllipsoidalCase(Rng& rng, int n, int p, ShapeKind kind, double scale) {
  EllipsoidalCase ec;
  ec.prior = RandomSet(rng, n, kind, scale);
  ec.c_mat = testing::RandomGaussian(rng, p, n) * std::pow(10.0, Uniform(rng, -1, 1));
  const Mat fr = testing::RandomFactor(
      rng, p, Uniform(rng, 0, 1) < 0.3 ? ShapeKind::kIllConditioned : ShapeKind::kFull,
      scale * std::pow(10.0, Uniform(rng, -3, 0.5)) * ec.c_mat.norm());
  ec.r_mat = fr * fr.transpose();
  const int k = static_cast<int>(ec.prior.factor.cols());
  ec.z_true =
      k == 0 ? Vec() : (Uniform(rng, 0, 1) < 0.5 ? UniformOnSphere(rng, k) : UniformInBall(rng, k));
  const Vec x_true = ec.prior.center + (k == 0 ? Vec::Zero(n) : Vec(ec.prior.factor * ec.z_true));
  const Vec v = fr * (Uniform(rng, 0, 1) < 0.5 ? UniformOnSphere(rng, p) : UniformInBall(rng, p));
  ec.y = ec.c_mat * x_true + v;
  return ec;
}

std::vector<Vec> EllipsoidalIntersectionPoints(Rng& rng, const EllipsoidalCase& ec, int count) {
  const FactoredSet& e = ec.prior;
  const int k = static_cast<int>(e.factor.cols());
  const int n = static_cast<int>(e.center.size());
  std::vector<Vec> points = {e.center + (k == 0 ? Vec::Zero(n) : Vec(e.factor * ec.z_true))};
  if (k == 0) return points;
  const Mat g = ec.c_mat * e.factor;
  const Vec d = ec.y - ec.c_mat * e.center;
  const Eigen::LLT<Mat> llt(ec.r_mat);
  auto inside = [&](const Vec& z) {
    return z.squaredNorm() <= 1 && llt.matrixL().solve(d - g * z).squaredNorm() <= 1;
  };
  auto to_x = [&](const Vec& z) -> Vec { return e.center + e.factor * z; };
  testing::AppendSphereAndBoundaryPoints(inside, to_x, ec.z_true, count, rng, points);
  return points;
}

TEST(EllipsoidalIntersection, FastFormulasMatchTheDirectOnes) {
  Rng rng = MakeRng(51, {});
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 1 + trial % 8;
    const int p = 1 + trial % 4;
    const EllipsoidalCase ec = RandomEllipsoidalCase(rng, n, p, ShapeKind::kFull, 1.0);
    const Ellipsoid e = ec.prior.set();
    EllipsoidalIntersector intersector(n, p);
    ASSERT_TRUE(intersector.Prepare(e.center(), e.shape(), ec.c_mat, ec.y, ec.r_mat));
    // The intersector works with the radius enlarged by its round-off slack.
    const double grow = 1 + intersector.radius_slack();
    const Mat r_eff = grow * grow * ec.r_mat;
    using LongMat = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
    const long double prior_log_det =
        Eigen::LDLT<LongMat>(e.shape().cast<long double>()).vectorD().array().log().sum();
    // Up to q = lambda / (1 - lambda) = 99. Beyond, the small generalised eigenvalues (absolute
    // accuracy ~eps mu_max) limit the O(p) formulas to ~q eps mu_max, which only matters for the
    // choice of lambda near 1, never for soundness (Apply uses the same consistent quantities).
    for (double lambda : {1e-6, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99}) {
      const auto m =
          DirectMember<long double>(e.center(), e.shape(), ec.c_mat, ec.y, r_eff, lambda);
      const double sigma2 = static_cast<double>(m.sigma2);
      const double trace = static_cast<double>(m.shape.trace());
      EXPECT_NEAR(intersector.Sigma2At(lambda), sigma2, 1e-10 * (1 + std::abs(sigma2)))
          << "lambda " << lambda;
      // tr P+ = N (tr P - correction) cancels when the measurement removes most of tr P: the
      // absolute error is then ~eps N tr P, N = sigma2 (1 + q). Both errors grow with q.
      const double q = lambda / (1 - lambda);
      EXPECT_NEAR(intersector.TraceAt(lambda), trace,
                  1e-9 * std::abs(trace) + 1e-12 * std::abs(sigma2) * (1 + q) * e.Trace())
          << "lambda " << lambda;
      if (m.sigma2 > 0) {
        const double log_ratio = static_cast<double>(
            Eigen::LDLT<LongMat>(m.shape).vectorD().array().log().sum() - prior_log_det);
        EXPECT_NEAR(intersector.LogDetRatioAt(lambda), log_ratio,
                    1e-8 * (1 + q) * (1 + std::abs(log_ratio)))
            << "lambda " << lambda;
      }
    }
    // The emptiness test is the minimum of sigma2 over lambda.
    double scan = 1;
    for (double lambda : LambdaGrid(3001)) scan = std::min(scan, intersector.Sigma2At(lambda));
    EXPECT_LE(intersector.MinSigma2(), scan + 1e-12);
    // The grid spacing (0.02 in logit(lambda)) can miss the minimum by ~1e-5.
    EXPECT_GE(intersector.MinSigma2(), scan - 1e-4 * (1 + std::abs(scan)));
    // The saddle-point form used by Intersect: 1 - min sigma2.
    EXPECT_NEAR(intersector.SaddleValue(), 1 - intersector.MinSigma2(),
                1e-6 * (1 + std::abs(intersector.MinSigma2())));
  }
}

TEST(EllipsoidalIntersection, OneRowMatchesTheStrip) {
  Rng rng = MakeRng(52, {});
  int compared = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 8;
    const StripCase sc = RandomStripCase(rng, n, ShapeKind::kFull, 1.0, false);
    const Ellipsoid e = sc.prior.set();
    const Mat r2 = Mat::Constant(1, 1, sc.r * sc.r);
    for (SetCriterion criterion : {SetCriterion::kMinTrace, SetCriterion::kMinDeterminant}) {
      const IntersectionResult strip = IntersectStrip(e, sc.a, sc.y, sc.r, criterion);
      const IntersectionResult ell = IntersectEllipsoidalMeasurement(
          e, sc.a.transpose(), Vec::Constant(1, sc.y), r2, criterion);
      ASSERT_EQ(strip.empty, ell.empty);
      // Nearly tangent data leave a sliver whose size is set by the round-off slack, which the
      // two forms compute from different (equally valid) bounds: compare relative to the prior.
      EXPECT_NEAR(ell.set.Trace(), strip.set.Trace(), 1e-7 * strip.set.Trace() + 1e-12 * e.Trace())
          << "n=" << n << " " << ToString(criterion);
      if (criterion == SetCriterion::kMinDeterminant && strip.set.Trace() > 1e-6 * e.Trace()) {
        EXPECT_NEAR(LogDet(ell.set.shape()), LogDet(strip.set.shape()), 1e-6) << "n=" << n;
      }
      ++compared;
    }
  }
  EXPECT_EQ(compared, 400);
}

TEST(EllipsoidalIntersection, ContainsEveryPointOfTheTrueIntersection) {
  Rng rng = MakeRng(53, {});
  long checked = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const int n = 1 + trial % 12;
    const int p = 1 + static_cast<int>(Uniform(rng, 0, 4));
    const ShapeKind kind = testing::RandomKind(rng);
    const double scale = testing::RandomScale(rng);
    const EllipsoidalCase ec = RandomEllipsoidalCase(rng, n, p, kind, scale);
    const Ellipsoid e = ec.prior.set();
    const std::vector<Vec> points = EllipsoidalIntersectionPoints(rng, ec, 10);
    for (SetCriterion criterion : {SetCriterion::kMinTrace, SetCriterion::kMinDeterminant}) {
      const IntersectionResult result =
          IntersectEllipsoidalMeasurement(e, ec.c_mat, ec.y, ec.r_mat, criterion);
      ASSERT_FALSE(result.empty) << "trial " << trial;
      for (const Vec& x : points) {
        EXPECT_TRUE(InSet(result.set, x))
            << "trial " << trial << " " << testing::ShapeKindName(kind) << " n=" << n << " p=" << p
            << " scale=" << scale << " " << ToString(criterion);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 20000);
}

TEST(EllipsoidalIntersection, TwoEllipsoids) {
  Rng rng = MakeRng(54, {});
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 8;
    const double scale = testing::RandomScale(rng);
    const FactoredSet first = RandomSet(rng, n, testing::RandomKind(rng), scale);
    const FactoredSet second0 = RandomSet(rng, n, ShapeKind::kFull, scale);
    // Shift the second so that both contain a common point x0.
    const Vec x0 = testing::InteriorPoint(rng, first);
    const int k = static_cast<int>(second0.factor.cols());
    const Vec z2 = Uniform(rng, 0, 1) < 0.5 ? UniformOnSphere(rng, k) : UniformInBall(rng, k);
    FactoredSet second = second0;
    second.center = x0 - second0.factor * z2;
    const IntersectionResult result = IntersectEllipsoids(first.set(), second.set());
    ASSERT_FALSE(result.empty);
    EXPECT_TRUE(InSet(result.set, x0));
    const Eigen::LLT<Mat> llt2(second.shape());
    // Eigen's FullPivLU does not accept an n x 0 matrix (the zero shape).
    const Eigen::FullPivLU<Mat> lu1(first.factor.cols() == n ? first.factor : Mat::Identity(n, n));
    const bool first_invertible = first.factor.cols() == n && lu1.rank() == n;
    for (int i = 0; i < 200; ++i) {
      const Vec x = testing::BoundaryPoint(rng, first);
      if (llt2.matrixL().solve(x - second.center).squaredNorm() <= 1) {
        EXPECT_TRUE(InSet(result.set, x)) << "trial " << trial;
      }
      const Vec x2 = testing::BoundaryPoint(rng, second);
      if (first_invertible && lu1.solve(x2 - first.center).squaredNorm() <= 1) {
        EXPECT_TRUE(InSet(result.set, x2)) << "trial " << trial;
      }
    }
  }
  // Disjoint balls, tangent balls.
  const Ellipsoid unit = Ellipsoid::Ball(Vec::Zero(2), 1);
  EXPECT_TRUE(IntersectEllipsoids(unit, Ellipsoid::Ball((Vec(2) << 2.001, 0).finished(), 1)).empty);
  const IntersectionResult tangent =
      IntersectEllipsoids(unit, Ellipsoid::Ball((Vec(2) << 2, 0).finished(), 1));
  ASSERT_FALSE(tangent.empty);
  EXPECT_TRUE(InSet(tangent.set, Vec::Unit(2, 0)));
  // A degenerate first set with a definite second, and the reverse.
  const Ellipsoid segment(Vec::Zero(2), (Mat(2, 2) << 1, 0, 0, 0).finished());
  const Ellipsoid ball = Ellipsoid::Ball((Vec(2) << 1, 0).finished(), 0.5);
  for (const IntersectionResult& r :
       {IntersectEllipsoids(segment, ball), IntersectEllipsoids(ball, segment)}) {
    ASSERT_FALSE(r.empty);
    EXPECT_TRUE(InSet(r.set, (Vec(2) << 0.5, 0).finished()));
    EXPECT_TRUE(InSet(r.set, (Vec(2) << 1, 0).finished()));
    EXPECT_LT(r.set.Trace(), 1.0);
  }
  EXPECT_THROW(IntersectEllipsoids(segment, segment), std::invalid_argument);
}

TEST(EllipsoidalIntersection, OneDimensionalIntervalsAreExact) {
  Rng rng = MakeRng(55, {});
  for (int trial = 0; trial < 500; ++trial) {
    const double scale = testing::RandomScale(rng);
    const double c = scale * Uniform(rng, -2, 2), p = scale * Uniform(rng, 0.01, 1);
    const double c2 = c + scale * Uniform(rng, -1.5, 1.5), p2 = scale * Uniform(rng, 0.01, 1);
    const double lo = std::max(c - p, c2 - p2), hi = std::min(c + p, c2 + p2);
    const Ellipsoid e(Vec::Constant(1, c), Mat::Constant(1, 1, p * p));
    const IntersectionResult result = IntersectEllipsoidalMeasurement(
        e, Mat::Identity(1, 1), Vec::Constant(1, c2), Mat::Constant(1, 1, p2 * p2));
    const double tol = 1e-7 * (std::abs(c) + p + std::abs(c2) + p2);
    if (hi < lo - tol) {
      EXPECT_TRUE(result.empty);
      continue;
    }
    if (hi < lo) continue;
    ASSERT_FALSE(result.empty) << "trial " << trial;
    EXPECT_NEAR(result.set.center()(0), (lo + hi) / 2, tol) << "trial " << trial;
    EXPECT_NEAR(std::sqrt(result.set.shape()(0, 0)), (hi - lo) / 2, tol) << "trial " << trial;
  }
}

TEST(EllipsoidalIntersection, OptimumBeatsABruteForceScanOverLambda) {
  Rng rng = MakeRng(56, {});
  const std::vector<double> grid = LambdaGrid(1501);
  for (int trial = 0; trial < 48; ++trial) {
    const int n = 1 + trial % 7;
    const int p = 1 + trial % 3;
    const EllipsoidalCase ec = RandomEllipsoidalCase(rng, n, p, ShapeKind::kFull, 1.0);
    const Ellipsoid e = ec.prior.set();
    for (SetCriterion criterion : {SetCriterion::kMinTrace, SetCriterion::kMinDeterminant}) {
      auto objective = [&](const Mat& shape) {
        return criterion == SetCriterion::kMinTrace ? shape.trace() : LogDet(shape);
      };
      // In long double and in the completed-square form: with p > n, W = S / (1 - l) + R / l is
      // nearly singular as l -> 1 and sigma2 from W is off by far more than the tolerance.
      using LongMat = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
      double scan = objective(e.shape());
      double scan_lambda = 0;
      for (double lambda : grid) {
        const auto m = DirectMember<long double>(e.center(), e.shape(), ec.c_mat, ec.y, ec.r_mat,
                                                 lambda, false, true);
        const Eigen::LDLT<LongMat> ldlt(m.shape);
        if (!(m.sigma2 > 0) || !(ldlt.vectorD().minCoeff() > 0)) continue;
        const double value = criterion == SetCriterion::kMinTrace
                                 ? static_cast<double>(m.shape.trace())
                                 : static_cast<double>(ldlt.vectorD().array().log().sum());
        if (value < scan) scan_lambda = lambda;
        scan = std::min(scan, value);
      }
      const IntersectionResult result =
          IntersectEllipsoidalMeasurement(e, ec.c_mat, ec.y, ec.r_mat, criterion);
      ASSERT_FALSE(result.empty);
      // Strong measurements (optimum at lambda > 1 - 1e-4, q mu up to ~1e10) leave only ~1 / q of
      // P along the measured directions; there the double-precision bound carries its round-off
      // cover and the exact-arithmetic optimum is out of reach by a little.
      // Elsewhere the round-off cover (kShapeRoundoff = 1e-14, a Gershgorin bound) moves log det
      // by up to ~n 1e-14 (sum_j sqrt(P_jj))^2 / l_min(P+).
      const bool strong = scan_lambda > 1 - 1e-4;
      const Eigen::SelfAdjointEigenSolver<Mat> eig(result.set.shape(), Eigen::EigenvaluesOnly);
      const double cover_effect =
          1e-14 * n * n * e.Trace() / std::max(eig.eigenvalues().minCoeff(), 1e-300);
      const double tol = criterion == SetCriterion::kMinTrace
                             ? (strong ? 1e-5 : 1e-8) * std::abs(scan)
                             : (strong ? 0.05 : 1e-7 * (1 + std::abs(scan)) + cover_effect);
      EXPECT_LE(objective(result.set.shape()), scan + tol)
          << std::setprecision(12) << ToString(criterion) << " n=" << n << " p=" << p << " lambda "
          << result.lambda << " scan lambda " << scan_lambda << " mine "
          << objective(result.set.shape()) << " scan " << scan << [&] {
               EllipsoidalIntersector ei(n, p);
               ei.Prepare(e.center(), e.shape(), ec.c_mat, ec.y, ec.r_mat);
               std::ostringstream out;
               out << std::setprecision(12) << " fast@mine " << ei.TraceAt(result.lambda)
                   << " fast@scan " << ei.TraceAt(scan_lambda);
               for (double u = -10; u <= 20; u += 1)
                 out << "\n u " << u << " " << ei.TraceAt(1 / (1 + std::exp(-u)));
               return out.str();
             }();
    }
  }
}

TEST(EllipsoidalIntersection, RejectsAnIndefiniteNoiseShape) {
  EllipsoidalIntersector intersector(2, 2);
  Vec c = Vec::Zero(2);
  Mat p = Mat::Identity(2, 2);
  EXPECT_THROW(intersector.Intersect(c, p, Mat::Identity(2, 2), Vec::Zero(2), Mat::Zero(2, 2)),
               std::invalid_argument);
  EXPECT_THROW(intersector.Intersect(c, p, Mat::Identity(3, 2), Vec::Zero(2), Mat::Identity(2, 2)),
               std::invalid_argument);
  Vec nan_y = Vec::Zero(2);
  nan_y(0) = std::nan("");
  EXPECT_EQ(intersector.Intersect(c, p, Mat::Identity(2, 2), nan_y, Mat::Identity(2, 2)).status,
            IntersectionStatus::kNonFinite);
}

}  // namespace
}  // namespace bb
