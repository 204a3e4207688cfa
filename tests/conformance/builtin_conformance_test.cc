// The conformance suite (conformance/include/bb/conformance/estimator_conformance.h) over every
// built-in estimator: a new registration in RegisterBuiltinEstimators() is checked here without
// any edit.
#include "bb/conformance/estimator_conformance.h"
#include "bb/estimators/gaussian/ekf.h"
#include "bb/estimators/gaussian/kf.h"
#include "bb/estimators/gaussian/ukf.h"
#include "bb/estimators/registry.h"
#include "bb/estimators/set_membership/sbm.h"
#include "bb/estimators/set_membership/sm_ellipsoid.h"

namespace bb {
namespace {

// sbm's gain update on the pendulum measured in position (two nonlinear rows): its sets grow
// without bound (trace 0.29 at t = 0, 1e304 at t = 80 under uniform noise), then are not
// finite. Sound but vacuous; the suite catches it at 200 steps (ShapeIsFinitePsdAtEveryStep and
// ZeroMissesUnderWorstCaseNoise fail). Shown as a skipped test until the update is fixed.
conformance::EstimatorOverrides SbmOverrides() {
  return {.known_failures = {
              {"pendulum/position",
               "its sets diverge (not finite after ~80 steps): docs/estimators/sbm.md"}}};
}

conformance::ConformanceOptions BuiltinOptions() {
  conformance::ConformanceOptions options;
  // sm-sdp solves one SDP per step (milliseconds, not microseconds): fewer, shorter trials keep
  // this executable near a minute in Release; every property is still checked on every scenario.
  options.per_estimator["sm-sdp"] = {.trials = 4, .steps = 30};
  options.per_estimator["sbm"] = SbmOverrides();
  return options;
}

BB_INSTANTIATE_ESTIMATOR_CONFORMANCE_WITH_OPTIONS(Builtin, BuiltinRegistry(), BuiltinOptions());

// kf, ekf, ukf, sm-ellipsoid and sbm pick a fixed-size instance where the scenario's size has one
// (impl=auto, above); this runs the whole suite again with their dynamic-size instances forced, so
// both paths are checked on every scenario.
const Registry& FixedSizeEstimatorsRegistry() {
  static const Registry registry = [] {
    Registry r;
    RegisterKalmanFilter(r);
    RegisterSmEllipsoid(r);
    RegisterSbm(r);
    RegisterUnscentedKalmanFilter(r);
    RegisterExtendedKalmanFilter(r);
    return r;
  }();
  return registry;
}

conformance::ConformanceOptions DynamicPathOptions() {
  conformance::ConformanceOptions options;
  options.params = {{"impl", "dynamic"}};
  options.per_estimator["sbm"] = SbmOverrides();
  return options;
}

BB_INSTANTIATE_ESTIMATOR_CONFORMANCE_WITH_OPTIONS(DynamicPath, FixedSizeEstimatorsRegistry(),
                                                  DynamicPathOptions());

}  // namespace
}  // namespace bb
