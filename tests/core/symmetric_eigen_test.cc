// SymmetricEigenSolver: Eigen's eigenvalues bit for bit at n >= 3, exact closed forms at n <= 2,
// small residuals and orthonormal vectors at every size, failures on non-finite input, and no
// allocation after construction.
#include "bb/core/symmetric_eigen.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "bb/core/random.h"
#include "support/alloc_counter.h"

namespace bb {
namespace {

Mat RandomSymmetric(Rng& rng, int n, double scale) {
  Mat b(n, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) b(i, j) = StandardNormal(rng);
  }
  return scale * (b + b.transpose());
}

TEST(SymmetricEigenSolverTest, DecomposesAtEverySizeAndScale) {
  Rng rng = MakeRng(3, {});
  for (int n = 1; n <= 12; ++n) {
    for (double scale : {1e-150, 1e-8, 1.0, 1e8, 1e150}) {
      const Mat a = RandomSymmetric(rng, n, scale);
      SymmetricEigenSolver solver(n);
      ASSERT_TRUE(solver.Compute(a)) << n;
      const Mat& v = solver.eigenvectors();
      const Vec& d = solver.eigenvalues();
      // Backward stable: residual and loss of orthogonality within a small multiple of n eps |A|
      // (the Householder and QR rotations each contribute O(eps)); 64 n eps leaves room.
      const double tol = 64 * n * std::numeric_limits<double>::epsilon();
      EXPECT_LE((a * v - v * d.asDiagonal()).norm(), tol * a.norm()) << n << " " << scale;
      EXPECT_LE((v.transpose() * v - Mat::Identity(n, n)).norm(), tol) << n << " " << scale;
      if (n >= 3) {
        // The same algorithm as Eigen's own solver on the same input: identical eigenvalues.
        Eigen::SelfAdjointEigenSolver<Mat> reference(a);
        EXPECT_EQ(d, reference.eigenvalues()) << n << " " << scale;
      }
    }
  }
}

TEST(SymmetricEigenSolverTest, ClosedFormsAreExactOnDiagonalAndZeroInput) {
  SymmetricEigenSolver two(2);
  Mat a{{3.0, 0.0}, {0.0, -2.0}};
  ASSERT_TRUE(two.Compute(a));
  EXPECT_EQ(two.eigenvalues(), Eigen::Vector2d(3.0, -2.0));
  EXPECT_EQ(two.eigenvectors(), Mat::Identity(2, 2));
  SymmetricEigenSolver five(5);
  ASSERT_TRUE(five.Compute(Mat::Zero(5, 5)));
  EXPECT_EQ(five.eigenvalues(), Vec::Zero(5));
  EXPECT_EQ(five.eigenvectors(), Mat::Identity(5, 5));
}

TEST(SymmetricEigenSolverTest, NonFiniteInputFailsAndSizeMismatchThrows) {
  for (int n : {1, 2, 4}) {
    SymmetricEigenSolver solver(n);
    Mat a = Mat::Identity(n, n);
    a(n - 1, 0) = std::numeric_limits<double>::quiet_NaN();
    if (n == 1) a(0, 0) = std::numeric_limits<double>::infinity();
    EXPECT_FALSE(solver.Compute(a)) << n;
    EXPECT_THROW(solver.Compute(Mat::Identity(n + 1, n + 1)), std::invalid_argument);
  }
}

TEST(SymmetricEigenSolverTest, ComputeDoesNotAllocate) {
  Rng rng = MakeRng(4, {});
  for (int n : {1, 2, 3, 8, 40}) {
    const Mat a = RandomSymmetric(rng, n, 1.0);
    SymmetricEigenSolver solver(n);
    testing::AllocationScope scope;
    ASSERT_TRUE(solver.Compute(a));
    EXPECT_EQ(scope.count(), 0) << n;
  }
}

}  // namespace
}  // namespace bb
