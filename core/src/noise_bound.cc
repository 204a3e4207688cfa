#include "bb/core/noise_bound.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace bb {

NoiseBound NoiseBound::MakeBox(const VecRef& half_widths) {
  for (Eigen::Index i = 0; i < half_widths.size(); ++i) {
    if (!(half_widths(i) >= 0) || !std::isfinite(half_widths(i))) {
      throw std::invalid_argument(fmt::format(
          "NoiseBound::MakeBox: half-width {} is {}, not a finite number >= 0", i, half_widths(i)));
    }
  }
  NoiseBound bound;
  bound.kind_ = Kind::kBox;
  bound.half_widths_ = half_widths;
  bound.shape_ = half_widths.cwiseAbs2().asDiagonal();
  return bound;
}

NoiseBound NoiseBound::MakeEllipsoid(const MatRef& shape) {
  if (shape.rows() != shape.cols()) {
    throw std::invalid_argument(
        fmt::format("NoiseBound::MakeEllipsoid: shape is {} x {}", shape.rows(), shape.cols()));
  }
  if (!shape.allFinite()) {
    throw std::invalid_argument("NoiseBound::MakeEllipsoid: shape is not finite");
  }
  if (!IsSymmetricPsd(shape)) {
    throw std::invalid_argument(
        "NoiseBound::MakeEllipsoid: shape is not symmetric positive semidefinite");
  }
  NoiseBound bound;
  bound.kind_ = Kind::kEllipsoid;
  bound.shape_ = shape;
  Symmetrize(bound.shape_);
  bound.half_widths_ = bound.shape_.diagonal().cwiseMax(0.0).cwiseSqrt();
  return bound;
}

Mat NoiseBound::MinTraceShape() const {
  if (kind_ == Kind::kEllipsoid) return shape_;
  Mat shape = Mat::Zero(dim(), dim());
  shape.diagonal() = half_widths_.sum() * half_widths_;
  return shape;
}

Mat NoiseBound::UniformCovariance() const {
  if (kind_ == Kind::kBox) {
    Mat cov = Mat::Zero(dim(), dim());
    cov.diagonal() = half_widths_.cwiseAbs2() / 3.0;
    return cov;
  }
  return shape_ / (dim() + 2.0);
}

double NoiseBound::Gauge(const VecRef& w) const {
  if (w.size() != dim()) {
    throw std::invalid_argument(
        fmt::format("NoiseBound::Gauge: vector has {} entries, bound has {}", w.size(), dim()));
  }
  if (kind_ == Kind::kBox) {
    double gauge = 0;
    for (Eigen::Index i = 0; i < w.size(); ++i) {
      const double a = std::abs(w(i));
      if (!std::isfinite(a)) return std::numeric_limits<double>::infinity();  // NaN is outside
      if (a == 0) continue;                                                   // 0/0 = 0
      if (half_widths_(i) == 0) return std::numeric_limits<double>::infinity();
      gauge = std::max(gauge, a / half_widths_(i));
    }
    return gauge;
  }
  const Ellipsoid set = Ellipsoid::Unchecked(Vec::Zero(dim()), shape_);
  return std::sqrt(set.NormalizedDistance(w));
}

std::string_view ToString(NoiseBound::Kind kind) {
  switch (kind) {
    case NoiseBound::Kind::kBox:
      return "box";
    case NoiseBound::Kind::kEllipsoid:
      return "ellipsoid";
  }
  return "unknown";
}

}  // namespace bb
