// What the Gaussian family (kf, ekf, ukf) shares: the moment-matched initial moments, the
// chi-square confidence ellipsoid that is their belief, the `confidence` and `update` parameters,
// and the Kalman measurement update. One implementation, so the three filters agree to round-off
// on linear models (tests/estimators/gaussian_filters_test.cc) and cannot drift apart.
//
// The moments and the update are templates over the state and observation dimensions: N and P are
// either compile-time sizes (kf's fixed-size path for small models, docs/estimators/kf.md) or
// Eigen::Dynamic (ekf, ukf and kf on any other size). The same code is instantiated for both, so
// the fixed and dynamic paths cannot compute different filters.
// Internal to the estimators library (see docs/estimators/kf.md, ekf.md, ukf.md).
#pragma once

#include <Eigen/Cholesky>

#include "bb/core/belief.h"
#include "bb/core/ellipsoid.h"
#include "bb/core/linalg.h"
#include "bb/core/params.h"
#include "bb/core/step_status.h"

namespace bb::gaussian_internal {

// Calls f with every call inside it inlined (the Eigen kernels included), so a fixed-size step
// is one straight-line function whose small intermediates stay in registers; without it the
// compiler keeps several kernels out of line and kf's n = 4 step is ~1.4x slower
// (docs/benchmarks.md). Only the fixed-size instances use it: inlining the dynamic GEMM paths
// would grow the code for nothing.
template <typename F>
#if defined(__GNUC__) || defined(__clang__)
__attribute__((flatten))
#endif
auto Flattened(F&& f) {
  return f();
}

// Flattened for a fixed-size instance (kFixed), a plain call for the dynamic one: the body of
// every filter's DoPredict and DoUpdate.
template <bool kFixed, typename F>
auto FlattenedIf(F&& f) {
  if constexpr (kFixed) {
    return Flattened(f);
  } else {
    return f();
  }
}

// `confidence`: the belief set is the chi-square ellipsoid at this level (default 0.99).
ParamSpec ConfidenceParam();

// Covariance measurement update: the Joseph form (I - K H) Sigma (I - K H)^T + K R K^T, a sum of
// PSD terms that stays PSD under round-off (Bucy and Joseph 1968), or the short form
// (I - K H) Sigma. Equal in exact arithmetic for the optimal gain.
enum class UpdateForm { kJoseph, kStandard };
// `update`: joseph | standard (default joseph).
ParamSpec UpdateFormParam();
UpdateForm UpdateFormFromParams(const ParamValues& params);

// The chi2_n quantile at `confidence` (Boost.Math); throws std::invalid_argument unless
// 0 < confidence < 1.
double ChiSquareQuantile(int state_dim, double confidence);

// The closed-form 2 x 2 solve is used when det S > kClosedFormMinDetRatio * S_00 * S_11, i.e. when
// the correlation rho of the two innovations has 1 - rho^2 > 1e-6. The cofactor determinant
// S_00 S_11 - S_10^2 is then computed with a relative error below ~3 u / 1e-6 < 1e-9 (u = 2^-53),
// and the inverse is as accurate as the LLT's solve. Below it (nearly collinear innovations, or a
// singular S) the LLT decides, so kDegenerate is reported exactly as before.
inline constexpr double kClosedFormMinDetRatio = 1e-6;

// (m + m^T) / 2 in place, entry by entry as bb::Symmetrize does, for any matrix type.
template <typename Derived>
void SymmetrizeInPlace(Eigen::MatrixBase<Derived>& m) {
  const Eigen::Index n = m.rows();
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i + 1; j < n; ++j) {
      const double mean = (m(i, j) + m(j, i)) / 2;
      m(i, j) = mean;
      m(j, i) = mean;
    }
  }
}

// sigma = (T + T^T) / 2 with T = sigma - a b^T - c d^T (the second term only when `c` is given).
// A fixed size evaluates T into a local and writes sigma once; a dynamic size subtracts in place
// and symmetrises in place, allocation-free.
template <typename MatN, typename A, typename B>
void SubtractSymmetrized(MatN& sigma, const Eigen::MatrixBase<A>& a,
                         const Eigen::MatrixBase<B>& b) {
  if constexpr (MatN::SizeAtCompileTime != Eigen::Dynamic) {
    const MatN t = sigma - a * b.transpose();
    sigma = 0.5 * (t + t.transpose());
  } else {
    sigma.noalias() -= a * b.transpose();
    SymmetrizeInPlace(sigma);
  }
}
template <typename MatN, typename A, typename B, typename C, typename D>
void SubtractSymmetrized(MatN& sigma, const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b,
                         const Eigen::MatrixBase<C>& c, const Eigen::MatrixBase<D>& d) {
  if constexpr (MatN::SizeAtCompileTime != Eigen::Dynamic) {
    const MatN t = sigma - a * b.transpose() - c * d.transpose();
    sigma = 0.5 * (t + t.transpose());
  } else {
    sigma.noalias() -= a * b.transpose();
    sigma.noalias() -= c * d.transpose();
    SymmetrizeInPlace(sigma);
  }
}

// The mean and covariance of a Gaussian filter and the belief it publishes,
// E(x, chi2_n(confidence) Sigma): if x_t ~ N(x, Sigma) the set contains x_t with probability
// `confidence` (the chi2_n quantile from Boost.Math). N: the state dimension or Eigen::Dynamic.
template <int N>
class GaussianMomentsT {
 public:
  using VecN = Eigen::Matrix<double, N, 1>;
  using MatN = Eigen::Matrix<double, N, N>;

  // Throws std::invalid_argument unless 0 < confidence < 1.
  GaussianMomentsT(int state_dim, double confidence)
      : confidence_(confidence),
        chi2_(ChiSquareQuantile(state_dim, confidence)),
        x_(VecN::Zero(state_dim)),
        sigma_(MatN::Zero(state_dim, state_dim)) {}

  // x = c, Sigma = P0 / (n + 2): the moments of the uniform distribution in E(c, P0).
  // Allocation-free for an initial set of the right dimension.
  void Reset(const Ellipsoid& initial_set) {
    x_ = initial_set.center();
    // Covariance of the uniform distribution in an n-dimensional ellipsoid E(c, P0).
    sigma_ = initial_set.shape() / (static_cast<double>(x_.size()) + 2.0);
    SymmetrizeInPlace(sigma_);
  }
  // Sizes the belief (set and moments) and sets its guarantee (kConfidence), level and
  // has_moments (once, at construction).
  void InitBelief(Belief& belief) const {
    belief.set = Ellipsoid(static_cast<int>(x_.size()));
    belief.guarantee = Guarantee::kConfidence;
    belief.level = confidence_;
    belief.has_moments = true;
    belief.mean = x_;
    belief.covariance = sigma_;
  }
  // belief.set = E(x, chi2 Sigma), belief.mean = x, belief.covariance = Sigma. Allocation-free
  // once InitBelief sized them. With a fixed N the belief's (dynamic, already sized) storage is
  // written through fixed-size maps, so the copies are unrolled vector stores with no size checks.
  void Publish(Belief& belief) const {
    if constexpr (N != Eigen::Dynamic) {
      Eigen::Map<VecN>(belief.set.mutable_center().data()) = x_;
      Eigen::Map<MatN>(belief.set.mutable_shape().data()) = chi2_ * sigma_;
      Eigen::Map<VecN>(belief.mean.data()) = x_;
      Eigen::Map<MatN>(belief.covariance.data()) = sigma_;
    } else {
      belief.set.mutable_center() = x_;
      belief.set.mutable_shape().noalias() = chi2_ * sigma_;
      belief.mean = x_;
      belief.covariance = sigma_;
    }
  }

  VecN& mean() { return x_; }
  MatN& covariance() { return sigma_; }
  const VecN& mean() const { return x_; }
  const MatN& covariance() const { return sigma_; }
  double confidence() const { return confidence_; }
  double chi2() const { return chi2_; }

 private:
  double confidence_;
  double chi2_;
  VecN x_;
  MatN sigma_;
};

// The Kalman measurement update with innovation d and innovation covariance S:
//   K = P_xy S^-1,  x += K d,  Sigma -= K S K^T  (= K P_xy^T).
// For a linear(ised) observation matrix H (kf, ekf), P_xy = Sigma H^T, S = H Sigma H^T + R, and
// Joseph's form is available. The unscented filter fills S and P_xy^T itself (ukf). Workspaces are
// sized in the constructor; Apply* never allocate. N, P: state and observation dimensions or
// Eigen::Dynamic. S^-1 is applied in closed form for p = 1 (S > 0) and for p = 2 when S is well
// conditioned (kClosedFormMinDetRatio), by an LLT otherwise.
template <int N, int P>
class KalmanUpdateT {
 public:
  using VecN = Eigen::Matrix<double, N, 1>;
  using MatN = Eigen::Matrix<double, N, N>;
  using MatP = Eigen::Matrix<double, P, P>;
  using MatPN = Eigen::Matrix<double, P, N>;
  using MatNP = Eigen::Matrix<double, N, P>;

  // r: the observation covariance (p x p).
  KalmanUpdateT(int state_dim, int obs_dim, const Mat& r, UpdateForm form)
      : r_(r),
        form_(form),
        cs_(obs_dim, state_dim),
        pxy_(state_dim, obs_dim),
        s_(obs_dim, obs_dim),
        k_(state_dim, obs_dim),
        e_(state_dim, obs_dim),
        llt_(obs_dim) {}

  // The update with observation matrix h (p x n) and innovation d = y - y_hat. kOk, or
  // kDegenerate when S is not positive definite (the gain is undefined: x and Sigma unchanged).
  template <typename H, typename D>
  StepStatus ApplyLinear(const Eigen::MatrixBase<H>& h, const Eigen::MatrixBase<D>& innovation,
                         VecN& x, MatN& sigma) {
    pxy_.noalias() = sigma * h.transpose();  // P_xy = Sigma H^T
    s_ = r_;
    s_.noalias() += h * pxy_;
    const StepStatus status = Gain(innovation, x);
    if (status != StepStatus::kOk) return status;
    if (form_ == UpdateForm::kJoseph) {
      // (I - K H) Sigma (I - K H)^T + K R K^T = Sigma - K P_xy^T - E K^T with E = P_xy - K S,
      // an identity for any gain K. E is the residual of the gain equation K S = P_xy: zero for
      // the exact gain, so the correction is second order in the gain's round-off, which is what
      // the Joseph form buys. O(n^2 p) rather than the O(n^3) of the two n x n products of the
      // textbook evaluation (docs/estimators/kf.md).
      e_ = pxy_;
      e_.noalias() -= k_ * s_;
      SubtractSymmetrized(sigma, k_, pxy_, e_, k_);
    } else {
      SubtractSymmetrized(sigma, k_, pxy_);  // (I - K H) Sigma
    }
    return StepStatus::kOk;
  }
  // The update from the moments the caller wrote into innovation_covariance() (S, including R)
  // and cross_covariance_t() (P_xy^T, p x n); always the short form Sigma - K S K^T. Same
  // statuses as ApplyLinear.
  template <typename D>
  StepStatus ApplyMoments(const Eigen::MatrixBase<D>& innovation, VecN& x, MatN& sigma) {
    pxy_ = cs_.transpose();
    const StepStatus status = Gain(innovation, x);
    if (status != StepStatus::kOk) return status;
    SubtractSymmetrized(sigma, k_, pxy_);  // K S K^T = P_xy S^-1 P_xy^T
    return StepStatus::kOk;
  }

  const MatP& observation_covariance() const { return r_; }
  MatP& innovation_covariance() { return s_; }
  MatPN& cross_covariance_t() { return cs_; }

 private:
  // K = P_xy S^-1 into k_ (S read from its lower triangle, as the LLT does) and adds K d to x;
  // kDegenerate (x unchanged) when S is not positive definite.
  template <typename D>
  StepStatus Gain(const Eigen::MatrixBase<D>& innovation, VecN& x) {
    if (!ClosedFormSolve() && !LltSolve()) {
      // S is singular only when both the predicted covariance and R are degenerate along some
      // observed direction; the gain is then undefined, so keep the prediction and say so.
      return StepStatus::kDegenerate;
    }
    x.noalias() += k_ * innovation;
    return StepStatus::kOk;
  }

  // k_ = P_xy S^-1 in closed form when p is 1 or 2 and S is well conditioned; false otherwise
  // (k_ untouched).
  bool ClosedFormSolve() {
    if constexpr (P == 1 || P == Eigen::Dynamic) {
      if (s_.rows() == 1) {
        const double s = s_(0, 0);
        if (!(s > 0)) return false;
        k_ = pxy_ / s;
        return true;
      }
    }
    if constexpr (P == 2 || P == Eigen::Dynamic) {
      if (s_.rows() == 2) {
        const double a = s_(0, 0);
        const double b = s_(1, 0);
        const double c = s_(1, 1);
        const double det = a * c - b * b;
        if (!(a > 0 && c > 0 && det > kClosedFormMinDetRatio * a * c)) return false;
        Eigen::Matrix2d inverse;
        inverse << c, -b, -b, a;
        inverse /= det;
        k_.noalias() = pxy_ * inverse;
        return true;
      }
    }
    return false;
  }

  // K S = P_xy with S = L L^T, solved on the right in K's own (n x p, column-major) storage:
  // K = (P_xy L^-T) L^-1. Solving S K^T = P_xy^T on the left instead needs two n x p transposes
  // and runs Eigen's left-side kernel on a p x n matrix, whose inner loops are p long rather than
  // n: at n = 64, p = 32 that took 22 % of a step against 11 % for this (docs/benchmarks.md).
  bool LltSolve() {
    llt_.compute(s_);
    if (llt_.info() != Eigen::Success) return false;
    k_ = pxy_;
    llt_.matrixU().template solveInPlace<Eigen::OnTheRight>(k_);
    llt_.matrixL().template solveInPlace<Eigen::OnTheRight>(k_);
    return true;
  }

  const MatP r_;
  const UpdateForm form_;
  MatPN cs_;   // P_xy^T as the unscented filter writes it, p x n
  MatNP pxy_;  // P_xy = Sigma H^T, n x p
  MatP s_;     // S, p x p
  MatNP k_;    // K, n x p
  MatNP e_;    // E = P_xy - K S, n x p (Joseph form)
  Eigen::LLT<MatP> llt_;
};

// The dynamic-size instances, for ekf, ukf and kf on sizes without a fixed-size path.
using GaussianMoments = GaussianMomentsT<Eigen::Dynamic>;
using KalmanUpdate = KalmanUpdateT<Eigen::Dynamic, Eigen::Dynamic>;

}  // namespace bb::gaussian_internal
