#include "gaussian_common.h"

#include <boost/math/distributions/chi_squared.hpp>
#include <stdexcept>

namespace bb::gaussian_internal {

ParamSpec ConfidenceParam() {
  return ParamSpec::Double("confidence", 0.99, 0.5, 0.999999,
                           "belief set = chi-square ellipsoid at this level");
}

ParamSpec UpdateFormParam() {
  return ParamSpec::Choice("update", "joseph", {"joseph", "standard"},
                           "covariance update: Joseph form (stays PSD) or (I - K H) Sigma");
}

UpdateForm UpdateFormFromParams(const ParamValues& params) {
  return params.GetString("update") == "joseph" ? UpdateForm::kJoseph : UpdateForm::kStandard;
}

namespace {

double CheckedConfidence(double confidence) {
  if (!(confidence > 0 && confidence < 1)) {
    throw std::invalid_argument("Gaussian filter: confidence must be in (0, 1)");
  }
  return confidence;
}

}  // namespace

GaussianMoments::GaussianMoments(int state_dim, double confidence)
    : confidence_(CheckedConfidence(confidence)),
      chi2_(boost::math::quantile(boost::math::chi_squared(state_dim), confidence)),
      x_(Vec::Zero(state_dim)),
      sigma_(Mat::Zero(state_dim, state_dim)) {}

void GaussianMoments::Reset(const Ellipsoid& initial_set) {
  x_ = initial_set.center();
  // Covariance of the uniform distribution in an n-dimensional ellipsoid E(c, P0).
  sigma_ = initial_set.shape() / (static_cast<double>(x_.size()) + 2.0);
  Symmetrize(sigma_);
}

void GaussianMoments::InitBelief(Belief& belief) const {
  belief.set = Ellipsoid(static_cast<int>(x_.size()));
  belief.guarantee = Guarantee::kConfidence;
  belief.level = confidence_;
  belief.has_moments = true;
  belief.mean = x_;
  belief.covariance = sigma_;
}

void GaussianMoments::Publish(Belief& belief) const {
  belief.set.mutable_center() = x_;
  belief.set.mutable_shape() = chi2_ * sigma_;
  belief.mean = x_;
  belief.covariance = sigma_;
}

KalmanUpdate::KalmanUpdate(int state_dim, int obs_dim, const Mat& r, UpdateForm form)
    : r_(r),
      form_(form),
      cs_(obs_dim, state_dim),
      s_(obs_dim, obs_dim),
      kt_(obs_dim, state_dim),
      ikc_(state_dim, state_dim),
      nn_(state_dim, state_dim),
      kr_(state_dim, obs_dim),
      llt_(obs_dim) {}

StepStatus KalmanUpdate::Gain(const VecRef& innovation, Vec& x) {
  llt_.compute(s_);
  // S is singular only when both the predicted covariance and R are degenerate along some
  // observed direction; the gain is then undefined, so keep the prediction and say so.
  if (llt_.info() != Eigen::Success) return StepStatus::kDegenerate;
  kt_ = cs_;
  llt_.solveInPlace(kt_);  // K^T = S^-1 P_xy^T
  x.noalias() += kt_.transpose() * innovation;
  return StepStatus::kOk;
}

StepStatus KalmanUpdate::ApplyLinear(const MatRef& h, const VecRef& innovation, Vec& x,
                                     Mat& sigma) {
  cs_.noalias() = h * sigma;  // H Sigma = P_xy^T
  s_ = r_;
  s_.noalias() += cs_ * h.transpose();
  const StepStatus status = Gain(innovation, x);
  if (status != StepStatus::kOk) return status;
  if (form_ == UpdateForm::kJoseph) {
    ikc_.noalias() = -kt_.transpose() * h;
    ikc_.diagonal().array() += 1;
    nn_.noalias() = ikc_ * sigma;
    sigma.noalias() = nn_ * ikc_.transpose();
    kr_.noalias() = kt_.transpose() * r_;
    sigma.noalias() += kr_ * kt_;
  } else {
    sigma.noalias() -= kt_.transpose() * cs_;  // (I - K H) Sigma
  }
  Symmetrize(sigma);
  return StepStatus::kOk;
}

StepStatus KalmanUpdate::ApplyMoments(const VecRef& innovation, Vec& x, Mat& sigma) {
  const StepStatus status = Gain(innovation, x);
  if (status != StepStatus::kOk) return status;
  sigma.noalias() -= kt_.transpose() * cs_;  // K S K^T = P_xy S^-1 P_xy^T
  Symmetrize(sigma);
  return StepStatus::kOk;
}

}  // namespace bb::gaussian_internal
