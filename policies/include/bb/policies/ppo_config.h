// PPO's hyperparameters, declared once (name, default, range, help) so that `beliefbench train
// --ppo-param k=v`, `beliefbench list` and the policy file all use the same names. The defaults
// are CleanRL's ppo_continuous_action.py (Huang et al. 2022), including its observation and
// reward normalisation wrappers; hidden_layers x hidden_units is its 2 x 64 tanh network.
#pragma once

#include <string>
#include <vector>

#include "bb/core/params.h"
#include "bb/policies/ppo_loss.h"

namespace bb {

struct PpoConfig {
  int num_envs = 1;
  int num_steps = 2048;
  int num_minibatches = 32;
  int update_epochs = 10;
  double learning_rate = 3e-4;
  bool anneal_lr = true;
  double gamma = 0.99;
  double gae_lambda = 0.95;
  PpoCoefficients loss;
  double max_grad_norm = 0.5;
  double target_kl = 0;  // 0: no early stop
  bool norm_obs = true;
  bool norm_reward = true;
  double clip_obs = 10;
  double clip_reward = 10;
  int hidden_layers = 2;
  int hidden_units = 64;
  double init_log_std = 0;
  double cost_penalty = 0;  // the training reward is reward - cost_penalty * cost

  int batch_size() const { return num_envs * num_steps; }
  int minibatch_size() const { return batch_size() / num_minibatches; }
  std::vector<int> hidden() const { return std::vector<int>(hidden_layers, hidden_units); }
};

const std::vector<ParamSpec>& PpoParamSpecs();

// Validates `raw` against PpoParamSpecs() (InputError(where, ...) naming the parameter) and the
// one constraint between them: num_envs * num_steps must be a multiple of num_minibatches.
// `canonical` receives every value as text, defaults included (for the policy file).
PpoConfig ParsePpoConfig(const RawParams& raw, RawParams* canonical = nullptr,
                         const std::string& where = "ppo");

}  // namespace bb
