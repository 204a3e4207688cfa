// sm-ellipsoid: the ellipsoidal set-membership filter for linear UBB models (docs/estimators/
// sm-ellipsoid.md). Predict: outer bound of A E A^T (+) W (SEED-NOTES item 1). Update: outer bound
// of the intersection with the measurement set (item 2), one strip per row for box noise, the
// lambda-optimal ellipsoidal update for ellipsoidal noise.
#include "bb/estimators/set_membership/sm_ellipsoid.h"

#include <fmt/format.h>

#include <memory>
#include <string>

#include "bb/core/error.h"
#include "bb/core/intersection.h"
#include "bb/core/minkowski.h"

namespace bb {
namespace {

// An ellipsoidal observation bound E(0, R) with a singular R is replaced by E(0, R + eps I) with
// eps = kRegularize * max eigenvalue: a superset (so still sound), 1e-9 relative, and definite as
// the ellipsoidal update needs. A bound with R = 0 (exact measurements) uses zero-width strips.
constexpr double kRegularize = 1e-9;

struct SmEllipsoidOptions {
  SetCriterion criterion = SetCriterion::kMinTrace;
  int det_iterations = MinkowskiSumBuilder::kDefaultMaxIterations;
};

// Belief: guaranteed (level 1): it contains x_t whenever x_0 is in the initial set and the noise
// respects its bounds (up to kContainmentTol and kPositionResolution, see ellipsoid.h).
// Statuses: kInconsistent when the observation contradicts the bounds (an empty intersection):
// the predicted set is kept for that step. kDegenerate when the set has lost every direction
// (tr P = 0: a point, still exact) or the numbers are not finite: an update that breaks down
// keeps the predicted set; a prediction that overflows leaves a non-finite set, which contains
// nothing and so can never pass for a bound. The min-determinant prediction falls back to
// min-trace when the sum is singular (not a status: the set is as sound).
// Workspaces are sized in the constructor; Predict/Update/UpdateMissing never allocate (for n up
// to ~100: Eigen's blocked products take their buffers from the stack below 128 KB).
class SmEllipsoid final : public Estimator {
 public:
  SmEllipsoid(const LinearModel& model, const SmEllipsoidOptions& options)
      : Estimator(model.state_dim(), model.input_dim(), model.obs_dim()),
        options_(options),
        a_(model.A),
        b_(model.B),
        c_(model.C),
        c_t_(model.C.transpose()),
        process_box_(model.process_noise.is_box()),
        process_widths_(model.process_noise.half_widths()),
        process_shape_(model.process_noise.ellipsoid_shape()),
        builder_(model.state_dim(), 2, model.state_dim(), options.det_iterations),
        strip_(model.state_dim()),
        ellipsoidal_(model.state_dim(), model.obs_dim()),
        center_tmp_(model.state_dim()),
        ap_(model.state_dim(), model.state_dim()),
        apat_(model.state_dim(), model.state_dim()),
        saved_center_(model.state_dim()),
        saved_shape_(model.state_dim(), model.state_dim()) {
    const NoiseBound& obs = model.observation_noise;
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
      }
    }
    belief_.guarantee = Guarantee::kGuaranteed;
    belief_.level = 1.0;
    belief_.set = model.initial_set;
  }

 private:
  void DoReset(const Ellipsoid& initial_set) override {
    belief_.set = initial_set;
    belief_.guarantee = Guarantee::kGuaranteed;
    belief_.level = 1.0;
  }

  StepStatus DoPredict(const VecRef& u) override {
    Vec& c = belief_.set.mutable_center();
    Mat& p = belief_.set.mutable_shape();
    center_tmp_.noalias() = a_ * c;
    if (b_.cols() > 0) center_tmp_.noalias() += b_ * u;
    c = center_tmp_;
    ap_.noalias() = a_ * p;
    apat_.noalias() = ap_ * a_.transpose();
    if (options_.criterion == SetCriterion::kMinTrace) {
      MinTraceSum(p);
      return Health();
    }
    builder_.Clear();
    builder_.AddShape(apat_);
    if (process_box_) {
      // A box is the sum of its axis segments, never a ball (SEED-NOTES item 1).
      for (int i = 0; i < state_dim(); ++i) builder_.AddAxisSegment(i, process_widths_(i));
    } else {
      builder_.AddShape(process_shape_);
    }
    builder_.Finish(options_.criterion, p);
    return Health();
  }

  // The minimum-trace bound of A P A^T (+) W, the closed form that MinkowskiSumBuilder::Finish
  // computes for these terms (SEED-NOTES item 1), fused into one symmetric pass for the common
  // case: P = s (A P A^T / s_0 + sum_i W_i / s_i), s_i = sqrt(tr W_i), s = sum_i s_i, with the
  // box as its n axis segments (s_i = q_i, W_i / s_i = q_i e_i e_i^T) or Q as one term. Terms of
  // zero trace are skipped.
  void MinTraceSum(Mat& p) const {
    const int n = state_dim();
    const double s0 = std::sqrt(std::max(0.0, apat_.trace()));
    const double s_noise =
        process_box_ ? process_widths_.sum() : std::sqrt(std::max(0.0, process_shape_.trace()));
    const double total = s0 + s_noise;
    const double w0 = s0 > 0 ? total / s0 : 0.0;
    const double w1 = s_noise > 0 ? (process_box_ ? total : total / s_noise) : 0.0;
    for (int j = 0; j < n; ++j) {
      for (int i = j; i < n; ++i) {
        double value = w0 * 0.5 * (apat_(i, j) + apat_(j, i));
        if (!process_box_) value += w1 * process_shape_(i, j);
        p(i, j) = value;
        p(j, i) = value;
      }
      if (process_box_) p(j, j) += w1 * process_widths_(j);
    }
  }

  StepStatus DoUpdate(const VecRef& y) override {
    Vec& c = belief_.set.mutable_center();
    Mat& p = belief_.set.mutable_shape();
    IntersectionStatus outcome = IntersectionStatus::kUnchanged;
    if (strips_) {
      // Rows are applied one after the other: keep the predicted set for the recovery. (The
      // ellipsoidal update leaves (c, P) untouched itself when it reports empty.)
      saved_center_ = c;
      saved_shape_ = p;
      for (int i = 0; i < obs_dim(); ++i) {
        outcome =
            strip_.Intersect(c, p, c_t_.col(i), y(i), obs_widths_(i), options_.criterion).status;
        if (outcome == IntersectionStatus::kEmpty || outcome == IntersectionStatus::kNonFinite) {
          break;
        }
      }
    } else {
      outcome = ellipsoidal_.Intersect(c, p, c_, y, obs_shape_, options_.criterion).status;
    }
    if (outcome == IntersectionStatus::kEmpty || outcome == IntersectionStatus::kNonFinite) {
      // Documented recovery: keep the predicted set. It is sound whenever the model holds (an
      // update can only shrink it), and the step is flagged.
      if (strips_) {
        c = saved_center_;
        p = saved_shape_;
      }
      return outcome == IntersectionStatus::kEmpty ? StepStatus::kInconsistent
                                                   : StepStatus::kDegenerate;
    }
    return Health();
  }

  // kDegenerate when the set collapsed to a point (tr P = 0: every direction lost) or the numbers
  // are no longer finite (an overflow: no finite set is sound then, and a non-finite set contains
  // nothing, so it can never pass for a valid bound).
  StepStatus Health() const {
    const Ellipsoid& set = belief_.set;
    if (!set.center().allFinite() || !set.shape().allFinite()) return StepStatus::kDegenerate;
    if (!(set.shape().trace() > 0)) return StepStatus::kDegenerate;
    return StepStatus::kOk;
  }

  SmEllipsoidOptions options_;
  Mat a_;
  Mat b_;
  Mat c_;
  Mat c_t_;  // C^T: rows of C as contiguous columns
  bool process_box_;
  Vec process_widths_;
  Mat process_shape_;
  bool strips_ = true;
  Vec obs_widths_;
  Mat obs_shape_;
  MinkowskiSumBuilder builder_;
  StripIntersector strip_;
  EllipsoidalIntersector ellipsoidal_;
  Vec center_tmp_;
  Mat ap_;
  Mat apat_;
  Vec saved_center_;
  Mat saved_shape_;
};

}  // namespace

void RegisterSmEllipsoid(Registry& registry) {
  EstimatorInfo info;
  info.name = "sm-ellipsoid";
  info.description =
      "ellipsoidal set-membership filter: guaranteed outer bounds (min-trace or min-determinant)";
  info.guarantee = Guarantee::kGuaranteed;
  info.params = {
      ParamSpec::Choice("criterion", "trace", {"trace", "determinant"},
                        "outer bound to pick: minimum trace or minimum determinant (volume)"),
      ParamSpec::Int("det_iterations", MinkowskiSumBuilder::kDefaultMaxIterations, 1, 1000,
                     "max fixed-point iterations of the min-determinant prediction"),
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
    return std::make_unique<SmEllipsoid>(model.linear, options);
  };
  registry.Add(std::move(info));
}

}  // namespace bb
