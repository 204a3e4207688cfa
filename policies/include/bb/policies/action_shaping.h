// Fitting a desired action into the task's action space without turning it: the scripted
// controllers and the shield scale a vector back along its own direction, so a goal-seeking robot
// moves straight at the goal instead of along the box's diagonal.
#pragma once

#include "bb/core/control.h"
#include "bb/core/linalg.h"

namespace bb {

// The largest s >= 0 with s d inside the action space (d != 0; +infinity for d = 0): min_i w_i /
// |d_i| for a box, radius / |d| for a norm ball.
double ReachAlong(const ActionSpace& actions, const VecRef& direction);

// a <- s a with s = min(1, ReachAlong(a)): a itself when it is inside, else the boundary point in
// its direction. Allocation-free.
void ScaleIntoActionSpace(const ActionSpace& actions, Eigen::Ref<Vec> a);

// a <- the component-wise clamp into a box, or the radial projection onto a norm ball (the action
// space's own Apply). Braking uses it: each axis decelerates at its full bound.
void ClampIntoActionSpace(const ActionSpace& actions, Eigen::Ref<Vec> a);

}  // namespace bb
