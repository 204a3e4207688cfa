// The one PSD factor: principal semi-axes on the range of P (rank rule, order, scales from 1e-300
// to the largest double) and the covering factor whose widening the sm-sdp verification relies on.
#include "bb/core/psd_factor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "bb/core/ellipsoid.h"
#include "bb/core/random.h"
#include "support/random_matrices.h"

namespace bb {
namespace {

using ::bb::testing::RandomGaussian;

// |L L^T - P| relative to |P|: an eigendecomposition reproduces P to a few n eps |P|; 1e3 eps
// leaves room for n = 6 and the conditioning of the random factors without hiding a wrong factor
// (a missing or misscaled axis is an O(1) error).
constexpr double kReproduceTol = 1e3 * std::numeric_limits<double>::epsilon();

double RelativeError(const Mat& factor, const Mat& shape) {
  return (factor * factor.transpose() - shape).norm() / shape.norm();
}

TEST(PsdRangeFactor, RankDeficientShapeKeepsItsRange) {
  Rng rng = MakeRng(1, {});
  for (int rank = 1; rank <= 5; ++rank) {
    const Mat f = RandomGaussian(rng, 6, rank);
    const Mat shape = f * f.transpose();
    const Mat axes = PsdRangeFactor(shape);
    ASSERT_EQ(axes.rows(), 6);
    EXPECT_EQ(axes.cols(), rank);
    EXPECT_LT(RelativeError(axes, shape), kReproduceTol) << "rank " << rank;
    for (Eigen::Index k = 1; k < axes.cols(); ++k) {
      EXPECT_GE(axes.col(k - 1).norm(), axes.col(k).norm()) << "largest semi-axis first";
    }
  }
}

TEST(PsdRangeFactor, DropsEigenvaluesBelowTheRankTolerance) {
  // Eigenvalues 1, 1e-13 (below kRankTol = 1e-12 of the largest: flat) and 1e-11 (kept).
  const Mat shape = Vec(Eigen::Vector3d(1.0, 1e-13, 1e-11)).asDiagonal();
  const Mat axes = PsdRangeFactor(shape);
  ASSERT_EQ(axes.cols(), 2);
  EXPECT_DOUBLE_EQ(axes.col(0).norm(), 1.0);
  EXPECT_DOUBLE_EQ(axes.col(1).norm(), std::sqrt(1e-11));
}

TEST(PsdRangeFactor, ZeroAndEmptyShapesHaveNoAxes) {
  EXPECT_EQ(PsdRangeFactor(Mat::Zero(3, 3)).cols(), 0);
  EXPECT_EQ(PsdRangeFactor(Mat::Zero(3, 3)).rows(), 3);
  EXPECT_EQ(PsdRangeFactor(-Mat::Identity(2, 2)).cols(), 0);
  EXPECT_EQ(PsdRangeFactor(Mat(0, 0)).size(), 0);
}

TEST(PsdRangeFactor, ReadsTheSymmetricPart) {
  Mat shape(2, 2);
  shape << 2, 1.5, 0.5, 2;  // symmetric part [[2, 1], [1, 2]]
  Mat symmetric(2, 2);
  symmetric << 2, 1, 1, 2;
  EXPECT_LT(RelativeError(PsdRangeFactor(shape), symmetric), kReproduceTol);
}

TEST(PsdRangeFactor, TinyAndHugeScales) {
  Rng rng = MakeRng(2, {});
  const Mat f = RandomGaussian(rng, 4, 3);
  const Mat unit = f * f.transpose() / (f * f.transpose()).cwiseAbs().maxCoeff();
  // 1e-300: the eigenvalues are near the smallest normal numbers; 8e307: near the largest.
  for (const double scale : {1e-300, 1e-150, 1.0, 1e150, 1e300, 8e307}) {
    const Mat shape = scale * unit;
    const Mat axes = PsdRangeFactor(shape);
    ASSERT_TRUE(axes.allFinite()) << "scale " << scale;
    EXPECT_EQ(axes.cols(), 3) << "scale " << scale;
    // Compared at unit scale: L L^T itself overflows for the largest scales.
    const Mat unit_axes = axes / std::sqrt(scale);
    EXPECT_LT(RelativeError(unit_axes, unit), kReproduceTol) << "scale " << scale;
  }
  // Entries above half the largest double: (P + P^T) / 2 summed first is infinite there.
  const Mat huge = Vec(Eigen::Vector3d(1.5e308, 0.75e308, 0.0)).asDiagonal();
  const Mat axes = PsdRangeFactor(huge);
  ASSERT_TRUE(axes.allFinite());
  ASSERT_EQ(axes.cols(), 2);
  EXPECT_DOUBLE_EQ(axes.col(0).norm(), std::sqrt(1.5e308));
  EXPECT_DOUBLE_EQ(axes.col(1).norm(), std::sqrt(0.75e308));
}

// u^T G G^T u - u^T P u for a unit u, in long double: the covering property G G^T >= P along u,
// evaluated with 11 more bits than the factor was computed with.
long double CoverMargin(const Mat& g, const Mat& shape, const Vec& u) {
  long double cover = 0;
  for (Eigen::Index j = 0; j < g.cols(); ++j) {
    long double gu = 0;
    for (Eigen::Index i = 0; i < g.rows(); ++i) gu += static_cast<long double>(g(i, j)) * u(i);
    cover += gu * gu;
  }
  long double form = 0;
  for (Eigen::Index i = 0; i < shape.rows(); ++i) {
    for (Eigen::Index j = 0; j < shape.cols(); ++j) {
      form += static_cast<long double>(u(i)) * shape(i, j) * u(j);
    }
  }
  return cover - form;
}

TEST(PsdCoveringFactor, CoversEveryDirectionOfThinShapes) {
  // Rotated shapes with semi-axes down to 1e-12 of the largest: along the thin directions the
  // eigendecomposition's residual (~n eps |P|) exceeds the width itself, and only the widening
  // keeps G G^T >= P.
  Rng rng = MakeRng(3, {});
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 2 + trial % 4;
    const Mat q = ::bb::testing::RandomOrthogonal(rng, n);
    Vec axes(n);
    for (int i = 0; i < n; ++i) axes(i) = std::pow(10.0, -12.0 * i / (n - 1));
    const Mat shape = q * axes.cwiseAbs2().asDiagonal() * q.transpose();
    const Mat g = PsdCoveringFactor(shape);
    ASSERT_EQ(g.cols(), n);
    // The thin directions themselves, then random ones.
    for (int i = 0; i < n; ++i) EXPECT_GE(CoverMargin(g, shape, q.col(i)), 0) << "axis " << i;
    for (int k = 0; k < 50; ++k) {
      Vec u = RandomGaussian(rng, n, 1);
      u.normalize();
      EXPECT_GE(CoverMargin(g, shape, u), 0);
    }
    // Widened by about 2 |R| only: not grossly larger than P.
    EXPECT_LT((g * g.transpose() - shape).norm(), 1e-12 * shape.norm());
  }
}

TEST(PsdCoveringFactor, SingularShapeIsCoveredToo) {
  Mat shape = Mat::Zero(3, 3);
  shape(0, 0) = 4;
  const Mat g = PsdCoveringFactor(shape);
  EXPECT_GE(CoverMargin(g, shape, Vec::Unit(3, 0)), 0);
  EXPECT_NEAR((g * g.transpose())(0, 0), 4, 1e-13);
}

}  // namespace
}  // namespace bb
