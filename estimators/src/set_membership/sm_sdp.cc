// sm-sdp: the optimal joint prediction-and-update ellipsoid (derivations.md §4), minimum trace,
// solved per step by SDPA (joint_ellipsoid_sdp.h) and verified; the sm-ellipsoid result of the
// same step is the fallback (docs/estimators/sm-sdp.md).
#include "bb/estimators/set_membership/sm_sdp.h"

#include <fmt/format.h>

#include <limits>
#include <memory>
#include <string>

#include "bb/core/error.h"
#include "bb/core/psd_factor.h"
#include "bb/estimators/set_membership/sm_ellipsoid.h"
#include "joint_ellipsoid_sdp.h"

namespace bb {
namespace {

// The noise factor of a bound: diag(q) for a box (each column a segment), Q^1/2 for an ellipsoid.
Mat NoiseFactor(const NoiseBound& bound) {
  if (bound.is_box()) return bound.half_widths().asDiagonal();
  return PsdCoveringFactor(bound.ellipsoid_shape());
}

// The sm-ellipsoid estimator (minimum trace) that computes the prediction and the fallback. It is
// reused as registered rather than re-implemented, so the fallback is exactly its result.
std::unique_ptr<Estimator> MakeSmEllipsoid(const SystemModel& model) {
  Registry registry;
  RegisterSmEllipsoid(registry);
  return registry.Create("sm-ellipsoid", model, {{"criterion", "trace"}});
}

// Belief: guaranteed (level 1), like sm-ellipsoid's: every set published is either a verified SDP
// answer (joint_ellipsoid_sdp.h: the LMI re-checked in double precision with the solver's
// multipliers, and the shape inflated to cover what that check leaves open) or the sm-ellipsoid
// set of the same step.
// Flow of a step (t: Update(y_t), then Predict(u_t)):
//  - Predict(u): keeps the prior set and u, and publishes sm-ellipsoid's prediction (so the belief
//    is always a valid set for x_{t+1}).
//  - Update(y): sm-ellipsoid's update of that prediction first (the fallback, and the emptiness
//    test); then the joint SDP from the kept prior (the update-only SDP when no Predict came
//    before, e.g. at t = 0).
//  - UpdateMissing(): keeps the prediction.
// Statuses of Update: kOk (verified SDP set); kInconsistent when sm-ellipsoid finds the
// intersection empty (its predicted ellipsoid contains the exact prediction, so "empty" is
// certain), with the predicted set kept; kSolverFailed when SDPA does not converge or its answer
// does not verify: the sm-ellipsoid set is published instead; kDegenerate when the set lost every
// direction or the numbers are not finite.
class SmSdp final : public Estimator {
 public:
  SmSdp(const SystemModel& model, const JointSdpOptions& options)
      : Estimator(model.state_dim(), model.input_dim(), model.obs_dim()),
        options_(options),
        a_(model.linear.A),
        b_(model.linear.B),
        c_(model.linear.C),
        process_factor_(NoiseFactor(model.process_noise())),
        obs_factor_(NoiseFactor(model.observation_noise())),
        process_box_(model.process_noise().is_box()),
        obs_box_(model.observation_noise().is_box()),
        inner_(MakeSmEllipsoid(model)),
        prior_(model.initial_set()),
        u_(Vec::Zero(model.input_dim())) {
    belief_.guarantee = Guarantee::kGuaranteed;
    belief_.level = 1.0;
    belief_.set = model.initial_set();
  }

  // SDPA builds and factorises its own matrices on the heap for every problem, and the SDP's size
  // depends on the data (zero columns and the rank of the measurement are dropped), so the step
  // cannot run from preallocated workspaces.
  bool allocation_free() const override { return false; }

 private:
  void DoReset(const Ellipsoid& initial_set) override {
    belief_.set = initial_set;
    prior_ = initial_set;
    predicted_ = false;
  }

  StepStatus DoPredict(const VecRef& u) override {
    prior_ = belief_.set;
    u_ = u;
    predicted_ = true;
    inner_->Reset(prior_);
    const StepStatus status = inner_->Predict(u);
    belief_.set = inner_->belief().set;
    return status;
  }

  StepStatus DoUpdate(const VecRef& y) override {
    const bool joint = predicted_;
    predicted_ = false;
    // The inner filter holds this step's prediction after DoPredict; without one it starts here.
    if (!joint) inner_->Reset(belief_.set);
    const StepStatus fallback_status = inner_->Update(y);
    if (fallback_status == StepStatus::kInconsistent) return StepStatus::kInconsistent;

    JointStepData data;
    if (joint) {
      data.predicted_center = a_ * prior_.center();
      if (b_.cols() > 0) data.predicted_center += b_ * u_;
      data.state_factor = a_ * PsdCoveringFactor(prior_.shape());
      data.process_factor = process_factor_;
    } else {
      data.predicted_center = belief_.set.center();
      data.state_factor = PsdCoveringFactor(belief_.set.shape());
      data.process_factor = Mat::Zero(state_dim(), 0);
    }
    data.process_box = process_box_;
    data.obs_matrix = c_;
    data.y = y;
    data.obs_factor = obs_factor_;
    data.obs_box = obs_box_;
    const JointStepResult result = SolveJointStep(data, options_);
    if (!result.verified) {
      belief_.set = inner_->belief().set;
      return Worst(StepStatus::kSolverFailed, fallback_status);
    }
    // The null-space form promises a set never looser than sm-ellipsoid's from the same prior.
    // The SDP optimum satisfies that (sm-ellipsoid's set is a feasible point), but the published
    // set is an interior-point answer plus the verification's inflation, and in 1-D sm-ellipsoid's
    // exact interval is outside the SDP's certificate family. Both sets are sound, so the step
    // publishes the smaller one. The gain form is the paper's method and is published as it is.
    if (options_.form == JointSdpForm::kNullSpace &&
        inner_->belief().set.Trace() < result.set.Trace()) {
      belief_.set = inner_->belief().set;
      return fallback_status;
    }
    belief_.set = result.set;
    return Health();
  }

  StepStatus DoUpdateMissing() override {
    predicted_ = false;
    return StepStatus::kOk;
  }

  StepStatus Health() const {
    const Ellipsoid& set = belief_.set;
    if (!set.center().allFinite() || !set.shape().allFinite()) return StepStatus::kDegenerate;
    if (!(set.shape().trace() > 0)) return StepStatus::kDegenerate;
    return StepStatus::kOk;
  }

  JointSdpOptions options_;
  Mat a_;
  Mat b_;
  Mat c_;
  Mat process_factor_;
  Mat obs_factor_;
  bool process_box_;
  bool obs_box_;
  std::unique_ptr<Estimator> inner_;
  Ellipsoid prior_;  // the set before the pending prediction
  Vec u_;            // the input of the pending prediction
  bool predicted_ = false;
};

}  // namespace

void RegisterSmSdp(Registry& registry) {
  EstimatorInfo info;
  info.name = "sm-sdp";
  info.description =
      "optimal joint prediction-and-update ellipsoid (min trace, SDP by SDPA, verified; "
      "falls back to sm-ellipsoid)";
  info.guarantee = Guarantee::kGuaranteed;
  info.accepts_nonlinear = false;
  info.params = {
      ParamSpec::Choice("form", "nullspace", {"nullspace", "gain"},
                        "nullspace: tightest (measurement as a constraint); gain: the paper's "
                        "gain form (looser)"),
      // The lower ends are what SDPA in double precision reaches: on constant-velocity, 10
      // iterations, a tolerance of 5e-8 or an inflation of 1e-12 already make most steps fall
      // back (solver-failed); the declared ends keep a margin (tests/suites/param_ranges_test.cc),
      // for the inflation above the typical verification additions (up to 3e-9, sm-sdp.md).
      ParamSpec::Int("max_iterations", 100, 50, 10000, "SDPA iteration limit per step"),
      ParamSpec::Double("tolerance", 1e-7, 1e-7, 1e-3,
                        "SDPA relative duality gap and feasibility tolerance"),
      ParamSpec::Double("max_inflation", 1e-6, 1e-8, 1,
                        "largest trace the verification may add, relative to the prediction's "
                        "trace scale, before the step falls back to sm-ellipsoid"),
  };
  info.factory = [](const SystemModel& model,
                    const ParamValues& params) -> std::unique_ptr<Estimator> {
    JointSdpOptions options;
    const std::string& form = params.GetString("form");
    if (form == "nullspace") {
      options.form = JointSdpForm::kNullSpace;
    } else if (form == "gain") {
      options.form = JointSdpForm::kGain;
    } else {
      throw InputError("estimator sm-sdp: form",
                       fmt::format("'{}' is not one of: nullspace, gain", form));
    }
    options.solver.max_iterations = static_cast<int>(params.GetInt("max_iterations"));
    options.solver.tolerance = params.GetDouble("tolerance");
    options.max_inflation = params.GetDouble("max_inflation");
    return std::make_unique<SmSdp>(model, options);
  };
  registry.Add(std::move(info));
}

}  // namespace bb
