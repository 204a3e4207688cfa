// The conformance suite (conformance/include/bb/conformance/estimator_conformance.h) over every
// built-in estimator: a new registration in RegisterBuiltinEstimators() is checked here without
// any edit.
#include "bb/conformance/estimator_conformance.h"
#include "bb/estimators/registry.h"

namespace bb {
namespace {

// sm-sdp solves one SDP per step (milliseconds, not microseconds): fewer, shorter trials keep this
// executable near a minute in Release; every property is still checked on every scenario.
conformance::ConformanceOptions BuiltinOptions() {
  conformance::ConformanceOptions options;
  options.per_estimator["sm-sdp"] = {.trials = 4, .steps = 30};
  return options;
}

BB_INSTANTIATE_ESTIMATOR_CONFORMANCE_WITH_OPTIONS(Builtin, BuiltinRegistry(), BuiltinOptions());

}  // namespace
}  // namespace bb
