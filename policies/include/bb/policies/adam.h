// Adam (Kingma and Ba 2015) as torch.optim.Adam computes it, on one flat parameter vector, and
// the gradient-norm clipping of torch.nn.utils.clip_grad_norm_. Allocation-free after
// construction.
#pragma once

#include <cstdint>

#include "bb/core/linalg.h"

namespace bb {

class Adam {
 public:
  // CleanRL's PPO passes eps = 1e-5 (torch's default is 1e-8).
  explicit Adam(int size, double beta1 = 0.9, double beta2 = 0.999, double eps = 1e-5);

  // One update of `params` along `grad` with step size `lr`.
  void Step(Eigen::Ref<Vec> params, const VecRef& grad, double lr);

  std::int64_t steps() const { return t_; }

 private:
  double beta1_, beta2_, eps_;
  Vec m_, v_;
  std::int64_t t_ = 0;
};

// Scales `grad` so that its Euclidean norm is at most max_norm (torch: by max_norm / (norm +
// 1e-6) when that is below 1). Returns the norm before clipping.
double ClipGradientNorm(Eigen::Ref<Vec> grad, double max_norm);

}  // namespace bb
