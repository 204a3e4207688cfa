// The guaranteed building blocks the set-membership family shares on linear and nonlinear models:
// the prediction f(E) (+) W (SEED-NOTES items 1 and 5) and the linearised measurement (item 5
// applied to h). sm-ellipsoid and sbm both use them, so their sets agree wherever the paper's
// methods agree.
#pragma once

#include "bb/core/ellipsoid.h"
#include "bb/core/minkowski.h"
#include "bb/core/step_status.h"
#include "bb/core/system_model.h"

namespace bb {

// Outer bound of {f(x, u) + w : x in E(c, P), w in W}.
// Linear f: A E(c, P) A^T (+) W by the Minkowski sum of item 1 (a box W as its axis segments).
// Nonlinear f (extended set-membership filter, Scholte and Campbell 2003): f(c, u) + J E(0, P) J^T
// (+) remainder box (+) W, with J = df/dx(c, u) and the remainder box from LinearizationRemainder
// over the box hull of E(c, P) (half-widths sqrt(diag P)), added as axis segments.
// Allocation-free after construction.
class SetPredictor {
 public:
  SetPredictor(const SystemModel& model, SetCriterion criterion, int det_iterations);
  // In place. kOk, or kDegenerate when the numbers are not finite (an infinite Hessian bound
  // included: the set is then non-finite and contains nothing, never a false bound) or the set
  // lost every direction (tr P = 0).
  StepStatus Predict(Ellipsoid& set, const VecRef& u);
};

// y = h(x) + v with x in E(c, P) becomes the linear measurement y_lin = H x + v + r with
// H = dh/dx(c), y_lin = y - h(c) + H c and |r_i| <= remainder_i over the box hull of E(c, P).
// For a linear h: H = C, y_lin = y, remainder = 0 (no work beyond a copy).
// Allocation-free after construction.
class ObservationLinearizer {
 public:
  explicit ObservationLinearizer(const SystemModel& model);
  // false when the remainder is not finite (the update must then be skipped: kDegenerate).
  bool Linearize(const Ellipsoid& set, const VecRef& y);
  const Mat& jacobian() const;             // H, p x n
  const Vec& linear_observation() const;   // y_lin, p entries
  const Vec& remainder() const;            // half-widths of r, p entries (zero when h is linear)
};

}  // namespace bb
