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

#include <fmt/format.h>

#include <memory>
#include <string>

#include "bb/core/error.h"
#include "bb/core/linalg.h"
#include "gaussian_common.h"

namespace bb {
namespace {

using gaussian_internal::FlattenedIf;
using gaussian_internal::GaussianMomentsT;
using gaussian_internal::KalmanUpdateT;
using gaussian_internal::UpdateForm;

// N states and P outputs, each a compile-time size (the small sizes FixedFactory knows) or
// Eigen::Dynamic; one source for both, chosen once at construction (`impl`). The model's maps
// and Jacobians are called through SmoothMap on dynamic views of the fixed-size storage.
template <int N, int P>
class ExtendedKalmanFilterT final : public Estimator {
 public:
  static constexpr bool kFixed = N != Eigen::Dynamic;
  using VecN = Eigen::Matrix<double, N, 1>;
  using MatN = Eigen::Matrix<double, N, N>;
  using VecP = Eigen::Matrix<double, P, 1>;
  using MatPN = Eigen::Matrix<double, P, N>;

  ExtendedKalmanFilterT(const SystemModel& model, double confidence, UpdateForm form)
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
    return FlattenedIf<kFixed>([&] { return PredictStep(u); });
  }
  StepStatus DoUpdate(const VecRef& y) override {
    return FlattenedIf<kFixed>([&] { return UpdateStep(y); });
  }

  StepStatus PredictStep(const VecRef& u) {
    VecN& x = moments_.mean();
    MatN& sigma = moments_.covariance();
    model_.DynamicsJacobian(x, u, f_jac_);
    model_.Propagate(x, u, x_next_);
    x.swap(x_next_);
    nn_.noalias() = f_jac_ * sigma;
    sigma.noalias() = nn_ * f_jac_.transpose();
    sigma += q_;
    gaussian_internal::SymmetrizeInPlace(sigma);
    moments_.Publish(belief_);
    return StepStatus::kOk;
  }

  StepStatus UpdateStep(const VecRef& y) {
    model_.Observe(moments_.mean(), y_hat_);
    model_.ObservationJacobian(moments_.mean(), h_jac_);
    // The base class checked y's size; the map gives the difference its compile-time size.
    d_ = Eigen::Map<const VecP>(y.data(), y.size()) - y_hat_;
    const StepStatus status =
        update_.ApplyLinear(h_jac_, d_, moments_.mean(), moments_.covariance());
    if (status == StepStatus::kOk) moments_.Publish(belief_);
    return status;
  }

  const SystemModel model_;
  const MatN q_;  // moment-matched process covariance
  GaussianMomentsT<N> moments_;
  KalmanUpdateT<N, P> update_;  // holds the moment-matched observation covariance
  // Workspaces, sized once so the per-step calls do not allocate.
  VecN x_next_;
  VecP y_hat_;
  VecP d_;
  MatN f_jac_;   // df/dx, n x n
  MatPN h_jac_;  // dh/dx, p x n
  MatN nn_;
};

using Factory = std::unique_ptr<Estimator> (*)(const SystemModel&, double, UpdateForm);

template <int N, int P>
std::unique_ptr<Estimator> Make(const SystemModel& model, double confidence, UpdateForm form) {
  return std::make_unique<ExtendedKalmanFilterT<N, P>>(model, confidence, form);
}

// The fixed-size instances: n in {2, 4}, p in {1, 2}, as for kf and ukf.
Factory FixedFactory(int n, int p) {
  if (n == 2 && p == 1) return &Make<2, 1>;
  if (n == 2 && p == 2) return &Make<2, 2>;
  if (n == 4 && p == 1) return &Make<4, 1>;
  if (n == 4 && p == 2) return &Make<4, 2>;
  return nullptr;
}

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
  info.params = {gaussian_internal::ConfidenceParam(), gaussian_internal::UpdateFormParam(),
                 ParamSpec::Choice("impl", "auto", {"auto", "fixed", "dynamic"},
                                   "auto: compile-time sizes for n in {2, 4} with p in {1, 2}, "
                                   "else dynamic; same filter to round-off")};
  info.factory = [](const SystemModel& model,
                    const ParamValues& params) -> std::unique_ptr<Estimator> {
    const std::string& impl = params.GetString("impl");
    Factory make = impl == "dynamic" ? nullptr : FixedFactory(model.state_dim(), model.obs_dim());
    if (impl == "fixed" && make == nullptr) {
      throw InputError("estimator ekf: impl",
                       fmt::format("no fixed-size instance for n = {}, p = {} (use auto or "
                                   "dynamic; docs/estimators/ekf.md lists the sizes)",
                                   model.state_dim(), model.obs_dim()));
    }
    if (make == nullptr) make = &Make<Eigen::Dynamic, Eigen::Dynamic>;
    return make(model, params.GetDouble("confidence"),
                gaussian_internal::UpdateFormFromParams(params));
  };
  registry.Add(std::move(info));
}

}  // namespace bb
