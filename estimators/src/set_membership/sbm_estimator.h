// The sbm estimator (docs/estimators/sbm.md): the set-membership prediction shared with
// sm-ellipsoid, then the gain-and-eta update of SbmUpdate. Internal: the registry (sbm.cc) and the
// gain learning (sbm_fit.cc) build it directly.
#pragma once

#include "bb/core/minkowski.h"
#include "bb/core/system_model.h"
#include "bb/estimators/estimator.h"
#include "bb/estimators/set_membership/observation_linearizer.h"
#include "bb/estimators/set_membership/sbm.h"
#include "bb/estimators/set_membership/set_predictor.h"
#include "observation_consistency.h"

namespace bb::sbm_internal {

struct SbmOptions {
  bool fixed_gain = false;  // false: the minimum-trace gain per step
  Mat gain;                 // K (n x p) when fixed_gain
  double eta = kSbmOptimalEta;
};

// Belief: guaranteed (level 1) for any gain and eta: it contains x_t whenever x_0 is in the
// initial set and the noise respects its bounds (derivations.md §3; nonlinear h through the
// linearisation remainder, §5).
// Statuses: kInconsistent when the predicted set, the observation bound and the linearisation
// remainder prove the observation impossible (ObservationConsistency: a direction separates y from
// H E (+) V (+) box(rho)); the predicted set is then kept for that step. kDegenerate when the set
// lost every direction (tr P = 0) or a step is not finite: an update that overflows (a huge gain,
// an eta near 0 or 1) or whose linearisation remainder is not finite keeps the predicted set
// (sound); a prediction that overflows leaves a non-finite set, which contains nothing and so never
// passes for a bound. Allocation-free per step.
// N is the state dimension at compile time (a linear f of a size the registry's FixedFactory
// knows) or Eigen::Dynamic; both run the same code, the fixed size on views of the belief's own
// storage (the prediction by SetPredictorT<N>, the update by ObservationConsistencyT<N> and
// SbmUpdateT<N>).
template <int N>
class SbmEstimatorT final : public Estimator {
 public:
  using VecN = Eigen::Matrix<double, N, 1>;
  using MatN = Eigen::Matrix<double, N, N>;
  using MatNP = typename SbmUpdateT<N>::MatNP;

  // options.gain must be n x p when fixed (the factory checks user input).
  SbmEstimatorT(const SystemModel& model, const SbmOptions& options);

  // The gain and eta of the last successful update (for the gain learning and tests).
  const MatNP& last_gain() const { return update_.gain(); }
  double last_eta() const { return update_.eta(); }
  // Replaces the fixed gain (n x p; the estimator must have been built with a fixed gain). For the
  // gain learning, which evaluates many gains with one estimator. Does not allocate.
  void SetFixedGain(const Mat& gain);

 private:
  void DoReset(const Ellipsoid& initial_set) override;
  StepStatus DoPredict(const VecRef& u) override;
  StepStatus DoUpdate(const VecRef& y) override;
  StepStatus Health() const;

  // The belief's centre and shape with the compile-time size (no copy).
  Eigen::Map<VecN> Center() {
    Vec& c = belief_.set.mutable_center();
    return {c.data(), c.size()};
  }
  Eigen::Map<MatN> Shape() {
    Mat& p = belief_.set.mutable_shape();
    return {p.data(), p.rows(), p.cols()};
  }

  bool fixed_gain_;  // false: the minimum-trace gain per step
  MatNP gain_;       // K (n x p) when fixed_gain_
  double eta_;
  SetPredictorT<N> predictor_;
  ObservationLinearizer linearizer_;
  SbmUpdateT<N> update_;
  ObservationConsistencyT<N> consistency_;
  NoiseBound obs_noise_;
  bool obs_box_;
  Vec obs_widths_;
  Mat obs_shape_;
  Mat r_;  // E(0, R) contains v (+ the remainder box for a nonlinear h, rebuilt per step)
  MinkowskiSumBuilder r_builder_;
};

extern template class SbmEstimatorT<Eigen::Dynamic>;
extern template class SbmEstimatorT<2>;
extern template class SbmEstimatorT<3>;
extern template class SbmEstimatorT<4>;
extern template class SbmEstimatorT<6>;

// The dynamic-size instance: every model (the gain learning uses it).
using SbmEstimator = SbmEstimatorT<Eigen::Dynamic>;

}  // namespace bb::sbm_internal
