// The guaranteed prediction f(E) (+) W that the set-membership family shares on linear and
// nonlinear models (derivations.md §1 and §5). sm-ellipsoid and sbm both use it, so their sets
// agree wherever the paper's methods agree.
#pragma once

#include <memory>

#include "bb/core/ellipsoid.h"
#include "bb/core/minkowski.h"
#include "bb/core/step_status.h"
#include "bb/core/system_model.h"

namespace bb {

// Outer bound of {f(x, u) + w : x in E(c, P), w in W}.
// Linear f: A E(c, P) A^T (+) W by the Minkowski sum of §1 (a box W as its axis segments).
// Nonlinear f (extended set-membership filter, Scholte and Campbell 2003): f(c, u) + J E(0, P) J^T
// (+) remainder box (+) W, with J = df/dx(c, u) and the remainder box from LinearizationRemainder
// over the box hull of E(c, P) (half-widths sqrt(diag P)), added as axis segments.
// Allocation-free after construction.
//
// Why it is sound: for x in E(c, P), f(x, u) = f(c, u) + J (x - c) + r with |r_i| <= rho_i
// (Taylor with the Lagrange remainder over the box hull, which contains E(c, P)); J (x - c) lies
// in E(0, J P J^T), r in the box, w in W, and the Minkowski-sum bound of §1 holds for every
// weight vector (minkowski.h). With the min-trace criterion the closed form of §1 is computed
// in one fused pass over the terms (the same formula as MinkowskiSumBuilder::Finish); the
// min-determinant criterion goes through MinkowskiSumBuilder.
//
// The rounding cover: the truth that the set must contain is itself computed in floating point
// (a simulator's x+ = fl(A x + B u + w)), and so is the centre; each step both are off by a few
// ulps of the magnitudes involved. A set that does not grow by that much lets the gap between
// truth and centre random-walk out of it wherever nothing else widens the set (a noise-free axis
// with uninformative observations: derivations.md §1). So every prediction also adds the axis
// segments rho_i = 4 gamma_{n+m+2} (|J| (|c| + delta) + |B| |u| + w_max)_i (|f(c, u)|_i for the
// |B| |u| term on the nonlinear path), delta = sqrt(diag P) and w_max the largest |w_i| in W: the
// rounding of the truth's step, of the centre's prediction and of its update, bounded as in the
// containment verdict's position resolution (containment.h). Relative to the set it is a few
// ulps of |c| over its width: nothing for a set of ordinary size, what keeps a thin set far from
// the origin sound.
//
// SetPredictorT<N> is the one implementation, with N the state dimension at compile time or
// Eigen::Dynamic (SetPredictor). A fixed-size instance serves linear models only (the nonlinear
// path's maps and remainder bounds work on dynamic vectors): its constructor refuses a model with
// nonlinear dynamics or another dimension.
template <int N>
class SetPredictorT {
 public:
  using VecN = Eigen::Matrix<double, N, 1>;
  using MatN = Eigen::Matrix<double, N, N>;

  SetPredictorT(const SystemModel& model, SetCriterion criterion, int det_iterations);
  // In place. kOk, or kDegenerate when the numbers are not finite (an infinite Hessian bound
  // included: the set is then non-finite and contains nothing, never a false bound) or the set
  // lost every direction (tr P = 0).
  StepStatus Predict(Eigen::Ref<VecN> center, Eigen::Ref<MatN> shape, const VecRef& u);
  StepStatus Predict(Ellipsoid& set, const VecRef& u);

  // The remainder half-widths of the last nonlinear Predict (zero for a linear f). Diagnostics.
  const VecN& remainder() const { return remainder_; }
  // The rounding cover rho of the last Predict (see above). Diagnostics.
  const VecN& rounding_cover() const { return rounding_; }

 private:
  using MatNM = Eigen::Matrix<double, N, Eigen::Dynamic>;

  SetCriterion criterion_;
  MatN a_;
  MatNM b_;
  MatN abs_a_;                                 // |A|
  MatNM abs_b_;                                // |B|
  Vec abs_u_;                                  // |u|
  VecN noise_max_;                             // w_max: the box half-widths, or sqrt(diag Q)
  double rounding_gamma_;                      // 4 gamma_{n+m+2}
  std::shared_ptr<const SmoothMap> dynamics_;  // null: linear
  bool process_box_;
  VecN process_widths_;
  MatN process_shape_;
  MinkowskiSumBuilder builder_;
  VecN center_tmp_;
  MatN jac_;    // A, or J = df/dx(c, u)
  MatN jp_;     // J P (|J| first, for the rounding cover)
  MatN core_;   // J P J^T
  VecN delta_;  // sqrt(diag P)
  VecN remainder_;
  VecN rounding_;  // rho
  VecN segments_;  // remainder + rho: the axis segments added to the sum
  Mat hessian_;    // (n n) x n workspace of LinearizationRemainder
};

extern template class SetPredictorT<Eigen::Dynamic>;
extern template class SetPredictorT<2>;
extern template class SetPredictorT<3>;
extern template class SetPredictorT<4>;
extern template class SetPredictorT<6>;

using SetPredictor = SetPredictorT<Eigen::Dynamic>;

}  // namespace bb
