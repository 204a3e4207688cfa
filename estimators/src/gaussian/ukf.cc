// ukf: the unscented Kalman filter, Merwe scaled sigma points, additive noise (see
// docs/estimators/ukf.md; Julier and Uhlmann 2004, Wan and van der Merwe 2000).
//
// Noise model and belief as kf (gaussian_common.h). Every step is one unscented transform of the
// current Gaussian (x, Sigma) through f (Predict) or h (Update), with 2n + 1 sigma points
//   X_0 = x,  X_i = x + L_i,  X_{n+i} = x - L_i,  L L^T = (n + lambda) Sigma (lower Cholesky),
//   lambda = alpha^2 (n + kappa) - n,  Wm_0 = lambda / (n + lambda),
//   Wc_0 = Wm_0 + 1 - alpha^2 + beta,  Wm_i = Wc_i = 1 / (2 (n + lambda))  (i >= 1).
// The noise is additive, so Qc (Predict) and Rc (Update) are added to the transformed covariance;
// the update redraws its sigma points from the predicted moments (the update may also follow a
// Reset directly).
//
// Numerics: the transformed points are kept as deviations D_i = g(X_i) - g(X_0) and the moments
// are formed from those (mean g(X_0) + sum Wm_i D_i), never as a weighted sum of the raw images:
// with alpha = 1e-3 the weights are ~1e6 and a raw sum would lose six digits of the mean. For a
// linear f or h the deviations are the exact images of the square-root columns (A L, C L), so
// ukf equals kf to round-off on linear models whatever alpha is.
#include "bb/estimators/gaussian/ukf.h"

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "bb/core/error.h"
#include "bb/core/linalg.h"
#include "bb/core/small_cholesky.h"
#include "gaussian_common.h"

namespace bb {
namespace {

using gaussian_internal::FlattenedIf;
using gaussian_internal::GaussianMomentsT;
using gaussian_internal::KalmanUpdateT;
using gaussian_internal::UpdateForm;

struct UkfOptions {
  double confidence = 0.99;
  double alpha = 1.0;
  double beta = 2.0;
  double kappa = 0.0;
};

// Belief: the confidence set of kf (level `confidence`, no guarantee under UBB noise).
// Statuses (every fallback is kDegenerate):
//  - Sigma positive definite: the lower Cholesky factor, kOk.
//  - Sigma only positive SEMIdefinite within kSemidefiniteTol (a point or flat initial set, noise
//    of rank < n): the square root P^T L D^1/2 of a pivoted LDL^T; the step is computed with it
//    and reported kDegenerate (the shape lost rank).
//  - Sigma indefinite or not finite (no square root): the step is skipped, belief kept.
//  - An update whose innovation covariance S is not positive definite: the prediction is kept
//    (the gain is undefined), as in kf.
//  - With a negative centre weight Wc_0 (alpha^2 (n + kappa) (2 - alpha^2 + beta) < n, e.g.
//    alpha = 1e-3 with kappa = 0, or a negative kappa) the transformed covariance is not a sum of
//    PSD terms and a strong nonlinearity can make it indefinite; such a result is checked (an
//    extra O(n^3) LDL^T, only for these settings) and, if indefinite, the step is skipped with the
//    belief kept. With Wc_0 >= 0 (the defaults) every covariance is PSD by construction.
// Workspaces are sized in the constructor; Predict/Update/UpdateMissing never allocate.
// N states and P outputs, each a compile-time size (the small sizes FixedFactory knows) or
// Eigen::Dynamic; one source for both, chosen once at construction (`impl`).
template <int N, int P>
class UnscentedKalmanFilterT final : public Estimator {
 public:
  static constexpr bool kFixed = N != Eigen::Dynamic;
  static constexpr int k2N = kFixed ? 2 * N : Eigen::Dynamic;
  using VecN = Eigen::Matrix<double, N, 1>;
  using MatN = Eigen::Matrix<double, N, N>;
  using VecP = Eigen::Matrix<double, P, 1>;
  using MatPN = Eigen::Matrix<double, P, N>;
  using MatN2N = Eigen::Matrix<double, N, k2N>;
  using MatP2N = Eigen::Matrix<double, P, k2N>;

  UnscentedKalmanFilterT(const SystemModel& model, const UkfOptions& options)
      : Estimator(model.state_dim(), model.input_dim(), model.obs_dim()),
        model_(model),
        a_(model.linear.A),
        b_(model.linear.B),
        c_(model.linear.C),
        q_(model.process_noise().UniformCovariance()),
        moments_(model.state_dim(), options.confidence),
        update_(model.state_dim(), model.obs_dim(), model.observation_noise().UniformCovariance(),
                UpdateForm::kStandard),
        sqrt_(model.state_dim(), model.state_dim()),
        ldlt_(model.state_dim()),
        d_sqrt_(model.state_dim()),
        point_(model.state_dim()),
        x_dev_(model.state_dim(), 2 * model.state_dim()),
        x_image0_(model.state_dim()),
        x_offset_(model.state_dim()),
        new_mean_(model.state_dim()),
        new_cov_(model.state_dim(), model.state_dim()),
        y_dev_(model.obs_dim(), 2 * model.state_dim()),
        y_diff_(model.obs_dim(), model.state_dim()),
        y_image0_(model.obs_dim()),
        y_offset_(model.obs_dim()),
        d_(model.obs_dim()) {
    const double n = state_dim();
    scale_ = options.alpha * options.alpha * (n + options.kappa);  // n + lambda
    if (!(scale_ > 0) || !std::isfinite(scale_)) {
      throw std::invalid_argument("UnscentedKalmanFilter: alpha^2 (n + kappa) must be > 0");
    }
    const double wm0 = (scale_ - n) / scale_;
    wc0_ = wm0 + 1 - options.alpha * options.alpha + options.beta;
    wi_ = 1 / (2 * scale_);
    check_psd_ = wc0_ < 0;
    moments_.InitBelief(belief_);
    Reset(model.initial_set());
  }

 private:
  enum class RootStatus { kCholesky, kSemidefinite, kFailed };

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
    const RootStatus root = SquareRoot();
    if (root == RootStatus::kFailed) return StepStatus::kDegenerate;
    const VecN& x = moments_.mean();
    const int n = state_dim();
    if (model_.has_linear_dynamics()) {
      // A x + B u; the deviations are the exact images A L of the square-root columns.
      x_image0_.noalias() = a_ * x;
      if (input_dim() > 0) x_image0_.noalias() += b_ * u;
      x_dev_.leftCols(n).noalias() = a_ * sqrt_;
      x_dev_.rightCols(n) = -x_dev_.leftCols(n);
    } else {
      model_.Propagate(x, u, x_image0_);
      for (int i = 0; i < n; ++i) {
        point_ = x + sqrt_.col(i);
        model_.Propagate(point_, u, x_dev_.col(i));
        point_ = x - sqrt_.col(i);
        model_.Propagate(point_, u, x_dev_.col(n + i));
      }
      x_dev_.colwise() -= x_image0_;
    }
    TransformedMoments(x_dev_, x_image0_, x_offset_, new_mean_, new_cov_);
    new_cov_ += q_;
    if (check_psd_ && !Semidefinite(new_cov_)) return StepStatus::kDegenerate;
    moments_.mean().swap(new_mean_);
    moments_.covariance().swap(new_cov_);
    moments_.Publish(belief_);
    return root == RootStatus::kCholesky ? StepStatus::kOk : StepStatus::kDegenerate;
  }

  StepStatus UpdateStep(const VecRef& y) {
    const RootStatus root = SquareRoot();
    if (root == RootStatus::kFailed) return StepStatus::kDegenerate;
    const VecN& x = moments_.mean();
    const int n = state_dim();
    if (model_.has_linear_observation()) {
      y_image0_.noalias() = c_ * x;
      y_dev_.leftCols(n).noalias() = c_ * sqrt_;
      y_dev_.rightCols(n) = -y_dev_.leftCols(n);
    } else {
      model_.Observe(x, y_image0_);
      for (int i = 0; i < n; ++i) {
        point_ = x + sqrt_.col(i);
        model_.Observe(point_, y_dev_.col(i));
        point_ = x - sqrt_.col(i);
        model_.Observe(point_, y_dev_.col(n + i));
      }
      y_dev_.colwise() -= y_image0_;
    }
    // P_xy^T = sum_i Wc_i (Z_i - z)(X_i - x)^T = Wc_1 (D_+ - D_-) L^T: X_0 - x = 0, and the mean
    // offset cancels in the difference, so this uses the deviations before they are centred.
    y_diff_ = y_dev_.leftCols(n) - y_dev_.rightCols(n);
    update_.cross_covariance_t().noalias() = wi_ * y_diff_ * sqrt_.transpose();
    auto& s = update_.innovation_covariance();
    TransformedMoments(y_dev_, y_image0_, y_offset_, y_image0_, s);
    s += update_.observation_covariance();
    // y_image0_ now holds the predicted observation mean; the base class checked y's size.
    d_ = Eigen::Map<const VecP>(y.data(), y.size()) - y_image0_;
    if (check_psd_) {
      new_mean_ = moments_.mean();  // the prediction, restored if the result is indefinite
      new_cov_ = moments_.covariance();
    }
    const StepStatus status = update_.ApplyMoments(d_, moments_.mean(), moments_.covariance());
    if (status != StepStatus::kOk) return status;
    if (check_psd_ && !Semidefinite(moments_.covariance())) {
      moments_.mean().swap(new_mean_);
      moments_.covariance().swap(new_cov_);
      return StepStatus::kDegenerate;
    }
    moments_.Publish(belief_);
    return root == RootStatus::kCholesky ? StepStatus::kOk : StepStatus::kDegenerate;
  }

  // sqrt_ = L with L L^T = (n + lambda) Sigma: the lower Cholesky factor, computed in place on
  // the preallocated sqrt_; for a covariance that is only semidefinite, P^T L D^1/2 from the
  // pivoted LDL^T (negative pivots within kSemidefiniteTol clamped to zero).
  RootStatus SquareRoot() {
    sqrt_ = scale_ * moments_.covariance();
    bool factored = false;
    if constexpr (kFixed && N >= 3 && N <= small_kernels::kSmallDim) {
      // The unrolled kernel: the same arithmetic as Eigen's LLT, without its call overhead. It
      // pays at n = 4 (a constant-velocity step 226 -> 199 ns); at n = 2 Eigen's fixed-size LLT
      // is faster (108 against 117 ns a step), so n = 2 keeps it.
      const MatN scaled = sqrt_;
      factored = small_kernels::SmallCholesky<N>(scaled.data(), sqrt_.data());
    } else {
      Eigen::LLT<Eigen::Ref<MatN>> llt(sqrt_);  // factorises sqrt_ in place
      factored = llt.info() == Eigen::Success;
    }
    if (factored) {
      sqrt_.template triangularView<Eigen::StrictlyUpper>().setZero();
      return RootStatus::kCholesky;
    }
    if (!Semidefinite(scale_ * moments_.covariance())) return RootStatus::kFailed;
    d_sqrt_ = ldlt_.vectorD().cwiseMax(0.0).cwiseSqrt();
    sqrt_ = ldlt_.matrixL();
    sqrt_ = sqrt_ * d_sqrt_.asDiagonal();
    sqrt_ = ldlt_.transpositionsP().transpose() * sqrt_;  // in place: row swaps
    return RootStatus::kSemidefinite;
  }

  // Factorises m into ldlt_ and tells whether m is PSD: finite, and no pivot below
  // -kSemidefiniteTol times the largest.
  template <typename Derived>
  bool Semidefinite(const Eigen::MatrixBase<Derived>& m) {
    ldlt_.compute(m);
    if (ldlt_.info() != Eigen::Success) return false;
    const auto& d = ldlt_.vectorD();
    const double d_max = d.cwiseAbs().maxCoeff();
    return std::isfinite(d_max) && d.minCoeff() >= -kSemidefiniteTol * d_max;
  }

  // From the 2n deviations D_i = g(X_i) - g(X_0) (columns of `dev`, centred in place) and g(X_0)
  // (`image0`): mean = g(X_0) + mu, mu = sum_i Wm_i D_i, and the covariance (without noise)
  //   Wc_1 sum_i (D_i - mu)(D_i - mu)^T + Wc_0 mu mu^T,
  // symmetrised. (A full product rather than a symmetric rank update: for the small n of most
  // scenarios Eigen's lazy product is ~2x faster than its blocked SYRK.) `mean` may alias
  // `image0`.
  template <typename Dev, typename V, typename M>
  void TransformedMoments(Dev& dev, const V& image0, V& offset, V& mean, M& cov) const {
    offset.noalias() = wi_ * dev.rowwise().sum();
    mean = image0 + offset;
    dev.colwise() -= offset;
    cov.noalias() = wi_ * dev * dev.transpose();
    cov.noalias() += wc0_ * offset * offset.transpose();
    gaussian_internal::SymmetrizeInPlace(cov);
  }

  // Relative tolerance on negative LDL^T pivots for "semidefinite": a pivoted LDL^T of a PSD
  // matrix of rank r < n leaves pivots of size ~ n eps |Sigma| where the exact ones are zero;
  // 1e-10 accepts those for n up to ~10^5 and rejects a genuinely indefinite covariance.
  static constexpr double kSemidefiniteTol = 1e-10;

  const SystemModel model_;
  const MatN a_;                                      // A (used for linear dynamics)
  const Eigen::Matrix<double, N, Eigen::Dynamic> b_;  // B (n x m; used for linear dynamics)
  const MatPN c_;                                     // C (used for a linear observation)
  const MatN q_;                                      // moment-matched process covariance
  GaussianMomentsT<N> moments_;
  KalmanUpdateT<N, P> update_;  // holds the moment-matched observation covariance
  double scale_ = 1;            // n + lambda = alpha^2 (n + kappa)
  double wc0_ = 0;
  double wi_ = 0;  // Wm_i = Wc_i, i >= 1
  bool check_psd_ = false;
  // Workspaces, sized once so the per-step calls do not allocate.
  MatN sqrt_;  // L, n x n
  Eigen::LDLT<MatN> ldlt_;
  VecN d_sqrt_;
  VecN point_;
  MatN2N x_dev_;  // f(X_i) - f(X_0), n x 2n
  VecN x_image0_;
  VecN x_offset_;
  VecN new_mean_;
  MatN new_cov_;
  MatP2N y_dev_;  // h(X_i) - h(X_0), p x 2n
  MatPN y_diff_;  // D_+ - D_-, p x n
  VecP y_image0_;
  VecP y_offset_;
  VecP d_;
};

using Factory = std::unique_ptr<Estimator> (*)(const SystemModel&, const UkfOptions&);

template <int N, int P>
std::unique_ptr<Estimator> Make(const SystemModel& model, const UkfOptions& options) {
  return std::make_unique<UnscentedKalmanFilterT<N, P>>(model, options);
}

// The fixed-size instances: n in {2, 4}, p in {1, 2}, as for kf (pendulum and van-der-pol are
// n = 2; constant-velocity and random-stable-4 of suites/default.yaml are n = 4, p = 2).
Factory FixedFactory(int n, int p) {
  if (n == 2 && p == 1) return &Make<2, 1>;
  if (n == 2 && p == 2) return &Make<2, 2>;
  if (n == 4 && p == 1) return &Make<4, 1>;
  if (n == 4 && p == 2) return &Make<4, 2>;
  return nullptr;
}

}  // namespace

void RegisterUnscentedKalmanFilter(Registry& registry) {
  EstimatorInfo info;
  info.name = "ukf";
  info.description =
      "unscented Kalman filter (Merwe scaled sigma points, additive noise), covariances "
      "moment-matched to the bounds; belief = chi-square confidence ellipsoid";
  info.guarantee = Guarantee::kConfidence;
  info.belief_form = BeliefForm::kGaussian;
  info.accepts_nonlinear = true;
  info.params = {
      gaussian_internal::ConfidenceParam(),
      ParamSpec::Double(
          "alpha", 1.0, 1e-4, 1.0,
          "sigma-point spread: points at +-alpha sqrt(n + kappa) standard deviations"),
      ParamSpec::Double("beta", 2.0, 0.0, 10.0,
                        "prior-distribution weight on the centre point (2 is optimal for a "
                        "Gaussian)"),
      // kappa >= 0 is accepted for every state dimension (n + kappa > 0) and keeps the
      // sigma-point covariance positive semidefinite; a negative kappa was declared but refused
      // for n <= -kappa.
      ParamSpec::Double("kappa", 0.0, 0.0, 1000.0, "secondary scaling (n + kappa > 0)"),
      ParamSpec::Choice("impl", "auto", {"auto", "fixed", "dynamic"},
                        "auto: compile-time sizes for n in {2, 4} with p in {1, 2}, else "
                        "dynamic; same filter to round-off"),
  };
  info.factory = [](const SystemModel& model,
                    const ParamValues& params) -> std::unique_ptr<Estimator> {
    UkfOptions options;
    options.confidence = params.GetDouble("confidence");
    options.alpha = params.GetDouble("alpha");
    options.beta = params.GetDouble("beta");
    options.kappa = params.GetDouble("kappa");
    if (!(model.state_dim() + options.kappa > 0)) {
      throw InputError("estimator ukf",
                       fmt::format("kappa = {}: n + kappa must be > 0 (state dimension n = {})",
                                   options.kappa, model.state_dim()));
    }
    const std::string& impl = params.GetString("impl");
    Factory make = impl == "dynamic" ? nullptr : FixedFactory(model.state_dim(), model.obs_dim());
    if (impl == "fixed" && make == nullptr) {
      throw InputError("estimator ukf: impl",
                       fmt::format("no fixed-size instance for n = {}, p = {} (use auto or "
                                   "dynamic; docs/estimators/ukf.md lists the sizes)",
                                   model.state_dim(), model.obs_dim()));
    }
    if (make == nullptr) make = &Make<Eigen::Dynamic, Eigen::Dynamic>;
    return make(model, options);
  };
  registry.Add(std::move(info));
}

}  // namespace bb
