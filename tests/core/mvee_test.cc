// Tests of the minimum-volume enclosing ellipsoid (core/src/mvee.cc): analytic optima, the
// near-optimality certificate, containment of every point on random clouds at tiny and huge
// scales, degenerate clouds, and the allocation-free solver.
#include "bb/core/mvee.h"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <string>

#include "bb/core/box.h"
#include "bb/core/random.h"
#include "core/set_sampling.h"
#include "support/alloc_counter.h"

namespace bb {
namespace {

using testing::InSet;
using testing::RandomGaussian;
using testing::RandomOrthogonal;

// All 2^n vertices of the box c +- q.
Mat BoxVertices(const Vec& c, const Vec& q) {
  const int n = static_cast<int>(c.size());
  Mat v(n, 1 << n);
  for (int k = 0; k < (1 << n); ++k) {
    for (int i = 0; i < n; ++i) v(i, k) = c(i) + (((k >> i) & 1) ? q(i) : -q(i));
  }
  return v;
}

// log(vol(a) / vol(b)) = 1/2 log(det P_a / det P_b), for full-rank shapes.
double LogVolumeRatio(const Ellipsoid& a, const Ellipsoid& b) {
  return 0.5 * (std::log(a.shape().determinant()) - std::log(b.shape().determinant()));
}

double MaxDistance(const Ellipsoid& e, const Mat& points) {
  double d = 0;
  for (int i = 0; i < points.cols(); ++i) d = std::max(d, e.NormalizedDistance(points.col(i)));
  return d;
}

::testing::AssertionResult ContainsAll(const Ellipsoid& e, const Mat& points) {
  for (int i = 0; i < points.cols(); ++i) {
    auto in = InSet(e, points.col(i));
    if (!in) return in << " (point " << i << " of " << points.cols() << ")";
  }
  return ::testing::AssertionSuccess();
}

TEST(MveeTest, BoxVerticesGiveTheKnownEllipsoid) {
  // By symmetry the MVEE of a box's vertices is E(c, n diag(q_i^2)) (box.h); rotating and
  // shifting the vertices moves it along (affine equivariance).
  Rng rng = MakeRng(1, {});
  const MveeOptions options{.tolerance = 1e-10};
  for (int n : {1, 2, 3, 4, 6}) {
    for (int trial = 0; trial < 3; ++trial) {
      const Vec c = 10 * RandomGaussian(rng, n, 1);
      Vec q(n);
      for (int i = 0; i < n; ++i) q(i) = std::pow(10.0, Uniform(rng, -1, 1));
      const Mat rot = RandomOrthogonal(rng, n);
      const Mat vertices = (rot * BoxVertices(Vec::Zero(n), q)).colwise() + c;
      MveeReport report;
      const Ellipsoid e = MinVolumeEnclosingEllipsoid(vertices, options, &report);
      const Mat expected = rot * (n * q.array().square()).matrix().asDiagonal() * rot.transpose();
      const std::string where = "n=" + std::to_string(n) + " trial=" + std::to_string(trial);
      EXPECT_TRUE(report.converged) << where;
      EXPECT_EQ(report.rank, n) << where;
      // A volume within (1 + 1e-10)^(n/2) of the optimum pins the shape to ~sqrt(1e-10) = 1e-5
      // relative (log det is strongly concave around its maximiser); 1e-4 leaves margin.
      EXPECT_LT((e.shape() - expected).norm(), 1e-4 * expected.norm()) << where;
      EXPECT_LT((e.center() - c).norm(), 1e-4 * q.maxCoeff()) << where;
      EXPECT_TRUE(ContainsAll(e, vertices)) << where;
      // Every vertex is a support point: all lie on the boundary.
      for (int k = 0; k < vertices.cols(); ++k) {
        EXPECT_NEAR(e.NormalizedDistance(vertices.col(k)), 1, 1e-4) << where;
      }
      const double log_ratio = LogVolumeRatio(e, Ellipsoid(c, expected));
      EXPECT_GE(log_ratio, -1e-9) << where;  // never below the optimum
      EXPECT_LE(log_ratio, std::log(report.volume_ratio_bound) + 1e-12) << where;
    }
  }
}

TEST(MveeTest, PointsOnAnEllipsoidBoundaryGiveThatEllipsoid) {
  // The cross-polytope +-e_i has the unit ball as MVEE (hyperoctahedral symmetry); extra points
  // on the sphere keep it (the ball contains them and is optimal for a subset). Mapped through
  // E(c, F F^T): that ellipsoid. In 2-D also a regular polygon (an odd one has no opposite pairs).
  Rng rng = MakeRng(2, {});
  const MveeOptions options{.tolerance = 1e-10};
  for (int n : {2, 3, 5}) {
    for (int trial = 0; trial < 3; ++trial) {
      const Vec c = RandomGaussian(rng, n, 1);
      const Mat f = RandomGaussian(rng, n, n) + 2 * Mat::Identity(n, n);
      const int extra = 40;
      Mat z(n, 2 * n + extra);
      z.leftCols(n) = Mat::Identity(n, n);
      z.middleCols(n, n) = -Mat::Identity(n, n);
      for (int k = 0; k < extra; ++k) z.col(2 * n + k) = UniformOnSphere(rng, n);
      if (n == 2) {
        const double phase = Uniform(rng, 0, 1);
        for (int k = 0; k < 7; ++k) {
          const double a = 2 * std::numbers::pi * (k + phase) / 7;
          z.col(2 * n + k) << std::cos(a), std::sin(a);
        }
      }
      const Mat points = (f * z).colwise() + c;
      MveeReport report;
      const Ellipsoid e = MinVolumeEnclosingEllipsoid(points, options, &report);
      const Ellipsoid expected(c, f * f.transpose());
      const std::string where = "n=" + std::to_string(n) + " trial=" + std::to_string(trial);
      EXPECT_TRUE(report.converged) << where;
      EXPECT_LT((e.shape() - expected.shape()).norm(), 1e-4 * expected.shape().norm()) << where;
      EXPECT_TRUE(ContainsAll(e, points)) << where;
      const double log_ratio = LogVolumeRatio(e, expected);
      EXPECT_GE(log_ratio, -1e-9) << where;
      EXPECT_LE(log_ratio, std::log(report.volume_ratio_bound) + 1e-12) << where;
    }
  }
}

TEST(MveeTest, VolumeIsWithinTheStatedBoundOfTheOptimum) {
  // The stopping rule certifies vol <= (1 + tol)^(n/2) vol(MVEE) (mvee.h). Against the analytic
  // optimum of box vertices plus random interior points (they do not change the MVEE), for loose
  // tolerances where the bound is not trivially met.
  Rng rng = MakeRng(3, {});
  for (double tol : {1e-1, 1e-2, 1e-3, 1e-5}) {
    for (int n : {2, 4, 7}) {
      const Vec q = (Vec::Random(n).array() + 2).matrix();
      Mat points(n, (1 << n) + 200);
      points.leftCols(1 << n) = BoxVertices(Vec::Zero(n), q);
      for (int k = 0; k < 200; ++k) {
        for (int i = 0; i < n; ++i) points(i, (1 << n) + k) = Uniform(rng, -q(i), q(i));
      }
      MveeReport report;
      const Ellipsoid e = MinVolumeEnclosingEllipsoid(points, {.tolerance = tol}, &report);
      const Ellipsoid optimum(Vec::Zero(n), (n * q.array().square()).matrix().asDiagonal());
      const std::string where = "tol=" + std::to_string(tol) + " n=" + std::to_string(n);
      ASSERT_TRUE(report.converged) << where;
      const double stated = 0.5 * n * std::log1p(tol) + 0.5 * n * kMveeScaleSlack;
      EXPECT_LE(std::log(report.volume_ratio_bound), stated + 1e-12) << where;
      const double log_ratio = LogVolumeRatio(e, optimum);
      EXPECT_GE(log_ratio, -1e-9) << where;
      EXPECT_LE(log_ratio, std::log(report.volume_ratio_bound) + 1e-12) << where;
      EXPECT_TRUE(ContainsAll(e, points)) << where;
    }
  }
}

enum class Cloud { kGaussian, kUniformBox, kAnisotropic, kHeavyTailed, kSimplex };

Mat RandomCloud(Rng& rng, Cloud kind, int n, int m, double scale) {
  Mat p(n, m);
  switch (kind) {
    case Cloud::kGaussian:
      p = RandomGaussian(rng, n, m);
      break;
    case Cloud::kUniformBox:
      for (int j = 0; j < m; ++j) {
        for (int i = 0; i < n; ++i) p(i, j) = Uniform(rng, -1, 1);
      }
      break;
    case Cloud::kAnisotropic: {
      // Axis spreads over two decades (above the flat cut), rotated.
      Vec axes(n);
      for (int i = 0; i < n; ++i) axes(i) = std::pow(10.0, -Uniform(rng, 0, 2));
      p = RandomOrthogonal(rng, n) * axes.asDiagonal() * RandomGaussian(rng, n, m);
      break;
    }
    case Cloud::kHeavyTailed:  // Cauchy-like: a few far outliers carry the hull
      for (int j = 0; j < m; ++j) {
        for (int i = 0; i < n; ++i)
          p(i, j) = std::tan(std::numbers::pi * Uniform(rng, -0.49, 0.49));
      }
      break;
    case Cloud::kSimplex:  // n + 1 affinely independent points (the MVEE touches all)
      p = RandomGaussian(rng, n, n + 1);
      break;
  }
  return scale * ((p.colwise() + 3 * Vec::Ones(n)).eval());  // offset from the origin too
}

TEST(MveeTest, RandomCloudsAreEnclosedAtTinyAndHugeScales) {
  Rng rng = MakeRng(4, {});
  int cases = 0;
  for (double scale : {1e-9, 1.0, 1e9}) {
    for (int n : {1, 2, 3, 5, 8}) {
      for (Cloud kind : {Cloud::kGaussian, Cloud::kUniformBox, Cloud::kAnisotropic,
                         Cloud::kHeavyTailed, Cloud::kSimplex}) {
        for (int m : {n + 1, 30, 400}) {
          if (kind == Cloud::kSimplex && m != n + 1) continue;
          const Mat points = RandomCloud(rng, kind, n, m, scale);
          for (double tol : {1e-2, 1e-7}) {
            MveeReport report;
            const Ellipsoid e = MinVolumeEnclosingEllipsoid(points, {.tolerance = tol}, &report);
            const std::string where = "scale=" + std::to_string(scale) + " n=" + std::to_string(n) +
                                      " kind=" + std::to_string(static_cast<int>(kind)) +
                                      " m=" + std::to_string(m) + " tol=" + std::to_string(tol);
            ASSERT_TRUE(ContainsAll(e, points)) << where;
            // The scaling is exact: the farthest point is on the boundary.
            EXPECT_GT(MaxDistance(e, points), 1 - 1e-6) << where;
            EXPECT_TRUE(IsSymmetricPsd(e.shape())) << where;
            EXPECT_TRUE(report.converged) << where;
            if (report.rank == n) {
              EXPECT_LE(std::log(report.volume_ratio_bound),
                        0.5 * n * (std::log1p(tol) + kMveeScaleSlack) + 1e-12)
                  << where;
            }
            ++cases;
          }
        }
      }
    }
  }
  EXPECT_GT(cases, 150);
}

TEST(MveeTest, TighterToleranceNeverIncreasesTheCertifiedVolumeMuch) {
  // Two runs on the same cloud: the loose one's volume is within its certificate of the tight
  // one's (which is >= the optimum), and the tight one is never larger than the loose one beyond
  // the tight certificate.
  Rng rng = MakeRng(5, {});
  for (int n : {2, 4, 6}) {
    const Mat points = RandomCloud(rng, Cloud::kGaussian, n, 500, 1.0);
    MveeReport loose_report, tight_report;
    const Ellipsoid loose = MinVolumeEnclosingEllipsoid(points, {.tolerance = 1e-2}, &loose_report);
    const Ellipsoid tight = MinVolumeEnclosingEllipsoid(points, {.tolerance = 1e-9}, &tight_report);
    const double log_ratio = LogVolumeRatio(loose, tight);
    EXPECT_LE(log_ratio, std::log(loose_report.volume_ratio_bound) + 1e-12) << n;
    EXPECT_GE(log_ratio, -std::log(tight_report.volume_ratio_bound) - 1e-12) << n;
  }
}

TEST(MveeTest, CoincidentPointsGiveThePoint) {
  for (double scale : {0.0, 1e-9, 1.0, 1e9}) {
    const Vec x = scale * Vec::LinSpaced(3, 1, 3);
    const Mat points = x.replicate(1, 5);
    MveeReport report;
    const Ellipsoid e = MinVolumeEnclosingEllipsoid(points, {}, &report);
    EXPECT_EQ(report.rank, 0);
    EXPECT_EQ(e.center(), x);
    EXPECT_EQ(e.Trace(), 0);
    EXPECT_TRUE(ContainsAll(e, points));
    // A single point is the same case.
    const Ellipsoid single = MinVolumeEnclosingEllipsoid(x);
    EXPECT_EQ(single.center(), x);
    EXPECT_EQ(single.Trace(), 0);
  }
}

TEST(MveeTest, PointsOnALineOrAPlaneAreEnclosed) {
  Rng rng = MakeRng(6, {});
  for (double scale : {1e-9, 1.0, 1e9}) {
    // A segment in R^3: the MVEE within the line is the segment itself, half-length L / 2.
    const Vec a = scale * RandomGaussian(rng, 3, 1);
    const Vec dir = RandomGaussian(rng, 3, 1).normalized();
    const double length = 2 * scale;
    Mat line(3, 50);
    for (int k = 0; k < 50; ++k) line.col(k) = a + length * (k / 49.0) * dir;
    MveeReport report;
    const Ellipsoid e = MinVolumeEnclosingEllipsoid(line, {.tolerance = 1e-9}, &report);
    EXPECT_EQ(report.rank, 1) << scale;
    EXPECT_TRUE(ContainsAll(e, line)) << scale;
    EXPECT_NEAR(std::sqrt(dir.dot(e.shape() * dir)), length / 2, 1e-6 * length) << scale;
    EXPECT_LT((e.center() - (a + length / 2 * dir)).norm(), 1e-6 * length) << scale;
    // Across the line the semi-axes are the regularisation, small against the length.
    EXPECT_LT(e.Trace() - dir.dot(e.shape() * dir), 1e-4 * length * length) << scale;

    // Vertices of a square in a plane of R^3 plus random points inside it: within the plane the
    // MVEE is the square's circumscribed disc, E(c, 2 diag(q^2)) in the plane's coordinates.
    const Mat frame = RandomOrthogonal(rng, 3);
    const Vec q(Eigen::Vector2d(1.5, 0.5) * scale);
    Mat square(2, 4 + 30);
    square.leftCols(4) = BoxVertices(Vec::Zero(2), q);
    for (int k = 0; k < 30; ++k)
      square.col(4 + k) << Uniform(rng, -q(0), q(0)), Uniform(rng, -q(1), q(1));
    const Mat plane = (frame.leftCols(2) * square).colwise() + a;
    const Ellipsoid p = MinVolumeEnclosingEllipsoid(plane, {.tolerance = 1e-10}, &report);
    EXPECT_EQ(report.rank, 2) << scale;
    EXPECT_TRUE(ContainsAll(p, plane)) << scale;
    const Mat in_plane = frame.leftCols(2).transpose() * p.shape() * frame.leftCols(2);
    const Mat expected = (2 * q.array().square()).matrix().asDiagonal();
    EXPECT_LT((in_plane - expected).norm(), 1e-4 * expected.norm()) << scale;
  }
}

TEST(MveeTest, FewerPointsThanDimensionsAndNearFlatCloudsAreEnclosed) {
  Rng rng = MakeRng(7, {});
  for (double scale : {1e-9, 1.0, 1e9}) {
    for (int n : {3, 6}) {
      for (int m = 2; m <= n; ++m) {  // affine dimension m - 1 < n
        const Mat points = RandomCloud(rng, Cloud::kGaussian, n, m, scale);
        MveeReport report;
        const Ellipsoid e = MinVolumeEnclosingEllipsoid(points, {}, &report);
        EXPECT_EQ(report.rank, m - 1) << scale << " " << n << " " << m;
        EXPECT_TRUE(ContainsAll(e, points)) << scale << " " << n << " " << m;
      }
      // Thickness 1e-12 of the spread across one axis (below the flat cut), and exactly 1e-3
      // (on it): both enclosed, both full-rank shapes.
      for (double thickness : {1e-12, 1e-6, 1e-3, 3e-3}) {
        Mat points = RandomCloud(rng, Cloud::kGaussian, n, 200, 1.0);
        points.row(n - 1) *= thickness;
        points = (RandomOrthogonal(rng, n) * points) * scale;
        points.colwise() += scale * Vec::Ones(n);
        MveeReport report;
        const Ellipsoid e = MinVolumeEnclosingEllipsoid(points, {}, &report);
        EXPECT_TRUE(ContainsAll(e, points)) << scale << " " << n << " " << thickness;
        EXPECT_GT(e.LogVolume(), -std::numeric_limits<double>::infinity());
      }
    }
  }
}

TEST(MveeTest, DuplicatedPointsChangeNothing) {
  const Vec q = Eigen::Vector3d(1, 2, 0.5);
  const Mat vertices = BoxVertices(Vec::Zero(3), q);
  Mat repeated(3, 8 * 5);
  for (int k = 0; k < 5; ++k) repeated.middleCols(8 * k, 8) = vertices;
  const Ellipsoid e = MinVolumeEnclosingEllipsoid(repeated, {.tolerance = 1e-10});
  const Mat expected = (3 * q.array().square()).matrix().asDiagonal();
  EXPECT_LT((e.shape() - expected).norm(), 1e-4 * expected.norm());
  EXPECT_TRUE(ContainsAll(e, repeated));
}

TEST(MveeTest, IterationCapStillEncloses) {
  Rng rng = MakeRng(9, {});
  const Mat points = RandomCloud(rng, Cloud::kHeavyTailed, 4, 300, 1.0);
  MveeReport report;
  const Ellipsoid e =
      MinVolumeEnclosingEllipsoid(points, {.tolerance = 1e-12, .max_iterations = 3}, &report);
  EXPECT_FALSE(report.converged);
  EXPECT_EQ(report.iterations, 3);
  EXPECT_TRUE(ContainsAll(e, points));
  // The certificate is valid for any weights: against a converged run (whose volume is at least
  // the optimum's), the early result is within it.
  MveeReport tight_report;
  const Ellipsoid tight = MinVolumeEnclosingEllipsoid(points, {.tolerance = 1e-10}, &tight_report);
  EXPECT_TRUE(std::isfinite(report.volume_ratio_bound));
  EXPECT_GT(report.volume_ratio_bound, std::pow(1 + 1e-12, 2));
  EXPECT_LE(LogVolumeRatio(e, tight), std::log(report.volume_ratio_bound) + 1e-12);
}

TEST(MveeTest, SolverIsAllocationFreeAndReusable) {
  Rng rng = MakeRng(10, {});
  const int n = 4;
  MveeSolver solver(n, 2000);
  Ellipsoid out(n);
  const Mat full = RandomCloud(rng, Cloud::kGaussian, n, 2000, 1.0);
  Mat flat = full;
  flat.row(2).setZero();
  const Mat point = Vec::Ones(n).replicate(1, 10);
  const Mat few_pts = full.leftCols(20);
  for (const Mat* cloud : std::initializer_list<const Mat*>{&full, &flat, &point, &few_pts}) {
    const MveeOptions options{.tolerance = 1e-4};
    const Ellipsoid reference = MinVolumeEnclosingEllipsoid(*cloud, options);
    testing::AllocationScope scope;
    solver.Compute(*cloud, options, &out);
    EXPECT_EQ(scope.count(), 0) << cloud->cols();
    // The same answer as a fresh solver: no state leaks between calls.
    EXPECT_EQ(out.center(), reference.center());
    EXPECT_EQ(out.shape(), reference.shape());
  }
}

TEST(MveeTest, MisuseThrows) {
  MveeSolver solver(2, 10);
  Ellipsoid out(2);
  EXPECT_THROW(solver.Compute(Mat::Zero(3, 4), {}, &out), std::invalid_argument);
  EXPECT_THROW(solver.Compute(Mat::Zero(2, 11), {}, &out), std::invalid_argument);
  EXPECT_THROW(solver.Compute(Mat::Zero(2, 0), {}, &out), std::invalid_argument);
  Mat nan = Mat::Zero(2, 3);
  nan(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(solver.Compute(nan, {}, &out), std::invalid_argument);
  EXPECT_THROW(solver.Compute(Mat::Zero(2, 3), {.tolerance = 0}, &out), std::invalid_argument);
  EXPECT_THROW(solver.Compute(Mat::Zero(2, 3), {.max_iterations = -1}, &out),
               std::invalid_argument);
  EXPECT_THROW(MveeSolver(0, 3), std::invalid_argument);
}

}  // namespace
}  // namespace bb
