// sm-ellipsoid: the ellipsoidal set-membership filter for linear and nonlinear UBB models (see
// docs/estimators/sm-ellipsoid.md for the math and the corrections to the SBRL paper).
#pragma once

#include "bb/estimators/registry.h"

namespace bb {

// Adds "sm-ellipsoid" with its parameters to the registry.
void RegisterSmEllipsoid(Registry& registry);

}  // namespace bb
