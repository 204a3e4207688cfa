// kf: the Kalman filter with covariances moment-matched to the UBB bounds (see
// docs/estimators/kf.md).
//
// Noise model: w ~ (0, Qc), v ~ (0, Rc) with Qc, Rc the covariances of the uniform distributions
// on the declared bounds (NoiseBound::UniformCovariance), x_0 ~ (c, P0 / (n + 2)), the covariance
// of the uniform distribution in the initial ellipsoid E(c, P0). Belief: the confidence ellipsoid
// E(x_hat, chi2_n(confidence) Sigma), exact coverage if the errors were Gaussian with covariance
// Sigma; under UBB noise this is not a guarantee, which is what the benchmark measures.
#include "bb/estimators/gaussian/kf.h"

#include <memory>

#include "bb/core/linalg.h"
#include "gaussian_common.h"

namespace bb {
namespace {

using gaussian_internal::GaussianMoments;
using gaussian_internal::KalmanUpdate;
using gaussian_internal::UpdateForm;

class KalmanFilter final : public Estimator {
 public:
  KalmanFilter(const LinearModel& model, double confidence, UpdateForm form)
      : Estimator(model.state_dim(), model.input_dim(), model.obs_dim()),
        a_(model.A),
        b_(model.B),
        c_(model.C),
        q_(model.process_noise.UniformCovariance()),
        moments_(model.state_dim(), confidence),
        update_(model.state_dim(), model.obs_dim(), model.observation_noise.UniformCovariance(),
                form),
        x_next_(model.state_dim()),
        d_(model.obs_dim()),
        nn_(model.state_dim(), model.state_dim()) {
    moments_.InitBelief(belief_);
    Reset(model.initial_set);
  }

 private:
  void DoReset(const Ellipsoid& initial_set) override {
    moments_.Reset(initial_set);
    moments_.Publish(belief_);
  }

  StepStatus DoPredict(const VecRef& u) override {
    Vec& x = moments_.mean();
    Mat& sigma = moments_.covariance();
    x_next_.noalias() = a_ * x;
    if (input_dim() > 0) x_next_.noalias() += b_ * u;
    x.swap(x_next_);
    nn_.noalias() = a_ * sigma;
    sigma.noalias() = nn_ * a_.transpose();
    sigma += q_;
    Symmetrize(sigma);
    moments_.Publish(belief_);
    return StepStatus::kOk;
  }

  StepStatus DoUpdate(const VecRef& y) override {
    d_ = y;
    d_.noalias() -= c_ * moments_.mean();
    const StepStatus status = update_.ApplyLinear(c_, d_, moments_.mean(), moments_.covariance());
    if (status == StepStatus::kOk) moments_.Publish(belief_);
    return status;
  }

  const Mat a_;
  const Mat b_;
  const Mat c_;
  const Mat q_;  // moment-matched process covariance
  GaussianMoments moments_;
  KalmanUpdate update_;  // holds the moment-matched observation covariance
  // Workspaces, sized once so the per-step calls do not allocate.
  Vec x_next_;
  Vec d_;
  Mat nn_;
};

}  // namespace

void RegisterKalmanFilter(Registry& registry) {
  EstimatorInfo info;
  info.name = "kf";
  info.description =
      "Kalman filter, covariances moment-matched to the bounds (uniform); belief = chi-square "
      "confidence ellipsoid";
  info.guarantee = Guarantee::kConfidence;
  info.belief_form = BeliefForm::kGaussian;
  info.params = {gaussian_internal::ConfidenceParam(), gaussian_internal::UpdateFormParam()};
  info.factory = [](const SystemModel& model,
                    const ParamValues& params) -> std::unique_ptr<Estimator> {
    return std::make_unique<KalmanFilter>(model.linear, params.GetDouble("confidence"),
                                          gaussian_internal::UpdateFormFromParams(params));
  };
  registry.Add(std::move(info));
}

}  // namespace bb
