#include "bb/core/ellipsoid.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bb/core/box.h"

namespace bb {
namespace {

// Off-range slack of NormalizedDistance, relative to the largest semi-axis sqrt(l_max).
// Eigenvalues below kRankTol * l_max are treated as zero, i.e. semi-axes below
// sqrt(kRankTol) * sqrt(l_max) = 1e-6 sqrt(l_max) cannot be told from zero. An offset from the flat
// below that same length is therefore within the resolution of the shape itself (it would be
// inside the full-rank ellipsoid whose smallest semi-axis sits exactly at the rank threshold), and
// it also absorbs the eigenvector error (~ n eps l_max / gap) of the decomposition for gaps down to
// ~1e-10 l_max. A point genuinely off a flat ellipsoid (1e-4 of its size and more) is rejected.
constexpr double kFlatTol = 1e-6;  // = sqrt(kRankTol)

// Absolute round-off of x - c: |fl(x) - x| <= eps |x| per entry when x was computed as c + (small),
// so an off-flat offset of ~1e-13 |x| (450 eps, room for n <= 64 accumulated operations) is noise.
// This is what keeps a point on a tiny flat set far from the origin contained.
constexpr double kOffsetRoundoff = 1e-13;

// Above this reciprocal condition number (LLT estimate, accurate within a small factor) the shape
// is comfortably full rank (l_min / l_max >> kRankTol), so the Cholesky path gives the same answer
// as the eigendecomposition, for O(n^3 / 3) instead of ~9 n^3.
constexpr double kCholeskyRcond = 1e-8;

void CheckShape(const Vec& center, const Mat& shape) {
  if (shape.rows() != shape.cols() || shape.rows() != center.size()) {
    throw std::invalid_argument(fmt::format("Ellipsoid: shape is {} x {}, center has {} entries",
                                            shape.rows(), shape.cols(), center.size()));
  }
  if (!center.allFinite()) throw std::invalid_argument("Ellipsoid: center is not finite");
  if (!shape.allFinite()) throw std::invalid_argument("Ellipsoid: shape is not finite");
  if (!IsSymmetric(shape)) throw std::invalid_argument("Ellipsoid: shape is not symmetric");
  if (!IsSymmetricPsd(shape)) {
    throw std::invalid_argument("Ellipsoid: shape is not positive semidefinite");
  }
}

}  // namespace

Ellipsoid::Ellipsoid(Vec center, Mat shape) : center_(std::move(center)), shape_(std::move(shape)) {
  CheckShape(center_, shape_);
  Symmetrize(shape_);
}

Ellipsoid Ellipsoid::Unchecked(Vec center, Mat shape) {
  Ellipsoid e;
  e.center_ = std::move(center);
  e.shape_ = std::move(shape);
  return e;
}

Ellipsoid Ellipsoid::Ball(const VecRef& center, double radius) {
  if (!(radius >= 0) || !std::isfinite(radius)) {
    throw std::invalid_argument(fmt::format("Ellipsoid::Ball: radius {} is not >= 0", radius));
  }
  const Eigen::Index n = center.size();
  return Ellipsoid(Vec(center), radius * radius * Mat::Identity(n, n));
}

double Ellipsoid::LogVolume() const {
  const int n = dim();
  // log of the unit-ball volume pi^(n/2) / Gamma(n/2 + 1).
  const double log_unit_ball = 0.5 * n * std::log(M_PI) - std::lgamma(0.5 * n + 1.0);
  if (n == 0) return log_unit_ball;
  Eigen::SelfAdjointEigenSolver<Mat> eig(shape_, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  const Vec& l = eig.eigenvalues();
  const double l_max = l.maxCoeff();
  if (!(l_max > 0) || l.minCoeff() <= kRankTol * l_max) {
    return -std::numeric_limits<double>::infinity();
  }
  return log_unit_ball + 0.5 * l.array().log().sum();
}

double Ellipsoid::Support(const VecRef& direction) const {
  if (direction.size() != center_.size()) {
    throw std::invalid_argument("Ellipsoid::Support: direction has the wrong size");
  }
  const double spread = direction.dot(shape_ * direction);
  return direction.dot(center_) + std::sqrt(std::max(0.0, spread));
}

double Ellipsoid::NormalizedDistance(const VecRef& x) const {
  if (x.size() != center_.size()) {
    throw std::invalid_argument("Ellipsoid::NormalizedDistance: point has the wrong size");
  }
  const int n = dim();
  if (n == 0) return 0;
  const Vec offset = x - center_;
  if (!offset.allFinite()) return std::numeric_limits<double>::infinity();

  Eigen::LLT<Mat> llt(shape_);
  if (llt.info() == Eigen::Success && llt.rcond() > kCholeskyRcond) {
    return llt.matrixL().solve(offset).squaredNorm();
  }

  Eigen::SelfAdjointEigenSolver<Mat> eig(shape_);
  if (eig.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  const Vec& l = eig.eigenvalues();
  const double l_max = std::max(0.0, l.maxCoeff());
  const double range_cut = kRankTol * l_max;
  Vec z = eig.eigenvectors().transpose() * offset;
  double distance = 0;
  for (int i = 0; i < n; ++i) {
    if (l(i) > range_cut && l(i) > 0) {
      distance += z(i) * z(i) / l(i);
      z(i) = 0;  // what is left in z is the off-range component
    }
  }
  const double off_range = z.stableNorm();  // no underflow for tiny offsets
  const double scale = std::max(center_.norm(), Vec(x).norm());
  const double allowed = kFlatTol * std::sqrt(l_max) + kOffsetRoundoff * scale;
  if (off_range > allowed) return std::numeric_limits<double>::infinity();
  return distance;
}

bool Ellipsoid::Contains(const VecRef& x, double tol) const {
  return NormalizedDistance(x) <= 1 + tol;
}

Ellipsoid Ellipsoid::AffineMap(const MatRef& a, const VecRef& b) const {
  if (a.cols() != center_.size() || b.size() != a.rows()) {
    throw std::invalid_argument(fmt::format(
        "Ellipsoid::AffineMap: A is {} x {} and b has {} entries for a set in R^{}", a.rows(),
        a.cols(), b.size(), center_.size()));
  }
  Vec center = a * center_ + b;
  Mat shape = a * shape_ * a.transpose();
  Symmetrize(shape);
  return Unchecked(std::move(center), std::move(shape));
}

Box Ellipsoid::BoundingBox() const {
  const Vec half_widths = shape_.diagonal().cwiseMax(0.0).cwiseSqrt();
  return Box::Centered(center_, half_widths);
}

}  // namespace bb
