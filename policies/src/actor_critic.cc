#include "bb/policies/actor_critic.h"

#include <cmath>
#include <numbers>

namespace bb {
namespace {

// log(2 pi) / 2, the constant of each Gaussian coordinate's log-density.
const double kHalfLogTwoPi = 0.5 * std::log(2 * std::numbers::pi);

}  // namespace

ActorCritic::ActorCritic(int input_dim, int action_dim, const std::vector<int>& hidden)
    : actor_(input_dim, hidden, action_dim), critic_(input_dim, hidden, 1) {}

void ActorCritic::Init(Vec& params, double init_log_std, Rng& rng) const {
  params = Vec::Zero(param_count());
  const double hidden_gain = std::numbers::sqrt2;
  actor_.InitOrthogonal(params.data() + actor_offset(), hidden_gain, 0.01, rng);
  critic_.InitOrthogonal(params.data() + critic_offset(), hidden_gain, 1.0, rng);
  params.segment(log_std_offset(), action_dim()).setConstant(init_log_std);
}

void ActorCritic::LogProb(const MatRef& actions, const MatRef& means, const VecRef& log_std,
                          Eigen::Ref<Vec> out) {
  const double log_norm = log_std.sum() + kHalfLogTwoPi * static_cast<double>(log_std.size());
  for (Eigen::Index j = 0; j < actions.cols(); ++j) {
    double quadratic = 0;
    for (Eigen::Index i = 0; i < actions.rows(); ++i) {
      const double z = (actions(i, j) - means(i, j)) * std::exp(-log_std(i));
      quadratic += z * z;
    }
    out(j) = -0.5 * quadratic - log_norm;
  }
}

double ActorCritic::Entropy(const VecRef& log_std) {
  return log_std.sum() + (0.5 + kHalfLogTwoPi) * static_cast<double>(log_std.size());
}

}  // namespace bb
