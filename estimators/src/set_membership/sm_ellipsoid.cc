// sm-ellipsoid: the ellipsoidal set-membership filter for UBB models (docs/estimators/
// sm-ellipsoid.md). Predict: outer bound of f(E) (+) W by SetPredictor (derivations.md §1; §5
// for a nonlinear f). Update: outer bound of the intersection with the measurement set (§2),
// one strip per row for box noise, the lambda-optimal ellipsoidal update for ellipsoidal noise; a
// nonlinear h is linearised at the predicted centre by ObservationLinearizer and its remainder
// widens the measurement set (§5 applied to h).
#include "bb/estimators/set_membership/sm_ellipsoid.h"

#include <fmt/format.h>

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "bb/core/error.h"
#include "bb/core/intersection.h"
#include "bb/core/minkowski.h"
#include "bb/estimators/set_membership/observation_linearizer.h"
#include "bb/estimators/set_membership/set_predictor.h"
#include "fixed_size_instance.h"

namespace bb {
namespace {

#ifndef BB_INJECT_STEP_DELAY_NS
#define BB_INJECT_STEP_DELAY_NS 0
#endif

// The performance gate's teeth (scripts/perf-check): a build configured with
// -DBB_INJECT_STEP_DELAY_NS=N spins N nanoseconds in every sm-ellipsoid step (the predict), a
// known slowdown the gate must catch. 0 in every normal build, where this compiles to nothing.
inline void InjectedDelay() {
  if constexpr (BB_INJECT_STEP_DELAY_NS > 0) {
    const auto end =
        std::chrono::steady_clock::now() + std::chrono::nanoseconds(BB_INJECT_STEP_DELAY_NS);
    while (std::chrono::steady_clock::now() < end) {
    }
  }
}

// An ellipsoidal observation bound E(0, R) with a singular R is replaced by E(0, R + eps I) with
// eps = kRegularize * max eigenvalue: a superset (so still sound), 1e-9 relative, and definite as
// the ellipsoidal update needs. A bound with R = 0 (exact measurements) uses zero-width strips.
constexpr double kRegularize = 1e-9;

struct SmEllipsoidOptions {
  SetCriterion criterion = SetCriterion::kMinTrace;
  int det_iterations = MinkowskiSumBuilder::kDefaultMaxIterations;
};

// Belief: guaranteed (level 1): it contains x_t whenever x_0 is in the initial set and the noise
// respects its bounds (up to the tolerances of the containment check, see containment.h).
// Statuses: kInconsistent when the observation contradicts the bounds (an empty intersection):
// the predicted set is kept for that step. kDegenerate when the set has lost every direction
// (tr P = 0: a point, still exact) or the numbers are not finite: an update that breaks down
// keeps the predicted set; a prediction that overflows leaves a non-finite set, which contains
// nothing and so can never pass for a bound. The min-determinant prediction falls back to
// min-trace when the sum is singular (not a status: the set is as sound).
// Workspaces are sized in the constructor; Predict/Update/UpdateMissing never allocate (for n up
// to ~100: Eigen's blocked products take their buffers from the stack below 128 KB).
// N is the state dimension at compile time (a linear f of a size FixedFactory knows) or
// Eigen::Dynamic; both run the same code, the fixed size on views of the belief's own storage.
template <int N>
class SmEllipsoidT final : public Estimator {
 public:
  using VecN = Eigen::Matrix<double, N, 1>;
  using MatN = Eigen::Matrix<double, N, N>;

  SmEllipsoidT(const SystemModel& model, const SmEllipsoidOptions& options)
      : Estimator(model.state_dim(), model.input_dim(), model.obs_dim()),
        options_(options),
        predictor_(model, options.criterion, options.det_iterations),
        linearizer_(model),
        strip_(model.state_dim()),
        ellipsoidal_(model.state_dim(), model.obs_dim()),
        saved_center_(model.state_dim()),
        saved_shape_(model.state_dim(), model.state_dim()) {
    const NoiseBound& obs = model.observation_noise();
    if (obs.is_box()) {
      strips_ = true;
      obs_widths_ = obs.half_widths();
    } else {
      const Mat& r = obs.ellipsoid_shape();
      Eigen::SelfAdjointEigenSolver<Mat> eig(r, Eigen::EigenvaluesOnly);
      const double l_max = eig.eigenvalues().maxCoeff();
      if (!(l_max > 0)) {
        strips_ = true;
        obs_widths_ = Vec::Zero(obs.dim());
      } else {
        strips_ = false;
        obs_shape_ = r;
        if (eig.eigenvalues().minCoeff() < kRegularize * l_max) {
          obs_shape_.diagonal().array() += kRegularize * l_max;
        }
        if (!linearizer_.is_linear()) {
          // E(0, R) (+) remainder box, one shape and p axis segments, per step.
          r_builder_.emplace(model.obs_dim(), 1, model.obs_dim());
          effective_r_ = obs_shape_;
        }
      }
    }
    belief_.guarantee = Guarantee::kGuaranteed;
    belief_.level = 1.0;
    belief_.set = model.initial_set();
  }

 private:
  void DoReset(const Ellipsoid& initial_set) override {
    belief_.set = initial_set;
    belief_.guarantee = Guarantee::kGuaranteed;
    belief_.level = 1.0;
  }

  // The belief's centre and shape with the compile-time size (no copy).
  Eigen::Map<VecN> Center() {
    Vec& c = belief_.set.mutable_center();
    return {c.data(), c.size()};
  }
  Eigen::Map<MatN> Shape() {
    Mat& p = belief_.set.mutable_shape();
    return {p.data(), p.rows(), p.cols()};
  }

  StepStatus DoPredict(const VecRef& u) override {
    InjectedDelay();
    return predictor_.Predict(Center(), Shape(), u);
  }

  StepStatus DoUpdate(const VecRef& y) override {
    Vec& c = belief_.set.mutable_center();
    Mat& p = belief_.set.mutable_shape();
    // A nonlinear h is linearised once, at the predicted set: the truth lies in its box hull,
    // where the remainder bound holds, whatever the strips do afterwards. For a linear h the
    // linearizer holds H = C (and H^T) and y is used as it is.
    const bool linear_h = linearizer_.is_linear();
    if (!linear_h && !linearizer_.Linearize(belief_.set, y)) return StepStatus::kDegenerate;
    IntersectionStatus outcome = IntersectionStatus::kUnchanged;
    if (strips_) {
      // Rows are applied one after the other: keep the predicted set for the recovery. (The
      // ellipsoidal update leaves (c, P) untouched itself when it reports empty.)
      saved_center_ = Center();
      saved_shape_ = Shape();
      outcome =
          linear_h ? ApplyStrips<false>(y) : ApplyStrips<true>(linearizer_.linear_observation());
    } else if (linear_h) {
      outcome =
          ellipsoidal_.Intersect(c, p, linearizer_.jacobian(), y, obs_shape_, options_.criterion)
              .status;
    } else {
      // v + r lies in E(0, R) (+) box(rho): its min-trace outer bound is the effective R.
      r_builder_->Clear();
      r_builder_->AddShape(obs_shape_);
      for (int i = 0; i < obs_dim(); ++i) r_builder_->AddAxisSegment(i, linearizer_.remainder()(i));
      r_builder_->Finish(SetCriterion::kMinTrace, effective_r_);
      outcome = ellipsoidal_
                    .Intersect(c, p, linearizer_.jacobian(), linearizer_.linear_observation(),
                               effective_r_, options_.criterion)
                    .status;
    }
    if (outcome == IntersectionStatus::kEmpty || outcome == IntersectionStatus::kNonFinite) {
      // Documented recovery: keep the predicted set. It is sound whenever the model holds (an
      // update can only shrink it), and the step is flagged.
      if (strips_) {
        Center() = saved_center_;
        Shape() = saved_shape_;
      }
      return outcome == IntersectionStatus::kEmpty ? StepStatus::kInconsistent
                                                   : StepStatus::kDegenerate;
    }
    return Health();
  }

  // The strips |(H x)_i - y_i| <= r_i (+ rho_i with kWithRemainder), one row after the other; the
  // status of the last row applied. With the remainder: |h_i(x) - y_i| <= r_i and
  // |h_i(x) - (H x)_i - (y_lin - y)_i| <= rho_i give exactly |(H x)_i - y_lin_i| <= r_i + rho_i.
  template <bool kWithRemainder>
  IntersectionStatus ApplyStrips(const VecRef& y) {
    Eigen::Map<VecN> c = Center();
    Eigen::Map<MatN> p = Shape();
    const Mat& h_t = linearizer_.jacobian_transpose();
    IntersectionStatus outcome = IntersectionStatus::kUnchanged;
    for (int i = 0; i < obs_dim(); ++i) {
      const double half_width =
          kWithRemainder ? obs_widths_(i) + linearizer_.remainder()(i) : obs_widths_(i);
      const Eigen::Map<const VecN> row(h_t.col(i).data(), h_t.rows());
      outcome = strip_.Intersect(c, p, row, y(i), half_width, options_.criterion).status;
      if (outcome == IntersectionStatus::kEmpty || outcome == IntersectionStatus::kNonFinite) break;
    }
    return outcome;
  }

  // kDegenerate when the set collapsed to a point (tr P = 0: every direction lost) or the numbers
  // are no longer finite (an overflow: no finite set is sound then, and a non-finite set contains
  // nothing, so it can never pass for a valid bound).
  StepStatus Health() const {
    const Ellipsoid& set = belief_.set;
    const Eigen::Map<const VecN> c(set.center().data(), set.center().size());
    const Eigen::Map<const MatN> p(set.shape().data(), set.shape().rows(), set.shape().cols());
    if (!c.allFinite() || !p.allFinite()) return StepStatus::kDegenerate;
    if (!(p.trace() > 0)) return StepStatus::kDegenerate;
    return StepStatus::kOk;
  }

  SmEllipsoidOptions options_;
  SetPredictorT<N> predictor_;
  ObservationLinearizer linearizer_;
  bool strips_ = true;
  Vec obs_widths_;
  Mat obs_shape_;
  std::optional<MinkowskiSumBuilder> r_builder_;  // set for a nonlinear h with ellipsoidal noise
  Mat effective_r_;
  StripIntersectorT<N> strip_;
  EllipsoidalIntersector ellipsoidal_;
  VecN saved_center_;
  MatN saved_shape_;
};

}  // namespace

void RegisterSmEllipsoid(Registry& registry) {
  EstimatorInfo info;
  info.name = "sm-ellipsoid";
  info.description =
      "ellipsoidal set-membership filter: guaranteed outer bounds (min-trace or min-determinant); "
      "nonlinear models by linearisation with a bounded Lagrange remainder";
  info.guarantee = Guarantee::kGuaranteed;
  info.accepts_nonlinear = true;
  info.params = {
      ParamSpec::Choice("criterion", "trace", {"trace", "determinant"},
                        "outer bound to pick: minimum trace or minimum determinant (volume)"),
      ParamSpec::Int("det_iterations", MinkowskiSumBuilder::kDefaultMaxIterations, 1, 1000,
                     "max fixed-point iterations of the min-determinant prediction"),
      set_membership_internal::ImplParam(),
  };
  info.factory = [](const SystemModel& model,
                    const ParamValues& params) -> std::unique_ptr<Estimator> {
    SmEllipsoidOptions options;
    const std::string& criterion = params.GetString("criterion");
    const auto parsed = SetCriterionFromString(criterion);
    if (!parsed) {
      throw InputError("estimator sm-ellipsoid: criterion",
                       fmt::format("'{}' is not one of: trace, determinant", criterion));
    }
    options.criterion = *parsed;
    options.det_iterations = static_cast<int>(params.GetInt("det_iterations"));
    return set_membership_internal::MakeInstance<SmEllipsoidT>("sm-ellipsoid", model, options,
                                                               params.GetString("impl"));
  };
  registry.Add(std::move(info));
}

}  // namespace bb
