// ekf: the extended Kalman filter with covariances moment-matched to the UBB bounds (see
// docs/estimators/ekf.md).
//
// Noise model and belief as kf (gaussian_common.h): w ~ (0, Qc), v ~ (0, Rc) with the uniform
// covariances on the bounds, x_0 ~ (c, P0 / (n + 2)), belief E(x_hat, chi2_n(confidence) Sigma).
// Predict: F = df/dx(x_hat, u) at the estimate BEFORE the step, x_hat <- f(x_hat, u),
// Sigma <- F Sigma F^T + Qc. Update: H = dh/dx(x_hat) at the predicted estimate, innovation
// y - h(x_hat), then the Kalman update of kf with H in place of C. For a linear model F = A and
// H = C, so ekf performs kf's arithmetic.
#include "bb/estimators/gaussian/ekf.h"

#include <memory>

#include "bb/core/linalg.h"
#include "gaussian_common.h"

namespace bb {
namespace {

using gaussian_internal::GaussianMoments;
using gaussian_internal::KalmanUpdate;
using gaussian_internal::UpdateForm;

class ExtendedKalmanFilter final : public Estimator {
 public:
  ExtendedKalmanFilter(const SystemModel& model, double confidence, UpdateForm form)
      : Estimator(model.state_dim(), model.input_dim(), model.obs_dim()),
        model_(model),
        q_(model.process_noise().UniformCovariance()),
        moments_(model.state_dim(), confidence),
        update_(model.state_dim(), model.obs_dim(), model.observation_noise().UniformCovariance(),
                form),
        x_next_(model.state_dim()),
        y_hat_(model.obs_dim()),
        d_(model.obs_dim()),
        f_jac_(model.state_dim(), model.state_dim()),
        h_jac_(model.obs_dim(), model.state_dim()),
        nn_(model.state_dim(), model.state_dim()) {
    moments_.InitBelief(belief_);
    Reset(model.initial_set());
  }

 private:
  void DoReset(const Ellipsoid& initial_set) override {
    moments_.Reset(initial_set);
    moments_.Publish(belief_);
  }

  StepStatus DoPredict(const VecRef& u) override {
    Vec& x = moments_.mean();
    Mat& sigma = moments_.covariance();
    model_.DynamicsJacobian(x, u, f_jac_);
    model_.Propagate(x, u, x_next_);
    x.swap(x_next_);
    nn_.noalias() = f_jac_ * sigma;
    sigma.noalias() = nn_ * f_jac_.transpose();
    sigma += q_;
    Symmetrize(sigma);
    moments_.Publish(belief_);
    return StepStatus::kOk;
  }

  StepStatus DoUpdate(const VecRef& y) override {
    model_.Observe(moments_.mean(), y_hat_);
    model_.ObservationJacobian(moments_.mean(), h_jac_);
    d_ = y - y_hat_;
    const StepStatus status =
        update_.ApplyLinear(h_jac_, d_, moments_.mean(), moments_.covariance());
    if (status == StepStatus::kOk) moments_.Publish(belief_);
    return status;
  }

  const SystemModel model_;
  const Mat q_;  // moment-matched process covariance
  GaussianMoments moments_;
  KalmanUpdate update_;  // holds the moment-matched observation covariance
  // Workspaces, sized once so the per-step calls do not allocate.
  Vec x_next_;
  Vec y_hat_;
  Vec d_;
  Mat f_jac_;  // df/dx, n x n
  Mat h_jac_;  // dh/dx, p x n
  Mat nn_;
};

}  // namespace

void RegisterExtendedKalmanFilter(Registry& registry) {
  EstimatorInfo info;
  info.name = "ekf";
  info.description =
      "extended Kalman filter (Jacobians at the estimate), covariances moment-matched to the "
      "bounds; belief = chi-square confidence ellipsoid";
  info.guarantee = Guarantee::kConfidence;
  info.belief_form = BeliefForm::kGaussian;
  info.accepts_nonlinear = true;
  info.params = {gaussian_internal::ConfidenceParam(), gaussian_internal::UpdateFormParam()};
  info.factory = [](const SystemModel& model,
                    const ParamValues& params) -> std::unique_ptr<Estimator> {
    return std::make_unique<ExtendedKalmanFilter>(model, params.GetDouble("confidence"),
                                                  gaussian_internal::UpdateFormFromParams(params));
  };
  registry.Add(std::move(info));
}

}  // namespace bb
