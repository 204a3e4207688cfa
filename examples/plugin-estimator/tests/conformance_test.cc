// The installed conformance suite over the plugin's estimator: the API contract, determinism, a
// finite PSD shape, no allocation per step, and zero misses under worst-case noise on every linear
// scenario of the catalog.
#include "bb/conformance/estimator_conformance.h"
#include "interval_box/interval_box.h"

namespace {

// A function-local static: the registry must outlive the tests.
const bb::Registry& PluginRegistry() {
  static const bb::Registry registry = [] {
    bb::Registry r;
    interval_box::RegisterIntervalBox(r);
    return r;
  }();
  return registry;
}

// Fewer, shorter trials than the defaults (500 x 200): a step is a few dozen flops, and the
// example's test runs inside beliefbench's own ctest.
bb::conformance::ConformanceOptions Options() {
  bb::conformance::ConformanceOptions options;
  options.per_estimator["interval-box"] = {.trials = 100, .steps = 100};
  return options;
}

}  // namespace

BB_INSTANTIATE_ESTIMATOR_CONFORMANCE_WITH_OPTIONS(IntervalBox, PluginRegistry(), Options());
