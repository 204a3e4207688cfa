// sm-sdp: the optimal joint prediction-and-update ellipsoid of derivations.md §4 (the SBRL paper's
// Theorem 3.1, corrected), minimum trace, solved per step with SDPA and verified; falls back to
// the sm-ellipsoid result when the solver fails (see docs/estimators/sm-sdp.md).
#pragma once

#include "bb/estimators/registry.h"

namespace bb {

// Adds "sm-sdp" with its parameters to the registry (linear models only).
void RegisterSmSdp(Registry& registry);

}  // namespace bb
