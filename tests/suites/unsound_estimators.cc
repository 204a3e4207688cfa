#include "unsound_estimators.h"

#include <cmath>
#include <memory>

#include "bb/core/intersection.h"
#include "bb/core/minkowski.h"

namespace bb {
namespace {

// The set-membership filter of SEED-NOTES items 1 and 2 built from core's sound parts (the
// minimum-trace Minkowski sum; the strip and ellipsoidal intersections), with one bug.
enum class Bug {
  // The update's shape scaled by (1 - lambda) instead of 1 / (1 - lambda): the sound result at
  // core's lambda times (1 - lambda)^2. (An exact rank-one update, lambda = 0, stays exact.)
  kStripScale,
  kBoxAsEllipsoid,  // a box process bound |w_i| <= q_i entered as the ellipsoid E(0, diag(q_i^2))
};

class UnsoundStripFilter final : public Estimator {
 public:
  UnsoundStripFilter(const LinearModel& model, Bug bug)
      : Estimator(model.state_dim(), model.input_dim(), model.obs_dim()),
        model_(model),
        bug_(bug),
        builder_(model.state_dim(), 2, model.state_dim()),
        strip_(model.state_dim()),
        ellipsoidal_(model.state_dim(), model.obs_dim()) {}

 private:
  void DoReset(const Ellipsoid& initial_set) override {
    belief_.set = initial_set;
    belief_.guarantee = Guarantee::kGuaranteed;
    belief_.level = 1;
  }

  StepStatus DoPredict(const VecRef& u) override {
    Vec& c = belief_.set.mutable_center();
    Mat& p = belief_.set.mutable_shape();
    c = model_.A * c + model_.B * u;
    builder_.Clear();
    builder_.AddShape(model_.A * p * model_.A.transpose());
    if (model_.process_noise.is_box() && bug_ == Bug::kBoxAsEllipsoid) {
      // The inscribed ellipsoid: the box corners lie outside it (by sqrt(n) in the gauge).
      const Vec q2 = model_.process_noise.half_widths().array().square();
      builder_.AddShape(Mat(q2.asDiagonal()));
    } else if (model_.process_noise.is_box()) {
      for (int i = 0; i < state_dim(); ++i) {
        builder_.AddAxisSegment(i, model_.process_noise.half_widths()(i));
      }
    } else {
      builder_.AddShape(model_.process_noise.ellipsoid_shape());
    }
    builder_.Finish(SetCriterion::kMinTrace, p);
    return StepStatus::kOk;
  }

  StepStatus DoUpdate(const VecRef& y) override {
    Vec c = belief_.set.center();
    Mat p = belief_.set.shape();
    const NoiseBound& v = model_.observation_noise;
    const auto bugged = [&](const IntersectionStep& step) {
      if (step.status == IntersectionStatus::kEmpty ||
          step.status == IntersectionStatus::kNonFinite) {
        return false;
      }
      if (bug_ == Bug::kStripScale && step.status == IntersectionStatus::kUpdated) {
        p *= (1 - step.lambda) * (1 - step.lambda);
      }
      return true;
    };
    if (v.is_box()) {
      for (int i = 0; i < obs_dim(); ++i) {
        if (!bugged(
                strip_.Intersect(c, p, model_.C.row(i).transpose(), y(i), v.half_widths()(i)))) {
          return StepStatus::kInconsistent;  // the predicted set is kept
        }
      }
    } else if (!bugged(ellipsoidal_.Intersect(c, p, model_.C, y, v.ellipsoid_shape()))) {
      return StepStatus::kInconsistent;
    }
    belief_.set.mutable_center() = c;
    belief_.set.mutable_shape() = p;
    return StepStatus::kOk;
  }

  LinearModel model_;
  Bug bug_;
  MinkowskiSumBuilder builder_;
  StripIntersector strip_;
  EllipsoidalIntersector ellipsoidal_;
};

class ShrunkFilter final : public Estimator {
 public:
  explicit ShrunkFilter(const SystemModel& model)
      : Estimator(model.state_dim(), model.input_dim(), model.obs_dim()),
        inner_(BuiltinRegistry().Create("sm-ellipsoid", model)) {}

 private:
  void DoReset(const Ellipsoid& initial_set) override {
    inner_->Reset(initial_set);
    Report();
  }
  StepStatus DoPredict(const VecRef& u) override { return Report(inner_->Predict(u)); }
  StepStatus DoUpdate(const VecRef& y) override { return Report(inner_->Update(y)); }
  StepStatus DoUpdateMissing() override { return Report(inner_->UpdateMissing()); }

  StepStatus Report(StepStatus status = StepStatus::kOk) {
    belief_ = inner_->belief();
    belief_.set.mutable_shape() *= kUnsoundShrink;
    return status;
  }

  std::unique_ptr<Estimator> inner_;
};

}  // namespace

void RegisterUnsoundEstimators(Registry& registry) {
  EstimatorInfo strip;
  strip.name = "unsound-strip";
  strip.description = "TEST ONLY: set-membership update scaled by (1 - lambda), the CORA bug";
  strip.guarantee = Guarantee::kGuaranteed;
  strip.factory = [](const SystemModel& model, const ParamValues&) -> std::unique_ptr<Estimator> {
    return std::make_unique<UnsoundStripFilter>(model.linear, Bug::kStripScale);
  };
  registry.Add(std::move(strip));

  EstimatorInfo box;
  box.name = "unsound-box-as-ellipsoid";
  box.description = "TEST ONLY: box process noise entered as its inscribed ellipsoid";
  box.guarantee = Guarantee::kGuaranteed;
  box.factory = [](const SystemModel& model, const ParamValues&) -> std::unique_ptr<Estimator> {
    return std::make_unique<UnsoundStripFilter>(model.linear, Bug::kBoxAsEllipsoid);
  };
  registry.Add(std::move(box));

  EstimatorInfo shrunk;
  shrunk.name = "unsound-shrunk";
  shrunk.description = "TEST ONLY: sm-ellipsoid with its shape shrunk by 5 %";
  shrunk.guarantee = Guarantee::kGuaranteed;
  shrunk.factory = [](const SystemModel& model, const ParamValues&) -> std::unique_ptr<Estimator> {
    return std::make_unique<ShrunkFilter>(model);
  };
  registry.Add(std::move(shrunk));
}

}  // namespace bb
