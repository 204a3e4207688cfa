#include "bb/policies/gae.h"

#include <stdexcept>

namespace bb {

void ComputeGae(const VecRef& rewards, const VecRef& values, const VecRef& ends,
                const VecRef& next_values, int envs, double gamma, double lambda,
                Eigen::Ref<Vec> advantages, Eigen::Ref<Vec> returns) {
  const Eigen::Index total = rewards.size();
  if (envs < 1 || next_values.size() != envs || total % envs != 0 || values.size() != total ||
      ends.size() != total || advantages.size() != total || returns.size() != total) {
    throw std::invalid_argument("ComputeGae: sizes do not describe T steps of E environments");
  }
  const Eigen::Index steps = total / envs;
  for (int e = 0; e < envs; ++e) {
    double next_value = next_values(e);
    double next_advantage = 0;
    for (Eigen::Index t = steps - 1; t >= 0; --t) {
      const Eigen::Index k = t * envs + e;
      const double live = 1 - ends(k);
      const double delta = rewards(k) + gamma * next_value * live - values(k);
      next_advantage = delta + gamma * lambda * live * next_advantage;
      advantages(k) = next_advantage;
      returns(k) = next_advantage + values(k);
      next_value = values(k);
    }
  }
}

}  // namespace bb
