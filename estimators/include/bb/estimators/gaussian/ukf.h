// ukf: the unscented Kalman filter (Merwe scaled sigma points, additive noise) with noise
// covariances moment-matched to the UBB bounds; its belief set is the chi-square ellipsoid at
// `confidence` (see docs/estimators/ukf.md). On a linear model it is kf, to round-off.
#pragma once

#include "bb/estimators/registry.h"

namespace bb {

// Adds "ukf" with its parameters (confidence, alpha, beta, kappa) to the registry (accepts
// nonlinear models).
void RegisterUnscentedKalmanFilter(Registry& registry);

}  // namespace bb
