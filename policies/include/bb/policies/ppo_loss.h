// The PPO loss of one minibatch and its gradient (Schulman et al. 2017; CleanRL's
// ppo_continuous_action.py term by term):
//
//   ratio_j   = exp(log pi(a_j | s_j) - old_log_prob_j)
//   A_j       = the advantages, normalised over the minibatch when norm_adv (mean 0, std 1 with
//               Bessel's correction, + 1e-8)
//   policy    = mean_j max(-A_j ratio_j, -A_j clip(ratio_j, 1 - clip, 1 + clip))
//   value     = 0.5 mean_j max((V_j - R_j)^2, (V_old_j + clip(V_j - V_old_j, -clip, clip) - R_j)^2)
//               (0.5 mean_j (V_j - R_j)^2 without clip_vloss)
//   entropy   = the Gaussian's entropy (state-independent)
//   total     = policy - ent_coef entropy + vf_coef value
//
// The gradient is exact where the loss is differentiable; at a kink of max or clip it takes the
// branch torch's autograd takes for a strict inequality (ties have equal one-sided derivatives
// inside the clip range). Every product is batched over the minibatch; nothing allocates after
// the workspace is built.
#pragma once

#include "bb/core/linalg.h"
#include "bb/policies/actor_critic.h"
#include "bb/policies/mlp.h"

namespace bb {

struct PpoCoefficients {
  double clip_coef = 0.2;
  double vf_coef = 0.5;
  double ent_coef = 0.0;
  bool clip_vloss = true;
  bool norm_adv = true;
};

// One minibatch, one sample per column (or entry). Views into the caller's storage.
struct PpoMinibatch {
  MatRef inputs;   // input_dim x b, the normalised network inputs
  MatRef actions;  // action_dim x b, the sampled (unclipped) actions
  VecRef old_log_prob;
  VecRef advantages;
  VecRef returns;
  VecRef old_values;
};

struct PpoLoss {
  double total = 0;
  double policy = 0;
  double value = 0;
  double entropy = 0;
  double approx_kl = 0;      // mean((ratio - 1) - log ratio), Schulman's low-variance estimator
  double clip_fraction = 0;  // share of samples with |ratio - 1| > clip
};

class PpoLossWorkspace {
 public:
  PpoLossWorkspace(const ActorCritic& agent, int max_batch);

 private:
  friend PpoLoss PpoLossAndGradient(const ActorCritic&, const double*, const PpoMinibatch&,
                                    const PpoCoefficients&, PpoLossWorkspace&, double*);
  Mlp::Workspace actor_, critic_;
  Mat d_mean_, d_value_;
  Vec log_prob_, advantages_;
};

// The loss of `batch` under `params` (agent.param_count() entries); writes its gradient into
// `grad` (param_count() entries, overwritten). std::invalid_argument on mismatched sizes.
PpoLoss PpoLossAndGradient(const ActorCritic& agent, const double* params,
                           const PpoMinibatch& batch, const PpoCoefficients& coefficients,
                           PpoLossWorkspace& ws, double* grad);

}  // namespace bb
