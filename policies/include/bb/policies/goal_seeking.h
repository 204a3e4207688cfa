// The scripted controller behind `greedy` and `oracle`: steer the planar position toward a target
// point, saturated to the action space.
//
//  - Kinematic layout (the action moves the position, Mountain Hike): the action is the step to
//    the target, scaled back along its direction into the action space.
//  - Double integrator (layout.velocity >= 0; the action is an acceleration, safe-nav): a
//    velocity-tracking law. The desired velocity points at the target with speed
//      s = min(d / (approach_steps dt), sqrt(2 brake_fraction a_max d)),
//    d the distance and a_max the acceleration available along that direction; the action
//    a = (v_des - v) / dt, scaled back along its direction into the action space. The first term
//    is a proportional law on the position whose step covers at most 1 / approach_steps of the
//    distance (no overshoot once v tracks v_des); the second is the braking curve of a deceleration
//    brake_fraction a_max, which the robot can follow with margin a_max (1 - brake_fraction), so
//    it arrives without overshooting from any speed it reached under this law. Together: a PD law
//    (P on the position through v_des, D through the velocity error) with a speed profile.
// Components 0 and 1 of the action act along the planar axes (x, y).
#pragma once

#include "bb/core/control.h"
#include "bb/core/linalg.h"

namespace bb {

struct GoalSeekingGains {
  double approach_steps = 4;    // >= 1: the proportional region's time constant, in steps
  double brake_fraction = 0.5;  // in (0, 1]: the share of the acceleration the braking curve plans
};

// action (context.actions.dim == 2 entries) = the controller's output from `position` (2 entries)
// and, for a double integrator, `velocity` (2 entries; ignored for a kinematic layout) toward
// `target` (2 entries). Allocation-free.
void SteerToward(const ControlContext& context, const GoalSeekingGains& gains,
                 const VecRef& position, const VecRef& velocity, const VecRef& target,
                 Eigen::Ref<Vec> action);

}  // namespace bb
