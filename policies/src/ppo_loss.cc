#include "bb/policies/ppo_loss.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace bb {

PpoLossWorkspace::PpoLossWorkspace(const ActorCritic& agent, int max_batch)
    : actor_(agent.actor(), max_batch),
      critic_(agent.critic(), max_batch),
      d_mean_(Mat::Zero(agent.action_dim(), max_batch)),
      d_value_(Mat::Zero(1, max_batch)),
      log_prob_(Vec::Zero(max_batch)),
      advantages_(Vec::Zero(max_batch)) {}

PpoLoss PpoLossAndGradient(const ActorCritic& agent, const double* params,
                           const PpoMinibatch& batch, const PpoCoefficients& c,
                           PpoLossWorkspace& ws, double* grad) {
  const Eigen::Index b = batch.inputs.cols();
  if (b < 1 || b > ws.actor_.max_batch || batch.inputs.rows() != agent.input_dim() ||
      batch.actions.rows() != agent.action_dim() || batch.actions.cols() != b ||
      batch.old_log_prob.size() != b || batch.advantages.size() != b || batch.returns.size() != b ||
      batch.old_values.size() != b) {
    throw std::invalid_argument(
        fmt::format("PpoLossAndGradient: a minibatch of {} samples does not match the agent or "
                    "the workspace",
                    b));
  }
  const double n = static_cast<double>(b);
  Eigen::Map<Vec>(grad, agent.param_count()).setZero();
  const Eigen::Map<const Vec> log_std(params + agent.log_std_offset(), agent.action_dim());

  agent.actor().Forward(params + agent.actor_offset(), batch.inputs, ws.actor_);
  agent.critic().Forward(params + agent.critic_offset(), batch.inputs, ws.critic_);
  const auto means = ws.actor_.output.leftCols(b);
  const auto values = ws.critic_.output.leftCols(b);
  auto log_prob = ws.log_prob_.head(b);
  ActorCritic::LogProb(batch.actions, means, log_std, log_prob);

  auto advantages = ws.advantages_.head(b);
  advantages = batch.advantages;
  if (c.norm_adv && b > 1) {
    const double mean = advantages.mean();
    const double std = std::sqrt((advantages.array() - mean).square().sum() / (n - 1));
    advantages = (advantages.array() - mean) / (std + 1e-8);
  }

  PpoLoss loss;
  // The policy term: g_j = d(policy) / d(log_prob_j), then through the Gaussian's log-density.
  auto d_mean = ws.d_mean_.leftCols(b);
  Eigen::Map<Vec> d_log_std(grad + agent.log_std_offset(), agent.action_dim());
  for (Eigen::Index j = 0; j < b; ++j) {
    const double log_ratio = log_prob(j) - batch.old_log_prob(j);
    const double ratio = std::exp(log_ratio);
    const double a = advantages(j);
    const double unclipped = -a * ratio;
    const double clipped = -a * std::clamp(ratio, 1 - c.clip_coef, 1 + c.clip_coef);
    loss.policy += std::max(unclipped, clipped);
    loss.approx_kl += (ratio - 1) - log_ratio;
    if (std::abs(ratio - 1) > c.clip_coef) loss.clip_fraction += 1;
    const double g = unclipped >= clipped ? unclipped / n : 0.0;
    for (int i = 0; i < agent.action_dim(); ++i) {
      const double inv_var = std::exp(-2 * log_std(i));
      const double diff = batch.actions(i, j) - means(i, j);
      d_mean(i, j) = g * diff * inv_var;
      d_log_std(i) += g * (diff * diff * inv_var - 1);
    }
  }
  loss.policy /= n;
  loss.approx_kl /= n;
  loss.clip_fraction /= n;

  loss.entropy = ActorCritic::Entropy(log_std);
  d_log_std.array() -= c.ent_coef;

  auto d_value = ws.d_value_.leftCols(b);
  for (Eigen::Index j = 0; j < b; ++j) {
    const double v = values(0, j);
    const double r = batch.returns(j);
    const double unclipped = (v - r) * (v - r);
    double d = (v - r) / n;
    if (c.clip_vloss) {
      const double step = v - batch.old_values(j);
      const double v_clipped = batch.old_values(j) + std::clamp(step, -c.clip_coef, c.clip_coef);
      const double clipped = (v_clipped - r) * (v_clipped - r);
      if (clipped > unclipped) {
        d = std::abs(step) < c.clip_coef ? (v_clipped - r) / n : 0.0;
      }
      loss.value += 0.5 * std::max(unclipped, clipped);
    } else {
      loss.value += 0.5 * unclipped;
    }
    d_value(0, j) = c.vf_coef * d;
  }
  loss.value /= n;

  agent.actor().Backward(params + agent.actor_offset(), batch.inputs, d_mean, ws.actor_,
                         grad + agent.actor_offset());
  agent.critic().Backward(params + agent.critic_offset(), batch.inputs, d_value, ws.critic_,
                          grad + agent.critic_offset());
  loss.total = loss.policy - c.ent_coef * loss.entropy + c.vf_coef * loss.value;
  return loss;
}

}  // namespace bb
