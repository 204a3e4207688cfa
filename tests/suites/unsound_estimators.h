// Deliberately unsound set-membership filters, registered only in test registries: the falsifier
// and the Monte Carlo runner must catch them (docs/falsification.md).
#pragma once

#include "bb/estimators/registry.h"

namespace bb {

// Both declare Guarantee::kGuaranteed, which they do not deserve:
//  - "unsound-strip": the ellipsoidal set-membership filter with the strip (and ellipsoidal)
//    update of SEED-NOTES item 2 at its minimum-trace lambda, but with the shape scaled by
//    (1 - lambda) where 1 / (1 - lambda) is right: the CORA intersectStrip bug (Liu 2016 branch)
//    described in SEED-NOTES item 2. The prediction is the sound minimum-trace sum of item 1.
//  - "unsound-shrunk": sm-ellipsoid whose reported shape is multiplied by 0.95 at every step
//    (kUnsoundShrink; the filter itself runs on the sound sets).
inline constexpr double kUnsoundShrink = 0.95;
void RegisterUnsoundEstimators(Registry& registry);

}  // namespace bb
