// interval-box: a guaranteed estimator that keeps an axis-aligned box around the state, by
// interval arithmetic. Predict: x+ = A x + B u + w with x in the box and w in the bound's box
// hull, so the centre moves to A c + B u and the half-widths to |A| r + q. Update: each row of
// y = C x + v says that C_j x lies in [y_j - s_j, y_j + s_j] (s the box hull of the observation
// bound); for every coordinate i with C_ji != 0 that interval, minus the interval of the other
// coordinates, bounds x_i, and the box is cut to it. Every step only intersects true statements
// about x, so the box contains the state whenever the noise respects its bounds.
//
// The belief is the smallest ellipsoid of the form E(c, n diag(r^2)) around the box (a point x of
// the box has sum_i (x_i - c_i)^2 / (n r_i^2) <= 1). Linear models only.
#pragma once

#include "bb/estimators/registry.h"

namespace interval_box {

// Adds "interval-box" to the registry.
void RegisterIntervalBox(bb::Registry& registry);

}  // namespace interval_box
