// Zero-centred unknown-but-bounded noise sets: a box |w_i| <= q_i or an ellipsoid w^T Q^-1 w <= 1.
#pragma once

#include <string_view>

#include "bb/core/ellipsoid.h"
#include "bb/core/linalg.h"

namespace bb {

class NoiseBound {
 public:
  enum class Kind { kBox, kEllipsoid };

  NoiseBound() = default;
  // |w_i| <= half_widths_i. Throws std::invalid_argument for a negative or non-finite half-width.
  static NoiseBound MakeBox(const VecRef& half_widths);
  // w in E(0, shape). Throws std::invalid_argument unless shape is finite, symmetric PSD.
  static NoiseBound MakeEllipsoid(const MatRef& shape);

  Kind kind() const { return kind_; }
  bool is_box() const { return kind_ == Kind::kBox; }
  int dim() const { return static_cast<int>(half_widths_.size()); }
  // Box: the half-widths. Ellipsoid: sqrt(diag Q), the half-widths of its bounding box.
  const Vec& half_widths() const { return half_widths_; }
  // Ellipsoid: Q. Box: diag(q_i^2) is NOT the set; use MinTraceShape() for an enclosing ellipsoid.
  const Mat& ellipsoid_shape() const { return shape_; }

  // A sound enclosing ellipsoid shape: Q itself, or for a box the minimum-trace enclosing ellipsoid
  // (sum q_i) diag(q_i). Estimators that can use segments should (it is tighter in sums).
  Mat MinTraceShape() const;
  // Covariance of the uniform distribution on the set: diag(q_i^2 / 3) for a box, Q / (d + 2) for
  // an ellipsoid in R^d (moment matching for Gaussian estimators).
  Mat UniformCovariance() const;
  // Box: max_i |w_i| / q_i (0/0 = 0, x/0 = inf). Ellipsoid: sqrt(w^T Q^+ w). <= 1 inside the set.
  double Gauge(const VecRef& w) const;
  bool Contains(const VecRef& w, double tol = kContainmentTol) const { return Gauge(w) <= 1 + tol; }

 private:
  Kind kind_ = Kind::kBox;
  Vec half_widths_;
  Mat shape_;
};

std::string_view ToString(NoiseBound::Kind kind);

}  // namespace bb
