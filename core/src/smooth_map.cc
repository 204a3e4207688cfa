#include "bb/core/smooth_map.h"

namespace bb {

void LinearizationRemainder(const SmoothMap& g, const VecRef& center, const VecRef& delta,
                            const VecRef& u, Eigen::Ref<Mat> hessian_workspace,
                            Eigen::Ref<Vec> out) {
  const int n = g.state_dim();
  g.HessianBound(center, delta, u, hessian_workspace);
  // 1/2 delta^T H_i delta written out: an Eigen product expression here would materialise a
  // heap temporary per output, and this runs every step.
  for (int i = 0; i < g.out_dim(); ++i) {
    double sum = 0.0;
    for (int j = 0; j < n; ++j) {
      double row = 0.0;
      for (int k = 0; k < n; ++k) row += hessian_workspace(i * n + j, k) * delta(k);
      sum += delta(j) * row;
    }
    out(i) = 0.5 * sum;
  }
}

}  // namespace bb
