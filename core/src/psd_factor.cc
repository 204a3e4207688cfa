#include "bb/core/psd_factor.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "bb/core/ellipsoid.h"

namespace bb {

Mat PsdRangeFactor(const MatRef& shape) {
  const Eigen::Index n = shape.rows();
  if (n == 0) return Mat(0, 0);
  // 0.5 a + 0.5 b equals (a + b) / 2 bit for bit for normal numbers and cannot overflow.
  const Mat symmetric = 0.5 * shape + 0.5 * shape.transpose();
  const Eigen::SelfAdjointEigenSolver<Mat> eig(symmetric);
  const Vec& values = eig.eigenvalues();  // ascending
  const double largest = values(n - 1);
  if (!(largest > 0)) return Mat(n, 0);
  Eigen::Index rank = 0;
  for (Eigen::Index i = 0; i < n; ++i) rank += values(i) > kRankTol * largest ? 1 : 0;
  Mat axes(n, rank);
  for (Eigen::Index k = 0; k < rank; ++k) {
    const Eigen::Index i = n - 1 - k;
    axes.col(k) = std::sqrt(values(i)) * eig.eigenvectors().col(i);
  }
  return axes;
}

Mat PsdCoveringFactor(const MatRef& shape) {
  const Eigen::Index n = shape.rows();
  if (n == 0) return Mat(0, 0);
  const Eigen::SelfAdjointEigenSolver<Mat> eig(shape);
  const Vec eigenvalues = eig.eigenvalues().cwiseMax(0.0);
  const Mat& v = eig.eigenvectors();
  const Mat residual = shape - v * eigenvalues.asDiagonal() * v.transpose();
  const double eps = std::numeric_limits<double>::epsilon();
  const double scale = shape.cwiseAbs().rowwise().sum().maxCoeff();
  const double residual_bound =
      residual.cwiseAbs().rowwise().sum().maxCoeff() + 4.0 * static_cast<double>(n) * eps * scale;
  const Vec widened = (eigenvalues.array() + 2.0 * residual_bound).sqrt();
  return v * widened.asDiagonal();
}

}  // namespace bb
