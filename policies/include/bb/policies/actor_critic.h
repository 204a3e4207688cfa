// The PPO agent's networks: an actor MLP giving the mean of a diagonal Gaussian policy whose
// log standard deviation is a learned vector independent of the input, and a critic MLP giving
// the value. All parameters sit in one flat vector, in the order [actor | critic | log_std], so
// that the optimiser, the gradient-norm clipping and the policy file see one block.
#pragma once

#include <vector>

#include "bb/core/linalg.h"
#include "bb/core/random.h"
#include "bb/policies/mlp.h"

namespace bb {

class ActorCritic {
 public:
  ActorCritic(int input_dim, int action_dim, const std::vector<int>& hidden);

  int input_dim() const { return actor_.input_dim(); }
  int action_dim() const { return actor_.output_dim(); }
  const std::vector<int>& hidden() const { return actor_.hidden(); }
  const Mlp& actor() const { return actor_; }
  const Mlp& critic() const { return critic_; }

  int actor_offset() const { return 0; }
  int critic_offset() const { return actor_.param_count(); }
  int log_std_offset() const { return critic_offset() + critic_.param_count(); }
  int param_count() const { return log_std_offset() + action_dim(); }

  // CleanRL's initialisation: orthogonal weights with gain sqrt(2) in the hidden layers, 0.01 on
  // the actor's output and 1 on the critic's, zero biases, log_std = init_log_std. Resizes
  // `params`.
  void Init(Vec& params, double init_log_std, Rng& rng) const;

  // log N(a; mean, diag(exp(log_std))^2) of each column (actions and means are action_dim x b).
  // Allocation-free into `out` (b entries).
  static void LogProb(const MatRef& actions, const MatRef& means, const VecRef& log_std,
                      Eigen::Ref<Vec> out);
  // The entropy of the Gaussian with these log standard deviations (the same for every input).
  static double Entropy(const VecRef& log_std);

 private:
  Mlp actor_;
  Mlp critic_;
};

}  // namespace bb
