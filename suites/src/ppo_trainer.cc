#include "bb/suites/ppo_trainer.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>

#include "bb/core/error.h"
#include "bb/core/quote.h"
#include "bb/envs/noise.h"
#include "bb/policies/gae.h"
#include "bb/policies/learned_policy.h"
#include "bb/suites/closed_loop.h"
#include "bb/suites/closed_loop_setup.h"
#include "bb/suites/version.h"

namespace bb {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

std::int64_t Since(Clock::time_point start) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - start).count();
}

constexpr std::size_t kRecentEpisodes = 20;
constexpr double kRewardVarianceFloor = 1e-8;  // Gymnasium's NormalizeReward epsilon

PpoConfig CheckedConfig(const PpoTrainingSetup& setup, RawParams& canonical) {
  PpoConfig config = ParsePpoConfig(setup.ppo, &canonical, setup.ppo_where);
  if (setup.steps < config.batch_size()) {
    throw InputError("--steps", fmt::format("{} is below one rollout (num_envs * num_steps = {})",
                                            setup.steps, config.batch_size()));
  }
  if (setup.eval_every < 0 || setup.eval_episodes < 1) {
    throw InputError("--eval-every", "must be >= 0, with at least one evaluation episode");
  }
  return config;
}

// Fisher-Yates from the stream's raw 64-bit draws (std::shuffle's algorithm is the library's
// choice; this one is the same everywhere).
void Shuffle(std::vector<int>& order, Rng& rng) {
  for (std::size_t i = order.size(); i > 1; --i) {
    const std::size_t j = static_cast<std::size_t>(rng() % i);
    std::swap(order[i - 1], order[j]);
  }
}

// The setup with every parameter of the task, its noise generator and the estimator spelled out
// (defaults included), so the policy file says exactly what it was trained on even if a default
// changes later. Unknown names are left for the builders below to report.
PpoTrainingSetup Canonical(const PpoTrainingSetup& setup, const Registry& registry) {
  const auto canonical = [](const std::vector<ParamSpec>& specs, const RawParams& raw,
                            const std::string& where) {
    const ParamValues values = ParamValues::Parse(specs, raw, where);
    RawParams out;
    for (const auto& [key, value] : values.values()) out[key] = value;
    return out;
  };
  PpoTrainingSetup out = setup;
  for (const TaskInfo& info : Tasks()) {
    if (info.name == setup.task.type) {
      out.task.params =
          canonical(info.params, setup.task.params, setup.task.where + " " + setup.task.type);
    }
  }
  for (const NoiseGeneratorInfo& info : NoiseGenerators()) {
    if (info.name == setup.task.noise) {
      out.task.noise_params = canonical(info.params, setup.task.noise_params,
                                        setup.task.where + " noise " + setup.task.noise);
    }
  }
  if (setup.estimator.type != kNoEstimator && registry.Contains(setup.estimator.type)) {
    out.estimator.params =
        canonical(registry.Info(setup.estimator.type).params, setup.estimator.params,
                  setup.estimator.where + " " + setup.estimator.type);
  }
  return out;
}

FeatureKind FeaturesOf(const EstimatorEntry& estimator, const Registry& registry) {
  CheckEstimatorEntry(estimator, registry);
  if (estimator.type == kNoEstimator) return FeatureKind::kObservation;
  return FeaturesFor(registry.Info(estimator.type).belief_form);
}

std::vector<std::unique_ptr<BeliefEnv>> MakeEnvs(const EstimatorEntry& estimator, const Task& task,
                                                 FeatureKind features, int count,
                                                 const Registry& registry) {
  std::vector<std::unique_ptr<BeliefEnv>> envs;
  for (int k = 0; k < count; ++k) {
    std::unique_ptr<Estimator> instance;
    if (estimator.type != kNoEstimator) {
      // As MakeClosedLoopParts: the registry's messages (InputErrors among them, which
      // InputErrorAt would pass on unchanged) name only the estimator; prefix the entry.
      try {
        instance = registry.Create(estimator.type, task.model(), estimator.params);
      } catch (const std::exception& e) {
        throw InputError(estimator.where + " on task " + task.name(), e.what());
      }
    }
    envs.push_back(std::make_unique<BeliefEnv>(task, std::move(instance), features));
  }
  return envs;
}

}  // namespace

std::uint64_t PpoEvaluationSeed(std::uint64_t seed) {
  return MakeRng(seed, {StableHash("ppo-evaluation")})();
}

PpoTrainer::PpoTrainer(const PpoTrainingSetup& setup, const Registry& registry)
    : registry_(registry),
      setup_(Canonical(setup, registry)),
      config_(CheckedConfig(setup, canonical_ppo_)),
      task_(MakeTaskFromEntry(setup_.task)),
      features_(FeaturesOf(setup_.estimator, registry)),
      envs_(MakeEnvs(setup_.estimator, *task_, features_, config_.num_envs, registry)),
      agent_(envs_.front()->input_dim(), task_->actions().dim, config_.hidden()),
      grad_(Vec::Zero(agent_.param_count())),
      adam_(agent_.param_count()),
      obs_norm_(agent_.input_dim(), config_.clip_obs),
      return_norm_(1, config_.clip_reward),
      total_updates_(setup.steps / config_.batch_size()),
      episode_seed_(MakeRng(setup.seed, {StableHash("ppo-episodes")})()),
      eval_seed_(PpoEvaluationSeed(setup.seed)),
      action_rng_(MakeRng(setup.seed, {StableHash("ppo-actions")})),
      shuffle_rng_(MakeRng(setup.seed, {StableHash("ppo-minibatches")})),
      actor_ws_(agent_.actor(), config_.num_envs),
      critic_ws_(agent_.critic(), config_.num_envs),
      single_ws_(agent_.critic(), 1),
      loss_ws_(agent_, config_.minibatch_size()) {
  Rng init_rng = MakeRng(setup.seed, {StableHash("ppo-init")});
  agent_.Init(params_, config_.init_log_std, init_rng);
  const int n = config_.num_envs;
  const int input = agent_.input_dim();
  const int action = agent_.action_dim();
  const int batch = config_.batch_size();
  inputs_ = Mat::Zero(input, batch);
  actions_ = Mat::Zero(action, batch);
  log_probs_ = rewards_ = values_ = ends_ = advantages_ = returns_ = Vec::Zero(batch);
  next_values_ = env_returns_ = env_costs_ = discounted_ = Vec::Zero(n);
  const int mb = config_.minibatch_size();
  step_inputs_ = Mat::Zero(input, n);
  single_input_ = Mat::Zero(input, 1);
  mb_inputs_ = Mat::Zero(input, mb);
  mb_actions_ = Mat::Zero(action, mb);
  mb_log_probs_ = mb_advantages_ = mb_returns_ = mb_values_ = Vec::Zero(mb);
  step_log_probs_ = Vec::Zero(n);
  noise_ = Vec::Zero(action);
  order_.resize(static_cast<std::size_t>(batch));

  for (auto& env : envs_) env->Reset(episode_seed_, next_episode_++);
  start_seconds_ = Seconds();
}

PpoTrainer::~PpoTrainer() = default;

std::int64_t PpoTrainer::steps_done() const { return updates_done_ * config_.batch_size(); }
std::int64_t PpoTrainer::total_steps() const { return total_updates_ * config_.batch_size(); }

const PpoTimeSplit& PpoTrainer::time_split() const {
  split_.environment_ns = split_.estimator_ns = 0;
  for (const auto& env : envs_) {
    split_.environment_ns += env->environment_ns();
    split_.estimator_ns += env->estimator_ns();
  }
  return split_;
}

void PpoTrainer::Rollout() {
  const int n = config_.num_envs;
  const double* actor_params = params_.data() + agent_.actor_offset();
  const double* critic_params = params_.data() + agent_.critic_offset();
  const auto log_std = params_.segment(agent_.log_std_offset(), agent_.action_dim());
  for (int t = 0; t < config_.num_steps; ++t) {
    Clock::time_point start = Clock::now();
    for (int e = 0; e < n; ++e) step_inputs_.col(e) = envs_[static_cast<std::size_t>(e)]->input();
    if (config_.norm_obs) {
      obs_norm_.Update(step_inputs_);
      for (int e = 0; e < n; ++e) obs_norm_.Normalize(step_inputs_.col(e), step_inputs_.col(e));
    }
    auto inputs = inputs_.middleCols(static_cast<Eigen::Index>(t) * n, n);
    inputs = step_inputs_;
    agent_.actor().Forward(actor_params, step_inputs_, actor_ws_);
    agent_.critic().Forward(critic_params, step_inputs_, critic_ws_);
    auto actions = actions_.middleCols(static_cast<Eigen::Index>(t) * n, n);
    for (int e = 0; e < n; ++e) {
      FillStandardNormals(action_rng_, noise_);
      actions.col(e) = actor_ws_.output.col(e) + (log_std.array().exp() * noise_.array()).matrix();
    }
    ActorCritic::LogProb(actions, actor_ws_.output.leftCols(n), log_std, step_log_probs_);
    for (int e = 0; e < n; ++e) {
      const Eigen::Index k = static_cast<Eigen::Index>(t) * n + e;
      log_probs_(k) = step_log_probs_(e);
      values_(k) = critic_ws_.output(0, e);
    }
    split_.policy_ns += Since(start);

    for (int e = 0; e < n; ++e) {
      const Eigen::Index k = static_cast<Eigen::Index>(t) * n + e;
      BeliefEnv& env = *envs_[static_cast<std::size_t>(e)];
      const BeliefEnvStep step = env.Step(actions.col(e));
      env_returns_(e) += step.reward;
      env_costs_(e) += step.cost;
      double reward = step.reward - config_.cost_penalty * step.cost;
      if (config_.norm_reward) {
        discounted_(e) = discounted_(e) * config_.gamma + reward;
        return_sample_(0, 0) = discounted_(e);
        return_norm_.Update(return_sample_);
        reward = std::clamp(reward / std::sqrt(return_norm_.var()(0) + kRewardVarianceFloor),
                            -config_.clip_reward, config_.clip_reward);
      }
      ends_(k) = step.done ? 1.0 : 0.0;
      if (step.done) {
        // Every episode ends at the horizon, a truncation: the state after it still has a value.
        start = Clock::now();
        single_input_.col(0) = env.input();
        if (config_.norm_obs) obs_norm_.Normalize(single_input_.col(0), single_input_.col(0));
        agent_.critic().Forward(critic_params, single_input_, single_ws_);
        reward += config_.gamma * single_ws_.output(0, 0);
        split_.policy_ns += Since(start);

        recent_.emplace_back(env_returns_(e), env_costs_(e));
        if (recent_.size() > kRecentEpisodes) recent_.pop_front();
        ++finished_episodes_;
        env_returns_(e) = env_costs_(e) = discounted_(e) = 0;
        env.Reset(episode_seed_, next_episode_++);
      }
      rewards_(k) = reward;
    }
  }
  // V of the states after the rollout.
  const Clock::time_point start = Clock::now();
  for (int e = 0; e < n; ++e) step_inputs_.col(e) = envs_[static_cast<std::size_t>(e)]->input();
  if (config_.norm_obs) {
    for (int e = 0; e < n; ++e) obs_norm_.Normalize(step_inputs_.col(e), step_inputs_.col(e));
  }
  agent_.critic().Forward(critic_params, step_inputs_, critic_ws_);
  next_values_ = critic_ws_.output.row(0).head(n).transpose();
  split_.policy_ns += Since(start);
}

void PpoTrainer::Update(double learning_rate, LearningCurveRow& row) {
  const Clock::time_point start = Clock::now();
  ComputeGae(rewards_, values_, ends_, next_values_, config_.num_envs, config_.gamma,
             config_.gae_lambda, advantages_, returns_);
  const int mb = config_.minibatch_size();
  for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<int>(i);
  const double per_sample_flops =
      2 * 3 * (agent_.actor().MultiplyAddsPerSample() + agent_.critic().MultiplyAddsPerSample());
  for (int epoch = 0; epoch < config_.update_epochs; ++epoch) {
    Shuffle(order_, shuffle_rng_);
    PpoLoss sum;
    for (int m = 0; m < config_.num_minibatches; ++m) {
      for (int j = 0; j < mb; ++j) {
        const int k = order_[static_cast<std::size_t>(m) * static_cast<std::size_t>(mb) +
                             static_cast<std::size_t>(j)];
        mb_inputs_.col(j) = inputs_.col(k);
        mb_actions_.col(j) = actions_.col(k);
        mb_log_probs_(j) = log_probs_(k);
        mb_advantages_(j) = advantages_(k);
        mb_returns_(j) = returns_(k);
        mb_values_(j) = values_(k);
      }
      const PpoMinibatch batch{mb_inputs_,     mb_actions_, mb_log_probs_,
                               mb_advantages_, mb_returns_, mb_values_};
      const PpoLoss loss =
          PpoLossAndGradient(agent_, params_.data(), batch, config_.loss, loss_ws_, grad_.data());
      ClipGradientNorm(grad_, config_.max_grad_norm);
      adam_.Step(params_, grad_, learning_rate);
      sum.policy += loss.policy;
      sum.value += loss.value;
      sum.entropy += loss.entropy;
      sum.approx_kl += loss.approx_kl;
      sum.clip_fraction += loss.clip_fraction;
      split_.update_flops += per_sample_flops * mb;
    }
    const double k = config_.num_minibatches;
    row.policy_loss = sum.policy / k;
    row.value_loss = sum.value / k;
    row.entropy = sum.entropy / k;
    row.approx_kl = sum.approx_kl / k;
    row.clip_fraction = sum.clip_fraction / k;
    if (config_.target_kl > 0 && row.approx_kl > config_.target_kl) break;
  }
  if (!AllFinite(params_)) {
    throw std::runtime_error(
        fmt::format("ppo: the weights became non-finite at update {} (lower learning_rate or "
                    "max_grad_norm)",
                    updates_done_ + 1));
  }
  const double mean = returns_.mean();
  const double var_returns = (returns_.array() - mean).square().mean();
  const Vec residual = returns_ - values_;
  const double var_residual = (residual.array() - residual.mean()).square().mean();
  row.explained_variance = var_returns > 0 ? 1 - var_residual / var_returns : 0;
  split_.update_ns += Since(start);
}

const LearningCurveRow& PpoTrainer::Iterate() {
  if (finished()) throw std::logic_error("PpoTrainer::Iterate: training is finished");
  const double fraction = config_.anneal_lr ? 1.0 - static_cast<double>(updates_done_) /
                                                        static_cast<double>(total_updates_)
                                            : 1.0;
  const double learning_rate = fraction * config_.learning_rate;
  Rollout();
  LearningCurveRow row;
  row.learning_rate = learning_rate;
  Update(learning_rate, row);
  ++updates_done_;
  row.steps = steps_done();
  row.episodes = finished_episodes_;
  if (!recent_.empty()) {
    double r = 0, c = 0;
    for (const auto& [ret, cost] : recent_) {
      r += ret;
      c += cost;
    }
    row.mean_return = r / static_cast<double>(recent_.size());
    row.mean_cost = c / static_cast<double>(recent_.size());
  }
  if (setup_.eval_every > 0) {
    const std::int64_t before = steps_done() - config_.batch_size();
    if (steps_done() / setup_.eval_every > before / setup_.eval_every || finished()) {
      const Clock::time_point start = Clock::now();
      std::tie(row.eval_return, row.eval_cost) = Evaluate(eval_seed_, setup_.eval_episodes);
      split_.eval_ns += Since(start);
    }
  }
  row.wall_seconds = Seconds() - start_seconds_;
  curve_.push_back(row);
  return curve_.back();
}

PolicyFile PpoTrainer::Snapshot() const {
  PolicyFile f;
  f.partial = !finished();
  f.hidden = agent_.hidden();
  f.input_dim = agent_.input_dim();
  f.action_dim = agent_.action_dim();
  f.features = features_;
  f.feature_dim = envs_.front()->feature_dim();
  f.estimator = setup_.estimator.type;
  f.estimator_params = setup_.estimator.params;
  f.task = setup_.task.type;
  f.task_params = setup_.task.params;
  f.noise = setup_.task.noise;
  f.noise_params = setup_.task.noise_params;
  // Without input normalisation the file holds the identity: mean 0, var + 1e-8 = 1, no clip.
  f.normalizer = config_.norm_obs ? obs_norm_
                                  : RunningNormalizer(Vec::Zero(agent_.input_dim()),
                                                      Vec::Constant(agent_.input_dim(), 1 - 1e-8),
                                                      1, std::numeric_limits<double>::max());
  f.params = params_;
  f.seed = setup_.seed;
  f.steps = steps_done();
  f.updates = updates_done_;
  f.wall_seconds = curve_.empty() ? 0 : curve_.back().wall_seconds;
  f.ppo_params = canonical_ppo_;
  f.beliefbench_version = std::string(Version());
  f.git_commit = std::string(GitCommit());
  return f;
}

std::pair<double, double> PpoTrainer::Evaluate(std::uint64_t seed, int episodes) const {
  auto file = std::make_shared<const PolicyFile>(Snapshot());
  LearnedPolicy policy(file, /*stochastic=*/false, "policy (training)");
  std::unique_ptr<Estimator> estimator;
  if (setup_.estimator.type != kNoEstimator) {
    estimator = registry_.Create(setup_.estimator.type, task_->model(), setup_.estimator.params);
  }
  ClosedLoopEpisodeRunner runner(*task_, estimator.get(), policy, features_);
  double total_return = 0, total_cost = 0;
  for (int k = 0; k < episodes; ++k) {
    const ClosedLoopSummary s = runner.RunEpisode(seed, k);
    total_return += s.total_reward;
    total_cost += s.total_cost;
  }
  return {total_return / episodes, total_cost / episodes};
}

}  // namespace bb
