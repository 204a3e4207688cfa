#include "bb/core/ellipsoid.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bb/core/box.h"

namespace bb {
namespace {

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

// NormalizedDistance and Contains are defined in containment.cc, with the verdict whose scaling
// they share.

Ellipsoid Ellipsoid::AffineMap(const MatRef& a, const VecRef& b) const {
  if (a.cols() != center_.size() || b.size() != a.rows()) {
    throw std::invalid_argument(
        fmt::format("Ellipsoid::AffineMap: A is {} x {} and b has {} entries for a set in R^{}",
                    a.rows(), a.cols(), b.size(), center_.size()));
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
