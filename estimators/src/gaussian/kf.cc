// kf: the Kalman filter with covariances moment-matched to the UBB bounds (see
// docs/estimators/kf.md).
//
// Noise model: w ~ (0, Qc), v ~ (0, Rc) with Qc, Rc the covariances of the uniform distributions
// on the declared bounds (NoiseBound::UniformCovariance), x_0 ~ (c, P0 / (n + 2)), the covariance
// of the uniform distribution in the initial ellipsoid E(c, P0). Belief: the confidence ellipsoid
// E(x_hat, chi2_n(confidence) Sigma), exact coverage if the errors were Gaussian with covariance
// Sigma; under UBB noise this is not a guarantee, which is what the benchmark measures.
#include "bb/estimators/gaussian/kf.h"

#include <Eigen/Cholesky>
#include <boost/math/distributions/chi_squared.hpp>
#include <memory>
#include <stdexcept>

#include "bb/core/linalg.h"

namespace bb {
namespace {

enum class UpdateForm { kJoseph, kStandard };

class KalmanFilter final : public Estimator {
 public:
  KalmanFilter(const LinearModel& model, double confidence, UpdateForm form)
      : Estimator(model.state_dim(), model.input_dim(), model.obs_dim()),
        a_(model.A),
        b_(model.B),
        c_(model.C),
        q_(model.process_noise.UniformCovariance()),
        r_(model.observation_noise.UniformCovariance()),
        chi2_(boost::math::quantile(boost::math::chi_squared(model.state_dim()), confidence)),
        form_(form),
        x_(Vec::Zero(model.state_dim())),
        sigma_(Mat::Zero(model.state_dim(), model.state_dim())),
        x_next_(model.state_dim()),
        d_(model.obs_dim()),
        nn_(model.state_dim(), model.state_dim()),
        ikc_(model.state_dim(), model.state_dim()),
        cs_(model.obs_dim(), model.state_dim()),
        kt_(model.obs_dim(), model.state_dim()),
        kr_(model.state_dim(), model.obs_dim()),
        s_(model.obs_dim(), model.obs_dim()),
        llt_(model.obs_dim()) {
    if (!(confidence > 0 && confidence < 1)) {
      throw std::invalid_argument("KalmanFilter: confidence must be in (0, 1)");
    }
    belief_.set = Ellipsoid(state_dim());
    belief_.guarantee = Guarantee::kConfidence;
    belief_.level = confidence;
    Reset(model.initial_set);
  }

 private:
  void DoReset(const Ellipsoid& initial_set) override {
    x_ = initial_set.center();
    // Covariance of the uniform distribution in an n-dimensional ellipsoid E(c, P0).
    sigma_ = initial_set.shape() / (state_dim() + 2.0);
    Symmetrize(sigma_);
    Publish();
  }

  StepStatus DoPredict(const VecRef& u) override {
    x_next_.noalias() = a_ * x_;
    if (input_dim() > 0) x_next_.noalias() += b_ * u;
    x_.swap(x_next_);
    nn_.noalias() = a_ * sigma_;
    sigma_.noalias() = nn_ * a_.transpose();
    sigma_ += q_;
    Symmetrize(sigma_);
    Publish();
    return StepStatus::kOk;
  }

  StepStatus DoUpdate(const VecRef& y) override {
    d_ = y;
    d_.noalias() -= c_ * x_;
    cs_.noalias() = c_ * sigma_;  // C Sigma, p x n
    s_ = r_;
    s_.noalias() += cs_ * c_.transpose();
    llt_.compute(s_);
    // S = C Sigma C^T + R is singular only when both the predicted covariance and R are
    // degenerate along some observed direction; the gain is then undefined, so keep the
    // prediction and say so.
    if (llt_.info() != Eigen::Success) return StepStatus::kDegenerate;
    kt_ = cs_;
    llt_.solveInPlace(kt_);  // K^T = S^-1 C Sigma
    x_.noalias() += kt_.transpose() * d_;
    if (form_ == UpdateForm::kJoseph) {
      // (I - K C) Sigma (I - K C)^T + K R K^T: a sum of PSD terms, so Sigma stays PSD under
      // round-off (Bucy and Joseph 1968).
      ikc_.noalias() = -kt_.transpose() * c_;
      ikc_.diagonal().array() += 1;
      nn_.noalias() = ikc_ * sigma_;
      sigma_.noalias() = nn_ * ikc_.transpose();
      kr_.noalias() = kt_.transpose() * r_;
      sigma_.noalias() += kr_ * kt_;
    } else {
      sigma_.noalias() -= kt_.transpose() * cs_;  // (I - K C) Sigma
    }
    Symmetrize(sigma_);
    Publish();
    return StepStatus::kOk;
  }

  void Publish() {
    belief_.set.mutable_center() = x_;
    belief_.set.mutable_shape() = chi2_ * sigma_;
  }

  const Mat a_;
  const Mat b_;
  const Mat c_;
  const Mat q_;        // moment-matched process covariance
  const Mat r_;        // moment-matched observation covariance
  const double chi2_;  // chi2_n quantile at the confidence level
  const UpdateForm form_;
  Vec x_;      // mean
  Mat sigma_;  // covariance
  // Workspaces, sized once so the per-step calls do not allocate.
  Vec x_next_;
  Vec d_;
  Mat nn_;
  Mat ikc_;
  Mat cs_;
  Mat kt_;
  Mat kr_;
  Mat s_;
  Eigen::LLT<Mat> llt_;
};

}  // namespace

void RegisterKalmanFilter(Registry& registry) {
  EstimatorInfo info;
  info.name = "kf";
  info.description =
      "Kalman filter, covariances moment-matched to the bounds (uniform); belief = chi-square "
      "confidence ellipsoid";
  info.guarantee = Guarantee::kConfidence;
  info.params = {
      ParamSpec::Double("confidence", 0.99, 0.5, 0.999999,
                        "belief set = chi-square ellipsoid at this level"),
      ParamSpec::Choice("update", "joseph", {"joseph", "standard"},
                        "covariance update: Joseph form (stays PSD) or (I - K C) Sigma"),
  };
  info.factory = [](const SystemModel& model,
                    const ParamValues& params) -> std::unique_ptr<Estimator> {
    const UpdateForm form =
        params.GetString("update") == "joseph" ? UpdateForm::kJoseph : UpdateForm::kStandard;
    return std::make_unique<KalmanFilter>(model.linear, params.GetDouble("confidence"), form);
  };
  registry.Add(std::move(info));
}

}  // namespace bb
