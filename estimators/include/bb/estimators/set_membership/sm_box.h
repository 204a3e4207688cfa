// sm-box on dense linear models: the guaranteed interval estimator of the sparse track
// (docs/estimators/sm-box.md) behind the dense Estimator interface, so suites can run it on any
// linear catalog or file model. The interval arithmetic is core's (bb/core/interval_box.h); the
// dense matrices are stored as compressed rows once, at construction.
#pragma once

#include "bb/estimators/registry.h"

namespace bb {

// Adds "sm-box" to the registry.
void RegisterSmBox(Registry& registry);

}  // namespace bb
