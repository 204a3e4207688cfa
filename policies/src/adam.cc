#include "bb/policies/adam.h"

#include <cmath>

namespace bb {

Adam::Adam(int size, double beta1, double beta2, double eps)
    : beta1_(beta1), beta2_(beta2), eps_(eps), m_(Vec::Zero(size)), v_(Vec::Zero(size)) {}

void Adam::Step(Eigen::Ref<Vec> params, const VecRef& grad, double lr) {
  ++t_;
  m_ = beta1_ * m_ + (1 - beta1_) * grad;
  v_ = beta2_ * v_ + (1 - beta2_) * grad.cwiseAbs2();
  const double bias1 = 1 - std::pow(beta1_, static_cast<double>(t_));
  const double bias2_sqrt = std::sqrt(1 - std::pow(beta2_, static_cast<double>(t_)));
  const double step = lr / bias1;
  params.array() -= step * m_.array() / (v_.array().sqrt() / bias2_sqrt + eps_);
}

double ClipGradientNorm(Eigen::Ref<Vec> grad, double max_norm) {
  const double norm = grad.norm();
  const double scale = max_norm / (norm + 1e-6);
  if (scale < 1) grad *= scale;
  return norm;
}

}  // namespace bb
