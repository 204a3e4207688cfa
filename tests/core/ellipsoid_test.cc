#include "bb/core/ellipsoid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "bb/core/box.h"
#include "core/set_sampling.h"

namespace bb {
namespace {

using testing::BoundaryPoint;
using testing::FactoredSet;
using testing::InSet;
using testing::RandomScale;
using testing::RandomSet;
using testing::ShapeKind;

TEST(Ellipsoid, ConstructorChecksItsInvariants) {
  EXPECT_THROW(Ellipsoid(Vec::Zero(2), Mat::Identity(3, 3)), std::invalid_argument);
  Mat asym(2, 2);
  asym << 1, 0.5, 0, 1;
  EXPECT_THROW(Ellipsoid(Vec::Zero(2), asym), std::invalid_argument);
  Mat indefinite(2, 2);
  indefinite << 1, 0, 0, -0.1;
  EXPECT_THROW(Ellipsoid(Vec::Zero(2), indefinite), std::invalid_argument);
  Mat nan = Mat::Identity(2, 2);
  nan(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Ellipsoid(Vec::Zero(2), nan), std::invalid_argument);
  Vec inf_center = Vec::Zero(2);
  inf_center(1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(Ellipsoid(inf_center, Mat::Identity(2, 2)), std::invalid_argument);
  EXPECT_THROW(Ellipsoid::Ball(Vec::Zero(2), -1), std::invalid_argument);
  // A PSD singular shape is fine; a tiny asymmetry is removed.
  Mat near_sym(2, 2);
  near_sym << 1, 1e-13, 0, 0;
  const Ellipsoid flat(Vec::Zero(2), near_sym);
  EXPECT_EQ(flat.shape()(0, 1), flat.shape()(1, 0));
}

TEST(Ellipsoid, BoundaryPointsAreAtDistanceOne) {
  Rng rng = MakeRng(1, {});
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 12;
    const double scale = RandomScale(rng);
    const FactoredSet s =
        RandomSet(rng, n, trial % 2 ? ShapeKind::kFull : ShapeKind::kIllConditioned, scale);
    const Ellipsoid e = s.set();
    const Vec x = BoundaryPoint(rng, s);
    EXPECT_NEAR(e.NormalizedDistance(x), 1.0, 1e-9) << "n=" << n << " scale=" << scale;
    EXPECT_TRUE(e.Contains(x));
    EXPECT_FALSE(e.Contains(s.center + 1.001 * (x - s.center)));
    EXPECT_TRUE(e.Contains(s.center + 0.999 * (x - s.center)));
    EXPECT_EQ(e.NormalizedDistance(s.center), 0.0);
  }
}

TEST(Ellipsoid, FlatSetsContainTheirComputedPointsButNotPointsOffTheFlat) {
  Rng rng = MakeRng(2, {});
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 11;
    const double scale = RandomScale(rng);
    const ShapeKind kind = trial % 3 == 0   ? ShapeKind::kSegment
                           : trial % 3 == 1 ? ShapeKind::kRankDeficient
                                            : ShapeKind::kAxisFlat;
    FactoredSet s = RandomSet(rng, n, kind, scale);
    // Far from the origin too: the round-off of x - c then dominates.
    if (trial % 4 == 0) s.center *= 1e3;
    const Ellipsoid e = s.set();
    const Vec x = BoundaryPoint(rng, s);
    EXPECT_TRUE(InSet(e, x)) << testing::ShapeKindName(kind) << " n=" << n << " scale=" << scale;
    // F has full column rank for these two kinds, so c + F u (|u| = 1) is on the boundary, up to
    // the position resolution (relative (1e-8 |x| / semi-axis)^2, up to ~1e-7 here).
    if (kind != ShapeKind::kAxisFlat) {
      EXPECT_NEAR(e.NormalizedDistance(x), 1.0, 1e-6);
    }
    // A direction orthogonal to the range of F.
    Eigen::JacobiSVD<Mat> svd(s.factor, Eigen::ComputeFullU);
    const int rank = static_cast<int>(svd.rank());
    if (rank == n) continue;
    const Vec off = svd.matrixU().col(n - 1);
    const double size = std::max(std::sqrt(e.shape().trace()), scale);
    EXPECT_EQ(e.NormalizedDistance(s.center + 1e-4 * size * off),
              std::numeric_limits<double>::infinity());
    EXPECT_FALSE(e.Contains(x + 1e-4 * size * off));
  }
}

TEST(Ellipsoid, ZeroShapeIsAPoint) {
  for (double scale : {1e-6, 1.0, 1e6}) {
    const Vec c = Vec::Constant(3, 0.7 * scale);
    const Ellipsoid point(c, Mat::Zero(3, 3));
    EXPECT_EQ(point.NormalizedDistance(c), 0.0);
    EXPECT_TRUE(point.Contains(c));
    Vec x = c;
    x(1) += 1e-6 * scale;
    EXPECT_FALSE(point.Contains(x));
    EXPECT_EQ(point.Trace(), 0.0);
  }
  const Ellipsoid origin(2);
  EXPECT_TRUE(origin.Contains(Vec::Zero(2)));
  EXPECT_FALSE(origin.Contains(Vec::Constant(2, 1e-300)));
}

TEST(Ellipsoid, LogVolumeMatchesKnownValues) {
  EXPECT_NEAR(Ellipsoid::Ball(Vec::Zero(1), 1).LogVolume(), std::log(2.0), 1e-12);
  EXPECT_NEAR(Ellipsoid::Ball(Vec::Zero(2), 1).LogVolume(), std::log(M_PI), 1e-12);
  EXPECT_NEAR(Ellipsoid::Ball(Vec::Zero(3), 2).LogVolume(), std::log(4.0 / 3 * M_PI * 8), 1e-12);
  Mat shape(2, 2);
  shape << 4, 0, 0, 9;  // semi-axes 2 and 3: area 6 pi
  EXPECT_NEAR(Ellipsoid(Vec::Ones(2), shape).LogVolume(), std::log(6 * M_PI), 1e-12);
  Mat flat(2, 2);
  flat << 1, 1, 1, 1;
  EXPECT_EQ(Ellipsoid(Vec::Zero(2), flat).LogVolume(), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(Ellipsoid(3).LogVolume(), -std::numeric_limits<double>::infinity());
}

TEST(Ellipsoid, SupportFunctionIsTheMaximumOverTheSet) {
  Rng rng = MakeRng(3, {});
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 1 + trial % 6;
    const FactoredSet s = RandomSet(rng, n, testing::RandomKind(rng), 1.0);
    const Ellipsoid e = s.set();
    const Vec d = testing::RandomGaussian(rng, n, 1);
    const double h = e.Support(d);
    double best = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < 2000; ++i) {
      const double value = d.dot(BoundaryPoint(rng, s));
      EXPECT_LE(value, h + 1e-9 * (1 + std::abs(h)));
      best = std::max(best, value);
    }
    // The maximiser c + P d / sqrt(d^T P d) attains it.
    const double spread = d.dot(e.shape() * d);
    if (spread > 0) {
      const Vec argmax = s.center + e.shape() * d / std::sqrt(spread);
      EXPECT_NEAR(d.dot(argmax), h, 1e-9 * (1 + std::abs(h)));
      EXPECT_TRUE(InSet(e, argmax));
    }
  }
}

TEST(Ellipsoid, AffineMapContainsTheImageOfEveryBoundaryPoint) {
  Rng rng = MakeRng(4, {});
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 12;
    const int rows = 1 + static_cast<int>(Uniform(rng, 0, 12));
    const double scale = RandomScale(rng);
    const testing::ShapeKind kind = testing::RandomKind(rng);
    const FactoredSet s = RandomSet(rng, n, kind, scale);
    // Singular values in [0.5, 2]: the map itself adds little ill-conditioning to the check.
    const Mat u = testing::RandomOrthogonal(rng, rows);
    const Mat v = testing::RandomOrthogonal(rng, n);
    Mat sigma = Mat::Zero(rows, n);
    for (int i = 0; i < std::min(rows, n); ++i) sigma(i, i) = Uniform(rng, 0.5, 2);
    Mat a = u * sigma * v.transpose();
    if (trial % 5 == 0) a.col(0).setZero();  // singular map
    const Vec b = scale * testing::RandomGaussian(rng, rows, 1);
    const Ellipsoid image = s.set().AffineMap(a, b);
    ASSERT_EQ(image.dim(), rows);
    for (int i = 0; i < 20; ++i) {
      const Vec x = BoundaryPoint(rng, s);
      EXPECT_TRUE(InSet(image, a * x + b)) << testing::ShapeKindName(kind) << " n=" << n;
    }
    // Exact: the support functions agree, h_{AE+b}(d) = h_E(A^T d) + b^T d.
    const Vec d = testing::RandomGaussian(rng, rows, 1);
    const Vec at_d = a.transpose() * d;
    EXPECT_NEAR(image.Support(d), s.set().Support(at_d) + b.dot(d),
                1e-9 * (std::abs(image.Support(d)) + scale * d.norm() * (1 + a.norm())));
  }
  EXPECT_THROW(Ellipsoid(2).AffineMap(Mat::Identity(3, 3), Vec::Zero(3)), std::invalid_argument);
}

TEST(Ellipsoid, BoundingBoxIsTight) {
  Rng rng = MakeRng(5, {});
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 1 + trial % 8;
    const FactoredSet s = RandomSet(rng, n, testing::RandomKind(rng), RandomScale(rng));
    const Ellipsoid e = s.set();
    const Box box = e.BoundingBox();
    for (int i = 0; i < 50; ++i) EXPECT_TRUE(box.Contains(BoundaryPoint(rng, s), 1e-12));
    for (int i = 0; i < n; ++i) {
      const Vec unit = Vec::Unit(n, i);
      EXPECT_NEAR(box.upper()(i), e.Support(unit), 1e-12 * (1 + std::abs(box.upper()(i))));
      EXPECT_NEAR(box.lower()(i), -e.Support(-unit), 1e-12 * (1 + std::abs(box.lower()(i))));
    }
  }
}

}  // namespace
}  // namespace bb
