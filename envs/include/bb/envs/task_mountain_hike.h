// Mountain Hike's height map (Igl et al. 2018, DVRL; Ma et al. 2020, DPFRL), exposed for the tests
// and for tools that plot or check the task. The task itself is built by MakeTask("mountain-hike").
#pragma once

#include "bb/core/linalg.h"

namespace bb {

// Half-width of the map [-10, 10]^2, in map units (the task's state is in map units; R takes the
// normalised position p / 10).
inline constexpr double kMountainHikeHalfWidth = 10;

// R(x, y) = 4 (1 - (1 - Z)^4) - 4.5 + (x + y) / 4 on the normalised map, with
// Z = max(0, max_k w_k / 3 N_k(x, y)) and N_k the axis-aligned bivariate normal density with
// means (0.5, 0.5), (0, 0.2), (-0.375, -0.5), standard deviations (0.75, 0.1), (0.1, 0.75),
// (0.75, 0.1) and weights 1, 0.8, 0.55 (DPFRL's death_valley.py with hill height 4, shaping
// power 4).
double MountainHikeHeight(double x, double y);

// The highest point of R on the normalised map [-1, 1]^2 (on the ridge of the first component, near
// (0.81, 0.51)): a grid search refined by a compass search to 1e-12. Deterministic.
Vec MountainHikeSummit();

}  // namespace bb
