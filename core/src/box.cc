#include "bb/core/box.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bb/core/ellipsoid.h"

namespace bb {

Box::Box(Vec lower, Vec upper) : lower_(std::move(lower)), upper_(std::move(upper)) {
  if (lower_.size() != upper_.size()) {
    throw std::invalid_argument(
        fmt::format("Box: lower has {} entries, upper has {}", lower_.size(), upper_.size()));
  }
  if (!lower_.allFinite() || !upper_.allFinite()) {
    throw std::invalid_argument("Box: bounds are not finite");
  }
  for (Eigen::Index i = 0; i < lower_.size(); ++i) {
    if (lower_(i) > upper_(i)) {
      throw std::invalid_argument(
          fmt::format("Box: lower[{}] = {} > upper[{}] = {}", i, lower_(i), i, upper_(i)));
    }
  }
}

Box Box::Centered(const VecRef& center, const VecRef& half_widths) {
  if (center.size() != half_widths.size()) {
    throw std::invalid_argument("Box::Centered: center and half-widths differ in size");
  }
  for (Eigen::Index i = 0; i < half_widths.size(); ++i) {
    if (!(half_widths(i) >= 0) || !std::isfinite(half_widths(i))) {
      throw std::invalid_argument(
          fmt::format("Box::Centered: half-width {} is {}, not >= 0", i, half_widths(i)));
    }
  }
  return Box(center - half_widths, center + half_widths);
}

bool Box::Contains(const VecRef& x, double tol) const {
  if (x.size() != lower_.size()) {
    throw std::invalid_argument("Box::Contains: point has the wrong size");
  }
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double lo_slack = tol * std::max(1.0, std::abs(lower_(i)));
    const double hi_slack = tol * std::max(1.0, std::abs(upper_(i)));
    if (!(x(i) >= lower_(i) - lo_slack && x(i) <= upper_(i) + hi_slack)) return false;
  }
  return true;
}

Ellipsoid Box::MinTraceEnclosingEllipsoid() const {
  // x - c = sum_i t_i q_i e_i with |t_i| <= 1; with P = (sum q) diag(q) the normalised distance is
  // sum_i q_i t_i^2 / sum_j q_j <= 1 (zero-width axes contribute nothing and stay flat).
  const Vec q = HalfWidths();
  const double sum = q.sum();
  Mat shape = Mat::Zero(dim(), dim());
  shape.diagonal() = sum * q;
  return Ellipsoid::Unchecked(Center(), std::move(shape));
}

Ellipsoid Box::MinVolumeEnclosingEllipsoid() const {
  // Normalised distance sum_i t_i^2 / n <= 1, with equality exactly at the vertices.
  const Vec q = HalfWidths();
  Mat shape = Mat::Zero(dim(), dim());
  shape.diagonal() = static_cast<double>(dim()) * q.cwiseAbs2();
  return Ellipsoid::Unchecked(Center(), std::move(shape));
}

}  // namespace bb
