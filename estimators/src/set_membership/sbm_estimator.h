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
class SbmEstimator final : public Estimator {
 public:
  // options.gain must be n x p when fixed (the factory checks user input).
  SbmEstimator(const SystemModel& model, SbmOptions options);

  // The gain and eta of the last successful update (for the gain learning and tests).
  const Mat& last_gain() const { return update_.gain(); }
  double last_eta() const { return update_.eta(); }
  // Replaces the fixed gain (n x p; the estimator must have been built with a fixed gain). For the
  // gain learning, which evaluates many gains with one estimator. Does not allocate.
  void SetFixedGain(const Mat& gain);

 private:
  void DoReset(const Ellipsoid& initial_set) override;
  StepStatus DoPredict(const VecRef& u) override;
  StepStatus DoUpdate(const VecRef& y) override;
  StepStatus Health() const;

  SbmOptions options_;
  SetPredictor predictor_;
  ObservationLinearizer linearizer_;
  SbmUpdate update_;
  ObservationConsistency consistency_;
  NoiseBound obs_noise_;
  bool obs_box_;
  Vec obs_widths_;
  Mat obs_shape_;
  Mat r_;  // E(0, R) contains v (+ the remainder box for a nonlinear h, rebuilt per step)
  MinkowskiSumBuilder r_builder_;
};

}  // namespace bb::sbm_internal
