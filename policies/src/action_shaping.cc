#include "bb/policies/action_shaping.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bb {

double ReachAlong(const ActionSpace& actions, const VecRef& direction) {
  double reach = std::numeric_limits<double>::infinity();
  if (actions.kind == ActionSpace::Kind::kNormBall) {
    const double norm = direction.norm();
    return norm > 0 ? actions.radius / norm : reach;
  }
  for (Eigen::Index i = 0; i < direction.size(); ++i) {
    const double d = std::abs(direction(i));
    if (d > 0) reach = std::min(reach, actions.half_widths(i) / d);
  }
  return reach;
}

void ScaleIntoActionSpace(const ActionSpace& actions, Eigen::Ref<Vec> a) {
  const double reach = ReachAlong(actions, a);
  if (reach < 1) a *= reach;
}

void ClampIntoActionSpace(const ActionSpace& actions, Eigen::Ref<Vec> a) { actions.Apply(a, a); }

}  // namespace bb
