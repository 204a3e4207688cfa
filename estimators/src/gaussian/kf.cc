// kf: the Kalman filter with covariances moment-matched to the UBB bounds (see
// docs/estimators/kf.md).
//
// Noise model: w ~ (0, Qc), v ~ (0, Rc) with Qc, Rc the covariances of the uniform distributions
// on the declared bounds (NoiseBound::UniformCovariance), x_0 ~ (c, P0 / (n + 2)), the covariance
// of the uniform distribution in the initial ellipsoid E(c, P0). Belief: the confidence ellipsoid
// E(x_hat, chi2_n(confidence) Sigma), exact coverage if the errors were Gaussian with covariance
// Sigma; under UBB noise this is not a guarantee, which is what the benchmark measures.
//
// One filter, KalmanFilterT<N, P, M>, instantiated for the small sizes of kKalmanFixedSizes with
// compile-time dimensions and once with Eigen::Dynamic for every other size; the factory picks
// the instance once, at construction (`impl`).
#include "bb/estimators/gaussian/kf.h"

#include <fmt/format.h>

#include <memory>

#include "bb/core/error.h"
#include "bb/core/linalg.h"
#include "gaussian_common.h"

namespace bb {
namespace {

using gaussian_internal::FlattenedIf;
using gaussian_internal::GaussianMomentsT;
using gaussian_internal::KalmanUpdateT;
using gaussian_internal::SymmetrizeInPlace;
using gaussian_internal::UpdateForm;

// N states, P outputs, M inputs, each a compile-time size or Eigen::Dynamic.
template <int N, int P, int M>
class KalmanFilterT final : public Estimator {
 public:
  using VecN = Eigen::Matrix<double, N, 1>;
  using MatN = Eigen::Matrix<double, N, N>;
  using VecP = Eigen::Matrix<double, P, 1>;
  using VecM = Eigen::Matrix<double, M, 1>;
  using MatNM = Eigen::Matrix<double, N, M>;
  using MatPN = Eigen::Matrix<double, P, N>;

  static constexpr bool kFixed = N != Eigen::Dynamic;

  KalmanFilterT(const LinearModel& model, double confidence, UpdateForm form)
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
    return FlattenedIf<kFixed>([&] { return PredictStep(u); });
  }
  StepStatus DoUpdate(const VecRef& y) override {
    return FlattenedIf<kFixed>([&] { return UpdateStep(y); });
  }

  StepStatus PredictStep(const VecRef& u) {
    VecN& x = moments_.mean();
    MatN& sigma = moments_.covariance();
    x_next_.noalias() = a_ * x;
    // The base class checked u's size; the map gives the product its compile-time size.
    if (input_dim() > 0) x_next_.noalias() += b_ * Eigen::Map<const VecM>(u.data(), u.size());
    x = x_next_;
    nn_.noalias() = a_ * sigma;
    if constexpr (kFixed) {
      // Written once from a local, for the reason given at SubtractSymmetrized.
      const MatN t = nn_ * a_.transpose() + q_;
      sigma = 0.5 * (t + t.transpose());
    } else {
      sigma.noalias() = nn_ * a_.transpose();
      sigma += q_;
      SymmetrizeInPlace(sigma);
    }
    moments_.Publish(belief_);
    return StepStatus::kOk;
  }

  StepStatus UpdateStep(const VecRef& y) {
    d_ = Eigen::Map<const VecP>(y.data(), y.size());
    d_.noalias() -= c_ * moments_.mean();
    const StepStatus status = update_.ApplyLinear(c_, d_, moments_.mean(), moments_.covariance());
    if (status == StepStatus::kOk) moments_.Publish(belief_);
    return status;
  }

  const MatN a_;
  const MatNM b_;
  const MatPN c_;
  const MatN q_;  // moment-matched process covariance
  GaussianMomentsT<N> moments_;
  KalmanUpdateT<N, P> update_;  // holds the moment-matched observation covariance
  // Workspaces, sized once so the per-step calls do not allocate.
  VecN x_next_;
  VecP d_;
  MatN nn_;
};

using Factory = std::unique_ptr<Estimator> (*)(const LinearModel&, double, UpdateForm);

template <int N, int P, int M>
std::unique_ptr<Estimator> Make(const LinearModel& model, double confidence, UpdateForm form) {
  return std::make_unique<KalmanFilterT<N, P, M>>(model, confidence, form);
}

struct FixedInstance {
  KalmanSize size;
  Factory make;
};

// The fixed-size instances (docs/estimators/kf.md explains the choice): n in {2, 4}, p in {1, 2},
// m in {0, 1, 2}; constant-velocity is (4, 2, 2), random-stable-4 of suites/default.yaml (4, 2, 1).
constexpr FixedInstance kFixedInstances[] = {
    {{2, 1, 0}, &Make<2, 1, 0>}, {{2, 1, 1}, &Make<2, 1, 1>}, {{2, 1, 2}, &Make<2, 1, 2>},
    {{2, 2, 0}, &Make<2, 2, 0>}, {{2, 2, 1}, &Make<2, 2, 1>}, {{2, 2, 2}, &Make<2, 2, 2>},
    {{4, 1, 0}, &Make<4, 1, 0>}, {{4, 1, 1}, &Make<4, 1, 1>}, {{4, 1, 2}, &Make<4, 1, 2>},
    {{4, 2, 0}, &Make<4, 2, 0>}, {{4, 2, 1}, &Make<4, 2, 1>}, {{4, 2, 2}, &Make<4, 2, 2>},
};

Factory FixedFactory(const KalmanSize& size) {
  for (const FixedInstance& instance : kFixedInstances) {
    if (instance.size == size) return instance.make;
  }
  return nullptr;
}

}  // namespace

std::vector<KalmanSize> KalmanFixedSizes() {
  std::vector<KalmanSize> sizes;
  for (const FixedInstance& instance : kFixedInstances) sizes.push_back(instance.size);
  return sizes;
}

void RegisterKalmanFilter(Registry& registry) {
  EstimatorInfo info;
  info.name = "kf";
  info.description =
      "Kalman filter, covariances moment-matched to the bounds (uniform); belief = chi-square "
      "confidence ellipsoid";
  info.guarantee = Guarantee::kConfidence;
  info.belief_form = BeliefForm::kGaussian;
  info.params = {gaussian_internal::ConfidenceParam(), gaussian_internal::UpdateFormParam(),
                 ParamSpec::Choice("impl", "auto", {"auto", "fixed", "dynamic"},
                                   "auto: compile-time sizes when the model has a fixed-size "
                                   "instance, else dynamic; same filter to round-off")};
  info.factory = [](const SystemModel& model,
                    const ParamValues& params) -> std::unique_ptr<Estimator> {
    const LinearModel& linear = model.linear;
    const KalmanSize size{linear.state_dim(), linear.obs_dim(), linear.input_dim()};
    const std::string& impl = params.GetString("impl");
    Factory make = impl == "dynamic" ? nullptr : FixedFactory(size);
    if (impl == "fixed" && make == nullptr) {
      throw InputError("kf: impl",
                       fmt::format("no fixed-size instance for n = {}, p = {}, m = {} (use auto "
                                   "or dynamic; docs/estimators/kf.md lists the sizes)",
                                   size.n, size.p, size.m));
    }
    if (make == nullptr) make = &Make<Eigen::Dynamic, Eigen::Dynamic, Eigen::Dynamic>;
    return make(linear, params.GetDouble("confidence"),
                gaussian_internal::UpdateFormFromParams(params));
  };
  registry.Add(std::move(info));
}

}  // namespace bb
