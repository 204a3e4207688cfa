// Deliberately unsound set-membership filters, registered only in test registries: the falsifier
// and the Monte Carlo runner must catch them (docs/falsification.md).
#pragma once

#include "bb/estimators/registry.h"

namespace bb {

// All three declare Guarantee::kGuaranteed, which they do not deserve (each is built from core's
// sound parts plus one bug):
//  - "unsound-strip": the set-membership filter (the minimum-trace prediction of derivations.md §1,
//    the strip or ellipsoidal update of §2 at core's lambda) with the updated shape scaled by
//    (1 - lambda) where 1 / (1 - lambda) is right, i.e. times (1 - lambda)^2: the CORA
//    intersectStrip bug (Liu 2016 branch) of §2. An exact rank-one update (lambda = 0, always
//    in 1-D) is left alone, so it is unsound only for n >= 2.
//  - "unsound-box-as-ellipsoid": the same filter, sound update, but a box process bound
//    |w_i| <= q_i entered as its inscribed ellipsoid E(0, diag(q_i^2)) (§1: never replace the
//    box). The same set in 1-D, so unsound only for n >= 2.
//  - "unsound-shrunk": sm-ellipsoid whose reported shape is multiplied by kUnsoundShrink at every
//    step (the filter itself runs on the sound sets); "unsound-shrunk-1pct" and
//    "unsound-shrunk-0.2pct" the same with 0.99 and 0.998.
// and, built from a built-in estimator on an altered model or with an altered belief (unsound
// wherever the alteration changes something; where it does not, they are sound controls):
//  - "unsound-no-process-noise-axis0": sm-ellipsoid with the process noise of the first state
//    dropped (a box width 0; an ellipsoid's first row and column zeroed);
//  - "unsound-half-observation-bound": sm-ellipsoid with the observation bound halved;
//  - "unsound-no-dynamics-remainder", "unsound-no-observation-remainder": sm-ellipsoid with the
//    Hessian bound of f (of h) set to 0, i.e. the Lagrange remainder dropped (nonlinear maps only);
//  - "unsound-ignores-input": sm-ellipsoid predicting with u = 0;
//  - "unsound-kf-as-guaranteed": kf (ekf on a nonlinear model) with its 99 % ellipsoid declared
//    guaranteed;
//  - "unsound-box-as-vertex-ellipsoids": every box bound replaced by the ellipsoid through its
//    vertices, E(0, d diag(q_i^2)), shrunk by kUnsoundVertexEllipsoidShrink (ellipsoidal bounds
//    are kept).
// All accept nonlinear models except the first two.
inline constexpr double kUnsoundShrink = 0.95;
inline constexpr double kUnsoundVertexEllipsoidShrink = 0.98;
void RegisterUnsoundEstimators(Registry& registry);

}  // namespace bb
