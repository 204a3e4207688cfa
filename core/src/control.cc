// ActionSpace::Apply: the clipping that turns an action into the input (see control.h).
#include "bb/core/control.h"

#include <algorithm>
#include <cmath>

namespace bb {

void ActionSpace::Apply(const VecRef& a, Eigen::Ref<Vec> u) const {
  if (kind == Kind::kBox) {
    for (Eigen::Index i = 0; i < a.size(); ++i) {
      const double w = half_widths(i);
      // std::clamp would turn NaN into a bound; keep it, so a broken policy shows.
      u(i) = std::isnan(a(i)) ? a(i) : std::clamp(a(i), -w, w);
    }
    return;
  }
  const double norm = a.norm();
  const double scale = norm > radius ? radius / norm : 1.0;
  u = scale * a;
}

}  // namespace bb
