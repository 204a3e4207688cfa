#include "unsound_estimators.h"

#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <utility>

#include "bb/core/intersection.h"
#include "bb/core/minkowski.h"

namespace bb {
namespace {

// The set-membership filter of derivations.md §1 and §2 built from core's sound parts (the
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

// A built-in estimator on a (possibly altered) model, with the reported belief altered: the shape
// scaled by `shrink`, the guarantee relabelled, the input replaced by 0.
struct Alteration {
  double shrink = 1;
  bool relabel_guaranteed = false;
  bool ignore_input = false;
};

class AlteredFilter final : public Estimator {
 public:
  AlteredFilter(const SystemModel& model, const std::string& inner, const SystemModel& inner_model,
                Alteration alteration)
      : Estimator(model.state_dim(), model.input_dim(), model.obs_dim()),
        inner_(BuiltinRegistry().Create(inner, inner_model)),
        alteration_(alteration),
        zero_input_(Vec::Zero(model.input_dim())) {}

 private:
  void DoReset(const Ellipsoid& initial_set) override {
    inner_->Reset(initial_set);
    Report();
  }
  StepStatus DoPredict(const VecRef& u) override {
    return Report(inner_->Predict(alteration_.ignore_input ? VecRef(zero_input_) : u));
  }
  StepStatus DoUpdate(const VecRef& y) override { return Report(inner_->Update(y)); }
  StepStatus DoUpdateMissing() override { return Report(inner_->UpdateMissing()); }

  StepStatus Report(StepStatus status = StepStatus::kOk) {
    belief_ = inner_->belief();
    belief_.set.mutable_shape() *= alteration_.shrink;
    if (alteration_.relabel_guaranteed) {
      belief_.guarantee = Guarantee::kGuaranteed;
      belief_.level = 1;
    }
    return status;
  }

  std::unique_ptr<Estimator> inner_;
  Alteration alteration_;
  Vec zero_input_;
};

// g with a Hessian bound of 0: the linearisation remainder is dropped.
class NoRemainderMap final : public SmoothMap {
 public:
  explicit NoRemainderMap(std::shared_ptr<const SmoothMap> map)
      : SmoothMap(map->state_dim(), map->input_dim(), map->out_dim()), map_(std::move(map)) {}
  void Evaluate(const VecRef& x, const VecRef& u, Eigen::Ref<Vec> out) const override {
    map_->Evaluate(x, u, out);
  }
  void Jacobian(const VecRef& x, const VecRef& u, Eigen::Ref<Mat> jac) const override {
    map_->Jacobian(x, u, jac);
  }
  void HessianBound(const VecRef&, const VecRef&, const VecRef&,
                    Eigen::Ref<Mat> bound) const override {
    bound.setZero();
  }

 private:
  std::shared_ptr<const SmoothMap> map_;
};

NoiseBound Scaled(const NoiseBound& bound, double factor) {
  if (bound.is_box()) return NoiseBound::MakeBox(factor * bound.half_widths());
  return NoiseBound::MakeEllipsoid(factor * factor * bound.ellipsoid_shape());
}

NoiseBound WithoutAxis0(const NoiseBound& bound) {
  if (bound.is_box()) {
    Vec widths = bound.half_widths();
    widths(0) = 0;
    return NoiseBound::MakeBox(widths);
  }
  Mat shape = bound.ellipsoid_shape();
  shape.row(0).setZero();
  shape.col(0).setZero();
  return NoiseBound::MakeEllipsoid(shape);
}

// A box |w_i| <= q_i as the ellipsoid through its vertices, E(0, d diag(q_i^2)), shrunk by
// kUnsoundVertexEllipsoidShrink: the vertices are just outside. An ellipsoidal bound is kept.
NoiseBound VertexEllipsoid(const NoiseBound& bound) {
  if (!bound.is_box()) return bound;
  const Vec q2 = bound.half_widths().array().square();
  return NoiseBound::MakeEllipsoid(
      Mat((kUnsoundVertexEllipsoidShrink * bound.dim() * q2).asDiagonal()));
}

using ModelChange = std::function<SystemModel(SystemModel)>;

void AddAltered(Registry& registry, const std::string& name, const std::string& description,
                const std::string& inner, Alteration alteration, ModelChange change = {}) {
  EstimatorInfo info;
  info.name = name;
  info.description = "TEST ONLY: " + description;
  info.guarantee = Guarantee::kGuaranteed;
  info.accepts_nonlinear = true;
  info.factory = [inner, alteration, change](const SystemModel& model,
                                             const ParamValues&) -> std::unique_ptr<Estimator> {
    // The Kalman filter's extension takes the nonlinear models.
    const std::string used = inner == "kf" && !model.is_linear() ? "ekf" : inner;
    return std::make_unique<AlteredFilter>(model, used, change ? change(model) : model, alteration);
  };
  registry.Add(std::move(info));
}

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

  AddAltered(registry, "unsound-shrunk", "sm-ellipsoid with its shape shrunk by 5 %",
             "sm-ellipsoid", {.shrink = kUnsoundShrink});
  AddAltered(registry, "unsound-shrunk-1pct", "sm-ellipsoid with its shape shrunk by 1 %",
             "sm-ellipsoid", {.shrink = 0.99});
  AddAltered(registry, "unsound-shrunk-0.2pct", "sm-ellipsoid with its shape shrunk by 0.2 %",
             "sm-ellipsoid", {.shrink = 0.998});
  AddAltered(registry, "unsound-no-process-noise-axis0",
             "sm-ellipsoid without the process noise on the first state", "sm-ellipsoid", {},
             [](SystemModel m) {
               m.linear.process_noise = WithoutAxis0(m.linear.process_noise);
               return m;
             });
  AddAltered(registry, "unsound-half-observation-bound",
             "sm-ellipsoid with the observation bound halved", "sm-ellipsoid", {},
             [](SystemModel m) {
               m.linear.observation_noise = Scaled(m.linear.observation_noise, 0.5);
               return m;
             });
  AddAltered(registry, "unsound-no-dynamics-remainder",
             "sm-ellipsoid without the Lagrange remainder of f", "sm-ellipsoid", {},
             [](SystemModel m) {
               if (m.dynamics) m.dynamics = std::make_shared<NoRemainderMap>(m.dynamics);
               return m;
             });
  AddAltered(registry, "unsound-no-observation-remainder",
             "sm-ellipsoid without the Lagrange remainder of h", "sm-ellipsoid", {},
             [](SystemModel m) {
               if (m.observation) m.observation = std::make_shared<NoRemainderMap>(m.observation);
               return m;
             });
  AddAltered(registry, "unsound-ignores-input", "sm-ellipsoid predicting with u = 0",
             "sm-ellipsoid", {.ignore_input = true});
  AddAltered(registry, "unsound-kf-as-guaranteed",
             "the Kalman filter's (ekf's) ellipsoid declared guaranteed", "kf",
             {.relabel_guaranteed = true});
  AddAltered(registry, "unsound-box-as-vertex-ellipsoids",
             "box bounds as slightly shrunk ellipsoids through their vertices", "sm-ellipsoid", {},
             [](SystemModel m) {
               m.linear.process_noise = VertexEllipsoid(m.linear.process_noise);
               m.linear.observation_noise = VertexEllipsoid(m.linear.observation_noise);
               return m;
             });
}

}  // namespace bb
