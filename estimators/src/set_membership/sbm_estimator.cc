#include "sbm_estimator.h"

#include <stdexcept>

namespace bb::sbm_internal {

template <int N>
SbmEstimatorT<N>::SbmEstimatorT(const SystemModel& model, const SbmOptions& options)
    : Estimator(model.state_dim(), model.input_dim(), model.obs_dim()),
      fixed_gain_(options.fixed_gain),
      gain_(options.fixed_gain ? MatNP(options.gain) : MatNP(model.state_dim(), 0)),
      eta_(options.eta),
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

template <int N>
void SbmEstimatorT<N>::SetFixedGain(const Mat& gain) {
  if (!fixed_gain_ || gain.rows() != gain_.rows() || gain.cols() != gain_.cols()) {
    throw std::invalid_argument(
        "SbmEstimator::SetFixedGain: not a fixed-gain estimator of this size");
  }
  gain_ = gain;
}

template <int N>
void SbmEstimatorT<N>::DoReset(const Ellipsoid& initial_set) {
  belief_.set = initial_set;
  belief_.guarantee = Guarantee::kGuaranteed;
  belief_.level = 1.0;
}

template <int N>
StepStatus SbmEstimatorT<N>::DoPredict(const VecRef& u) {
  const StepStatus status = predictor_.Predict(Center(), Shape(), u);
  return Worst(status, Health());
}

template <int N>
StepStatus SbmEstimatorT<N>::DoUpdate(const VecRef& y) {
  if (!linearizer_.Linearize(belief_.set, y)) return StepStatus::kDegenerate;
  if (!linearizer_.is_linear()) {
    // v + r with |r_i| <= remainder_i: the min-trace bound of the Minkowski sum (derivations.md
    // §1). For a box bound the two collinear segments along axis i are one segment of half-width
    // q_i + r_i (exact); for a box with no remainder this is NoiseBound::MinTraceShape.
    const Vec& remainder = linearizer_.remainder();
    r_builder_.Clear();
    if (!obs_box_) r_builder_.AddShape(obs_shape_);
    for (int i = 0; i < obs_dim(); ++i) {
      const double width = (obs_box_ ? obs_widths_(i) : 0.0) + remainder(i);
      if (width > 0) r_builder_.AddAxisSegment(i, width);
    }
    r_builder_.Finish(SetCriterion::kMinTrace, r_);
  }
  // The gain update does not intersect with the prior set, so it cannot see contradicting data
  // itself: test it first, and keep the predicted set (sound whenever the model holds) when the
  // predicted set and the bound prove the observation impossible.
  if (consistency_.ProvesInconsistent(Center(), Shape(), linearizer_.jacobian(),
                                      linearizer_.linear_observation(), obs_noise_,
                                      linearizer_.remainder(), r_)) {
    return StepStatus::kInconsistent;
  }
  const bool ok =
      update_.Apply(Center(), Shape(), linearizer_.jacobian(), linearizer_.linear_observation(), r_,
                    fixed_gain_ ? &gain_ : nullptr, eta_);
  if (!ok) return StepStatus::kDegenerate;
  return Health();
}

template <int N>
StepStatus SbmEstimatorT<N>::Health() const {
  const Ellipsoid& set = belief_.set;
  const Eigen::Map<const VecN> c(set.center().data(), set.center().size());
  const Eigen::Map<const MatN> p(set.shape().data(), set.shape().rows(), set.shape().cols());
  if (!c.allFinite() || !p.allFinite()) return StepStatus::kDegenerate;
  if (!(p.trace() > 0)) return StepStatus::kDegenerate;
  return StepStatus::kOk;
}

template class SbmEstimatorT<Eigen::Dynamic>;
template class SbmEstimatorT<2>;
template class SbmEstimatorT<3>;
template class SbmEstimatorT<4>;
template class SbmEstimatorT<6>;

}  // namespace bb::sbm_internal
