// kf: the Kalman filter with noise covariances moment-matched to the UBB bounds; its belief set is
// the chi-square ellipsoid at `confidence` (see docs/estimators/kf.md).
#pragma once

#include "bb/estimators/registry.h"

namespace bb {

// Adds "kf" with its parameters to the registry.
void RegisterKalmanFilter(Registry& registry);

}  // namespace bb
