#include "bb/policies/ppo_config.h"

#include <fmt/format.h>

#include "bb/core/error.h"

namespace bb {

const std::vector<ParamSpec>& PpoParamSpecs() {
  static const std::vector<ParamSpec> specs = {
      ParamSpec::Int("num_envs", 1, 1, 1024, "environments stepped together"),
      ParamSpec::Int("num_steps", 2048, 1, 1 << 20, "steps per environment in each rollout"),
      ParamSpec::Int("num_minibatches", 32, 1, 1 << 20, "minibatches per epoch"),
      ParamSpec::Int("update_epochs", 10, 1, 1000, "passes over each rollout"),
      ParamSpec::Double("learning_rate", 3e-4, 0, 1, "Adam's step size (at the start)"),
      ParamSpec::Bool("anneal_lr", true, "decay the step size linearly to 0 over the run"),
      ParamSpec::Double("gamma", 0.99, 0, 1, "discount factor"),
      ParamSpec::Double("gae_lambda", 0.95, 0, 1, "GAE's lambda"),
      ParamSpec::Double("clip_coef", 0.2, 0, 10, "surrogate (and value) clipping range"),
      ParamSpec::Bool("clip_vloss", true, "clip the value loss around the rollout's values"),
      ParamSpec::Double("vf_coef", 0.5, 0, 100, "weight of the value loss"),
      ParamSpec::Double("ent_coef", 0.0, 0, 100, "weight of the entropy bonus"),
      ParamSpec::Double("max_grad_norm", 0.5, 0, 1e6, "gradient-norm clipping threshold"),
      ParamSpec::Bool("norm_adv", true, "normalise the advantages in each minibatch"),
      ParamSpec::Double("target_kl", 0, 0, 100,
                        "stop an update's epochs once the approximate KL exceeds it (0: never)"),
      ParamSpec::Bool("norm_obs", true, "running normalisation of the policy's inputs"),
      ParamSpec::Bool("norm_reward", true,
                      "scale rewards by the running std of the discounted return"),
      ParamSpec::Double("clip_obs", 10, 1e-3, 1e6, "clip of the normalised inputs"),
      ParamSpec::Double("clip_reward", 10, 1e-3, 1e6, "clip of the normalised rewards"),
      ParamSpec::Int("hidden_layers", 2, 1, 8, "hidden layers of the actor and of the critic"),
      ParamSpec::Int("hidden_units", 64, 1, 1024, "units per hidden layer (tanh)"),
      ParamSpec::Double("init_log_std", 0, -10, 2, "initial log std of the Gaussian policy"),
      ParamSpec::Double("cost_penalty", 0, 0, 1e6,
                        "training reward = reward - cost_penalty * cost (0: the task's reward)"),
  };
  return specs;
}

PpoConfig ParsePpoConfig(const RawParams& raw, RawParams* canonical, const std::string& where) {
  const ParamValues v = ParamValues::Parse(PpoParamSpecs(), raw, where);
  PpoConfig c;
  c.num_envs = static_cast<int>(v.GetInt("num_envs"));
  c.num_steps = static_cast<int>(v.GetInt("num_steps"));
  c.num_minibatches = static_cast<int>(v.GetInt("num_minibatches"));
  c.update_epochs = static_cast<int>(v.GetInt("update_epochs"));
  c.learning_rate = v.GetDouble("learning_rate");
  c.anneal_lr = v.GetBool("anneal_lr");
  c.gamma = v.GetDouble("gamma");
  c.gae_lambda = v.GetDouble("gae_lambda");
  c.loss.clip_coef = v.GetDouble("clip_coef");
  c.loss.clip_vloss = v.GetBool("clip_vloss");
  c.loss.vf_coef = v.GetDouble("vf_coef");
  c.loss.ent_coef = v.GetDouble("ent_coef");
  c.loss.norm_adv = v.GetBool("norm_adv");
  c.max_grad_norm = v.GetDouble("max_grad_norm");
  c.target_kl = v.GetDouble("target_kl");
  c.norm_obs = v.GetBool("norm_obs");
  c.norm_reward = v.GetBool("norm_reward");
  c.clip_obs = v.GetDouble("clip_obs");
  c.clip_reward = v.GetDouble("clip_reward");
  c.hidden_layers = static_cast<int>(v.GetInt("hidden_layers"));
  c.hidden_units = static_cast<int>(v.GetInt("hidden_units"));
  c.init_log_std = v.GetDouble("init_log_std");
  c.cost_penalty = v.GetDouble("cost_penalty");
  const long long batch = static_cast<long long>(c.num_envs) * c.num_steps;
  if (batch > (1 << 24)) {
    throw InputError(where + ": num_envs",
                     fmt::format("num_envs * num_steps = {} exceeds 2^24", batch));
  }
  if (batch % c.num_minibatches != 0) {
    throw InputError(
        where + ": num_minibatches",
        fmt::format("num_envs * num_steps = {} is not a multiple of {}", batch, c.num_minibatches));
  }
  if (canonical != nullptr) {
    canonical->clear();
    for (const auto& [key, value] : v.values()) (*canonical)[key] = value;
  }
  return c;
}

}  // namespace bb
