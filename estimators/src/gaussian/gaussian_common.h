// What the Gaussian family (kf, ekf, ukf) shares: the moment-matched initial moments, the
// chi-square confidence ellipsoid that is their belief, the `confidence` and `update` parameters,
// and the Kalman measurement update. One implementation, so the three filters agree to round-off
// on linear models (tests/estimators/gaussian_filters_test.cc) and cannot drift apart.
// Internal to the estimators library (see docs/estimators/kf.md, ekf.md, ukf.md).
#pragma once

#include <Eigen/Cholesky>

#include "bb/core/belief.h"
#include "bb/core/ellipsoid.h"
#include "bb/core/linalg.h"
#include "bb/core/params.h"
#include "bb/core/step_status.h"

namespace bb::gaussian_internal {

// `confidence`: the belief set is the chi-square ellipsoid at this level (default 0.99).
ParamSpec ConfidenceParam();

// Covariance measurement update: the Joseph form (I - K H) Sigma (I - K H)^T + K R K^T, a sum of
// PSD terms that stays PSD under round-off (Bucy and Joseph 1968), or the short form
// (I - K H) Sigma. Equal in exact arithmetic for the optimal gain.
enum class UpdateForm { kJoseph, kStandard };
// `update`: joseph | standard (default joseph).
ParamSpec UpdateFormParam();
UpdateForm UpdateFormFromParams(const ParamValues& params);

// The mean and covariance of a Gaussian filter and the belief it publishes,
// E(x, chi2_n(confidence) Sigma): if x_t ~ N(x, Sigma) the set contains x_t with probability
// `confidence` (the chi2_n quantile from Boost.Math).
class GaussianMoments {
 public:
  // Throws std::invalid_argument unless 0 < confidence < 1.
  GaussianMoments(int state_dim, double confidence);

  // x = c, Sigma = P0 / (n + 2): the moments of the uniform distribution in E(c, P0).
  // Allocation-free for an initial set of the right dimension.
  void Reset(const Ellipsoid& initial_set);
  // Sizes the belief (set and moments) and sets its guarantee (kConfidence), level and
  // has_moments (once, at construction).
  void InitBelief(Belief& belief) const;
  // belief.set = E(x, chi2 Sigma), belief.mean = x, belief.covariance = Sigma. Allocation-free
  // once InitBelief sized them.
  void Publish(Belief& belief) const;

  Vec& mean() { return x_; }
  Mat& covariance() { return sigma_; }
  const Vec& mean() const { return x_; }
  const Mat& covariance() const { return sigma_; }
  double confidence() const { return confidence_; }
  double chi2() const { return chi2_; }

 private:
  double confidence_;
  double chi2_;
  Vec x_;
  Mat sigma_;
};

// The Kalman measurement update with innovation d and innovation covariance S:
//   K = P_xy S^-1,  x += K d,  Sigma -= K S K^T  (= K P_xy^T).
// For a linear(ised) observation matrix H (kf, ekf), P_xy = Sigma H^T, S = H Sigma H^T + R, and
// Joseph's form is available. The unscented filter fills S and P_xy^T itself (ukf). Workspaces are
// sized in the constructor; Apply* never allocate.
class KalmanUpdate {
 public:
  // r: the observation covariance (p x p).
  KalmanUpdate(int state_dim, int obs_dim, const Mat& r, UpdateForm form);

  // The update with observation matrix h (p x n) and innovation d = y - y_hat. kOk, or
  // kDegenerate when S is not positive definite (the gain is undefined: x and Sigma unchanged).
  StepStatus ApplyLinear(const MatRef& h, const VecRef& innovation, Vec& x, Mat& sigma);
  // The update from the moments the caller wrote into innovation_covariance() (S, including R)
  // and cross_covariance_t() (P_xy^T, p x n); always the short form Sigma - K S K^T. Same
  // statuses as ApplyLinear.
  StepStatus ApplyMoments(const VecRef& innovation, Vec& x, Mat& sigma);

  const Mat& observation_covariance() const { return r_; }
  Mat& innovation_covariance() { return s_; }
  Mat& cross_covariance_t() { return cs_; }

 private:
  // Factorises s_, computes K^T = S^-1 P_xy^T into kt_ and adds K d to x; kDegenerate (x
  // unchanged) when S is not positive definite.
  StepStatus Gain(const VecRef& innovation, Vec& x);

  const Mat r_;
  const UpdateForm form_;
  Mat cs_;   // P_xy^T = H Sigma, p x n
  Mat s_;    // S, p x p
  Mat kt_;   // K^T, p x n
  Mat ikc_;  // I - K H, n x n
  Mat nn_;   // n x n product workspace
  Mat kr_;   // K R, n x p
  Eigen::LLT<Mat> llt_;
};

}  // namespace bb::gaussian_internal
