// ObservationLinearizer (derivations.md §5 applied to h; Scholte and Campbell 2003).
#include "bb/estimators/set_membership/observation_linearizer.h"

#include <cmath>

#include "box_hull.h"

namespace bb {
namespace {

using set_membership_internal::BoxHullHalfWidths;

// Rounding cover of y - h(c) for a nonlinear h: the evaluation of h (a few transcendental calls
// and products, each within a few ulps) and the subtraction lose at most ~10 ulps of
// |y| + |h(c)|; 1e-13 (450 ulps) is the convention of intersection.h for the innovation and
// leaves room for maps of a few dozen operations.
constexpr double kRoundoffCover = 1e-13;

}  // namespace

ObservationLinearizer::ObservationLinearizer(const SystemModel& model)
    : observation_(model.observation),
      jacobian_(model.linear.C),
      jacobian_t_(model.linear.C.transpose()),
      y_lin_(Vec::Zero(model.obs_dim())),
      remainder_(Vec::Zero(model.obs_dim())),
      h_center_(Vec::Zero(model.obs_dim())),
      delta_(Vec::Zero(model.state_dim())),
      hessian_(model.observation ? model.obs_dim() * model.state_dim() : 0, model.state_dim()) {}

bool ObservationLinearizer::Linearize(const Ellipsoid& set, const VecRef& y) {
  if (!observation_) {
    y_lin_ = y;
    return true;
  }
  const Vec& c = set.center();
  BoxHullHalfWidths(set.shape(), delta_);
  LinearizationRemainder(*observation_, c, delta_, no_input_, hessian_, remainder_);
  observation_->Jacobian(c, no_input_, jacobian_);
  observation_->Evaluate(c, no_input_, h_center_);
  jacobian_t_ = jacobian_.transpose();
  y_lin_.noalias() = jacobian_ * c;
  for (Eigen::Index i = 0; i < y_lin_.size(); ++i) {
    y_lin_(i) += y(i) - h_center_(i);
    remainder_(i) += kRoundoffCover * (std::abs(y(i)) + std::abs(h_center_(i)));
  }
  return remainder_.allFinite() && y_lin_.allFinite() && jacobian_.allFinite();
}

}  // namespace bb
