#include "bb/core/symmetric_eigen.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace bb {

bool SymmetricEigen2x2(double a11, double a12, double a22, Eigen::Ref<Vec> values,
                       Eigen::Ref<Mat> vectors) {
  double c = 1, s = 0, t = 0;
  if (a12 != 0) {
    const double tau = (a22 - a11) / (2 * a12);
    t = (tau >= 0 ? 1.0 : -1.0) / (std::abs(tau) + std::sqrt(1 + tau * tau));
    c = 1 / std::sqrt(1 + t * t);
    s = t * c;
  }
  values(0) = a11 - t * a12;
  values(1) = a22 + t * a12;
  vectors(0, 0) = c;
  vectors(1, 0) = -s;
  vectors(0, 1) = s;
  vectors(1, 1) = c;
  return values.allFinite() && vectors.allFinite();
}

SymmetricEigenSolver::SymmetricEigenSolver(int n)
    : n_(n),
      values_(n),
      vectors_(n, n),
      scaled_(n, n),
      tridiagonal_(n),
      diagonal_(n),
      sub_diagonal_(n > 1 ? n - 1 : 0),
      of_tridiagonal_(n),
      q_(n, n),
      householder_workspace_(n) {
  if (n < 0) throw std::invalid_argument("SymmetricEigenSolver: negative dimension");
}

bool SymmetricEigenSolver::Compute(const MatRef& a) {
  if (a.rows() != n_ || a.cols() != n_) {
    throw std::invalid_argument(fmt::format(
        "SymmetricEigenSolver::Compute: a is {} x {}, not {} x {}", a.rows(), a.cols(), n_, n_));
  }
  if (n_ == 0) return true;
  if (n_ == 1) {
    values_(0) = a(0, 0);
    vectors_(0, 0) = 1;
    return std::isfinite(values_(0));
  }
  if (n_ == 2) return SymmetricEigen2x2(a(0, 0), a(1, 0), a(1, 1), values_, vectors_);
  // SelfAdjointEigenSolver::compute, step by step on preallocated storage: scale by the largest
  // entry of the lower triangle, tridiagonalise, QR on the tridiagonal matrix, back-transform.
  double scale = 0;
  for (int j = 0; j < n_; ++j) {
    for (int i = j; i < n_; ++i) scale = std::max(scale, std::abs(a(i, j)));
  }
  if (!std::isfinite(scale)) return false;
  if (scale == 0) {
    values_.setZero();
    vectors_.setIdentity();
    return true;
  }
  scaled_ = a / scale;
  tridiagonal_.compute(scaled_);
  diagonal_ = tridiagonal_.diagonal();
  sub_diagonal_ = tridiagonal_.subDiagonal();
  of_tridiagonal_.computeFromTridiagonal(diagonal_, sub_diagonal_, Eigen::ComputeEigenvectors);
  if (of_tridiagonal_.info() != Eigen::Success) return false;
  tridiagonal_.matrixQ().evalTo(q_, householder_workspace_);
  vectors_.noalias() = q_ * of_tridiagonal_.eigenvectors();
  values_ = of_tridiagonal_.eigenvalues() * scale;
  return values_.allFinite() && vectors_.allFinite();
}

}  // namespace bb
