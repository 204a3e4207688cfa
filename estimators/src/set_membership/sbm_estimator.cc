#include "sbm_estimator.h"

#include <stdexcept>
#include <utility>

namespace bb::sbm_internal {

SbmEstimator::SbmEstimator(const SystemModel& model, SbmOptions options)
    : Estimator(model.state_dim(), model.input_dim(), model.obs_dim()),
      options_(std::move(options)),
      predictor_(model, SetCriterion::kMinTrace, MinkowskiSumBuilder::kDefaultMaxIterations),
      linearizer_(model),
      update_(model.state_dim(), model.obs_dim()),
      consistency_(model.state_dim(), model.obs_dim()),
      obs_noise_(model.observation_noise()),
      obs_box_(model.observation_noise().is_box()),
      obs_widths_(model.observation_noise().half_widths()),
      obs_shape_(model.observation_noise().ellipsoid_shape()),
      r_(model.observation_noise().MinTraceShape()),
      r_builder_(model.obs_dim(), 1, model.obs_dim()) {
  belief_.guarantee = Guarantee::kGuaranteed;
  belief_.level = 1.0;
  belief_.set = model.initial_set();
}

void SbmEstimator::SetFixedGain(const Mat& gain) {
  if (!options_.fixed_gain || gain.rows() != options_.gain.rows() ||
      gain.cols() != options_.gain.cols()) {
    throw std::invalid_argument(
        "SbmEstimator::SetFixedGain: not a fixed-gain estimator of this size");
  }
  options_.gain = gain;
}

void SbmEstimator::DoReset(const Ellipsoid& initial_set) {
  belief_.set = initial_set;
  belief_.guarantee = Guarantee::kGuaranteed;
  belief_.level = 1.0;
}

StepStatus SbmEstimator::DoPredict(const VecRef& u) {
  const StepStatus status = predictor_.Predict(belief_.set, u);
  return Worst(status, Health());
}

StepStatus SbmEstimator::DoUpdate(const VecRef& y) {
  if (!linearizer_.Linearize(belief_.set, y)) return StepStatus::kDegenerate;
  if (!linearizer_.is_linear()) {
    // v + r with |r_i| <= remainder_i: the min-trace bound of the Minkowski sum (derivations.md
    // §1). For a box bound the two collinear segments along axis i are one segment of half-width
    // q_i
    // + r_i (exact); for a box with no remainder this is NoiseBound::MinTraceShape.
    const Vec& remainder = linearizer_.remainder();
    r_builder_.Clear();
    if (!obs_box_) r_builder_.AddShape(obs_shape_);
    for (int i = 0; i < obs_dim(); ++i) {
      const double width = (obs_box_ ? obs_widths_(i) : 0.0) + remainder(i);
      if (width > 0) r_builder_.AddAxisSegment(i, width);
    }
    r_builder_.Finish(SetCriterion::kMinTrace, r_);
  }
  Ellipsoid& set = belief_.set;
  // The gain update does not intersect with the prior set, so it cannot see contradicting data
  // itself: test it first, and keep the predicted set (sound whenever the model holds) when the
  // predicted set and the bound prove the observation impossible.
  if (consistency_.ProvesInconsistent(set, linearizer_.jacobian(), linearizer_.linear_observation(),
                                      obs_noise_, linearizer_.remainder(), r_)) {
    return StepStatus::kInconsistent;
  }
  const bool ok = update_.Apply(set.mutable_center(), set.mutable_shape(), linearizer_.jacobian(),
                                linearizer_.linear_observation(), r_,
                                options_.fixed_gain ? &options_.gain : nullptr, options_.eta);
  if (!ok) return StepStatus::kDegenerate;
  return Health();
}

StepStatus SbmEstimator::Health() const {
  const Ellipsoid& set = belief_.set;
  if (!set.center().allFinite() || !set.shape().allFinite()) return StepStatus::kDegenerate;
  if (!(set.shape().trace() > 0)) return StepStatus::kDegenerate;
  return StepStatus::kOk;
}

}  // namespace bb::sbm_internal
