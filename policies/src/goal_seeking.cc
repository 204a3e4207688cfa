#include "bb/policies/goal_seeking.h"

#include <algorithm>
#include <cmath>

#include "bb/policies/action_shaping.h"

namespace bb {

void SteerToward(const ControlContext& context, const GoalSeekingGains& gains,
                 const VecRef& position, const VecRef& velocity, const VecRef& target,
                 Eigen::Ref<Vec> action) {
  const ActionSpace& actions = context.actions;
  const Eigen::Vector2d offset = target.head<2>() - position.head<2>();
  if (context.layout.velocity < 0) {
    action = offset;
    ScaleIntoActionSpace(actions, action);
    return;
  }
  const double dt = context.layout.dt;
  const double distance = offset.norm();
  Eigen::Vector2d desired_velocity = Eigen::Vector2d::Zero();
  if (distance > 0) {
    const Eigen::Vector2d direction = offset / distance;
    const double reach = ReachAlong(actions, direction);  // a_max along the direction
    const double speed = std::min(distance / (gains.approach_steps * dt),
                                  std::sqrt(2 * gains.brake_fraction * reach * distance));
    desired_velocity = speed * direction;
  }
  action = (desired_velocity - velocity.head<2>()) / dt;
  ScaleIntoActionSpace(actions, action);
}

}  // namespace bb
