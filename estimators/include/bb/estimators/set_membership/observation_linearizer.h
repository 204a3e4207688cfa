// The linearised measurement that the set-membership family shares on linear and nonlinear
// models (derivations.md §5 applied to h): sm-ellipsoid and sbm both use it.
#pragma once

#include <memory>

#include "bb/core/ellipsoid.h"
#include "bb/core/system_model.h"

namespace bb {

// y = h(x) + v with x in E(c, P) becomes the linear measurement y_lin = H x + v + r with
// H = dh/dx(c), y_lin = y - h(c) + H c and |r_i| <= remainder_i over the box hull of E(c, P).
// For a linear h: H = C, y_lin = y, remainder = 0 (no work beyond a copy).
// Allocation-free after construction.
//
// For a nonlinear h the remainder also covers the rounding of y - h(c) (kRoundoffCover relative to
// |y_i| + |h_i(c)|), which the intersector's own slack, scaled by |y_lin| + |H| |c|, need not
// cover when h(c) is large and H small.
class ObservationLinearizer {
 public:
  explicit ObservationLinearizer(const SystemModel& model);
  // false when the remainder is not finite (the update must then be skipped: kDegenerate).
  bool Linearize(const Ellipsoid& set, const VecRef& y);
  const Mat& jacobian() const { return jacobian_; }         // H, p x n
  const Vec& linear_observation() const { return y_lin_; }  // y_lin, p entries
  const Vec& remainder() const { return remainder_; }       // half-widths of r, p entries
  // Additive: H^T (n x p), the rows of H as contiguous columns (what a strip update takes).
  const Mat& jacobian_transpose() const { return jacobian_t_; }
  // Additive: true when h is linear (H, remainder constant; Linearize only copies y).
  bool is_linear() const { return !observation_; }

 private:
  std::shared_ptr<const SmoothMap> observation_;  // null: linear
  Mat jacobian_;
  Mat jacobian_t_;
  Vec y_lin_;
  Vec remainder_;
  Vec h_center_;
  Vec delta_;
  Mat hessian_;  // (p n) x n
  Vec no_input_;
};

}  // namespace bb
