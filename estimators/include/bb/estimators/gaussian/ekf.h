// ekf: the extended Kalman filter (Jacobians at the estimate) with noise covariances
// moment-matched to the UBB bounds; its belief set is the chi-square ellipsoid at `confidence`
// (see docs/estimators/ekf.md). On a linear model it is kf, to round-off.
#pragma once

#include "bb/estimators/registry.h"

namespace bb {

// Adds "ekf" with its parameters to the registry (accepts nonlinear models).
void RegisterExtendedKalmanFilter(Registry& registry);

}  // namespace bb
