// kf: the Kalman filter with noise covariances moment-matched to the UBB bounds; its belief set is
// the chi-square ellipsoid at `confidence` (see docs/estimators/kf.md).
#pragma once

#include <vector>

#include "bb/estimators/registry.h"

namespace bb {

// Adds "kf" with its parameters to the registry.
void RegisterKalmanFilter(Registry& registry);

// A model size: n states, p outputs, m inputs.
struct KalmanSize {
  int n = 0;
  int p = 0;
  int m = 0;
  friend bool operator==(const KalmanSize&, const KalmanSize&) = default;
};

// The sizes for which kf has a fixed-size instance (compile-time dimensions), which `impl=auto`
// (the default) picks at construction; every other size runs the dynamic-size instance of the
// same code. For the tests that compare the two paths.
std::vector<KalmanSize> KalmanFixedSizes();

}  // namespace bb
