// PpoTrainer on tiny runs (4 rollouts of 64 steps, 8-unit networks): the run is a function of the
// setup and the seed (weights, normaliser statistics and every curve figure but the wall clock),
// another seed gives another run, several environments and the observation baseline train, the
// evaluations fall where --eval-every puts them, and bad setups are refused naming the option.
// Nothing here asks the policy to learn (too slow and too noisy for a unit test).
#include "bb/suites/ppo_trainer.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "bb/core/error.h"

namespace bb {
namespace {

constexpr int kRollout = 64;

PpoTrainingSetup SmallSetup(std::uint64_t seed, const std::string& estimator = "sm-ellipsoid",
                            const RawParams& extra = {}) {
  PpoTrainingSetup s;
  s.task.name = s.task.type = "mountain-hike";
  s.task.noise = "uniform";
  s.task.where = "--task";
  s.estimator.name = s.estimator.type = estimator;
  s.estimator.where = "--estimator";
  s.ppo = {{"num_steps", std::to_string(kRollout)},
           {"num_minibatches", "4"},
           {"update_epochs", "2"},
           {"hidden_units", "8"}};
  for (const auto& [key, value] : extra) s.ppo[key] = value;
  s.seed = seed;
  s.steps = std::int64_t{4} * kRollout;
  return s;
}

void TrainToTheEnd(PpoTrainer& trainer) {
  while (!trainer.finished()) trainer.Iterate();
}

// The same double, NaN included (the curve's means are NaN before an episode ends).
bool Same(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

bool SameBits(const VecRef& a, const VecRef& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (!Same(a(i), b(i))) return false;
  }
  return true;
}

// Every field but wall_seconds.
void ExpectSameRow(const LearningCurveRow& a, const LearningCurveRow& b, std::size_t row) {
  EXPECT_EQ(a.steps, b.steps) << row;
  EXPECT_EQ(a.episodes, b.episodes) << row;
  const std::pair<double, double> fields[] = {{a.mean_return, b.mean_return},
                                              {a.mean_cost, b.mean_cost},
                                              {a.policy_loss, b.policy_loss},
                                              {a.value_loss, b.value_loss},
                                              {a.entropy, b.entropy},
                                              {a.approx_kl, b.approx_kl},
                                              {a.clip_fraction, b.clip_fraction},
                                              {a.explained_variance, b.explained_variance},
                                              {a.learning_rate, b.learning_rate},
                                              {a.eval_return, b.eval_return},
                                              {a.eval_cost, b.eval_cost}};
  for (std::size_t f = 0; f < std::size(fields); ++f) {
    EXPECT_TRUE(Same(fields[f].first, fields[f].second))
        << "row " << row << ", field " << f << ": " << fields[f].first << " vs "
        << fields[f].second;
  }
}

TEST(PpoTrainerTest, TheSameSeedGivesTheSameRun) {
  PpoTrainer a(SmallSetup(1)), b(SmallSetup(1));
  EXPECT_EQ(a.total_updates(), 4);
  EXPECT_EQ(a.total_steps(), 4 * kRollout);
  TrainToTheEnd(a);
  TrainToTheEnd(b);
  const PolicyFile fa = a.Snapshot(), fb = b.Snapshot();
  EXPECT_TRUE(SameBits(fa.params, fb.params));
  EXPECT_TRUE(SameBits(fa.normalizer.mean(), fb.normalizer.mean()));
  EXPECT_TRUE(SameBits(fa.normalizer.var(), fb.normalizer.var()));
  EXPECT_EQ(fa.normalizer.count(), fb.normalizer.count());
  ASSERT_EQ(a.curve().size(), 4u);
  ASSERT_EQ(b.curve().size(), 4u);
  for (std::size_t r = 0; r < 4; ++r) ExpectSameRow(a.curve()[r], b.curve()[r], r);

  // What the snapshot records.
  EXPECT_FALSE(fa.partial);
  EXPECT_EQ(fa.steps, 4 * kRollout);
  EXPECT_EQ(fa.updates, 4);
  EXPECT_EQ(fa.seed, 1u);
  EXPECT_EQ(fa.features, FeatureKind::kSet);
  EXPECT_EQ(fa.feature_dim, 4);  // [c, sqrt(diag P)] of the 2-D state
  EXPECT_EQ(fa.input_dim, 6);
  EXPECT_EQ(fa.hidden, (std::vector<int>{8, 8}));
  EXPECT_EQ(fa.estimator, "sm-ellipsoid");
  EXPECT_EQ(fa.task, "mountain-hike");
  // Every PPO parameter, the defaults included, as the canonical text.
  EXPECT_EQ(fa.ppo_params.size(), PpoParamSpecs().size());
  EXPECT_EQ(fa.ppo_params.at("num_steps"), "64");
  EXPECT_EQ(fa.ppo_params.at("gamma"), "0.99");
  // The normaliser saw every rollout input, with Gymnasium's prior count.
  EXPECT_NEAR(fa.normalizer.count(), 4 * kRollout + 1e-4, 1e-9);

  // The curve: one row per update, the learning rate annealed linearly from 3e-4.
  for (std::size_t r = 0; r < 4; ++r) {
    EXPECT_EQ(a.curve()[r].steps, static_cast<std::int64_t>(r + 1) * kRollout);
    EXPECT_DOUBLE_EQ(a.curve()[r].learning_rate, 3e-4 * (1 - static_cast<double>(r) / 4));
    EXPECT_TRUE(std::isnan(a.curve()[r].eval_return));  // no --eval-every
  }
  EXPECT_GT(a.curve().back().episodes, 0);  // 256 steps hold whole 75-step episodes
  EXPECT_TRUE(std::isfinite(a.curve().back().mean_return));
}

TEST(PpoTrainerTest, AnotherSeedGivesAnotherRun) {
  PpoTrainer a(SmallSetup(1)), b(SmallSetup(2));
  TrainToTheEnd(a);
  TrainToTheEnd(b);
  EXPECT_FALSE(SameBits(a.Snapshot().params, b.Snapshot().params));
  EXPECT_NE(a.curve().back().value_loss, b.curve().back().value_loss);
}

TEST(PpoTrainerTest, SnapshotsOnTheWayArePartial) {
  PpoTrainingSetup setup = SmallSetup(3);
  setup.steps = 2 * kRollout + 10;  // rounded down to 2 rollouts
  PpoTrainer trainer(setup);
  EXPECT_EQ(trainer.total_steps(), 2 * kRollout);
  const PolicyFile before = trainer.Snapshot();
  EXPECT_TRUE(before.partial);
  EXPECT_EQ(before.updates, 0);
  trainer.Iterate();
  const PolicyFile half = trainer.Snapshot();
  EXPECT_TRUE(half.partial);
  EXPECT_EQ(half.steps, kRollout);
  EXPECT_FALSE(SameBits(half.params, before.params));
  trainer.Iterate();
  EXPECT_TRUE(trainer.finished());
  EXPECT_FALSE(trainer.Snapshot().partial);
  EXPECT_THROW(trainer.Iterate(), std::logic_error);
}

TEST(PpoTrainerTest, SeveralEnvironments) {
  // 3 x 64 = 192 samples per rollout in 4 minibatches of 48.
  const RawParams three = {{"num_envs", "3"}};
  PpoTrainingSetup setup = SmallSetup(4, "sm-ellipsoid", three);
  setup.steps = std::int64_t{2} * 3 * kRollout;
  PpoTrainer a(setup), b(setup);
  TrainToTheEnd(a);
  TrainToTheEnd(b);
  ASSERT_EQ(a.curve().size(), 2u);
  EXPECT_EQ(a.curve()[1].steps, 2 * 3 * kRollout);
  // 384 steps of 75-step episodes: each environment finished at least one.
  EXPECT_GE(a.curve()[1].episodes, 3);
  EXPECT_TRUE(SameBits(a.Snapshot().params, b.Snapshot().params));
  EXPECT_NEAR(a.Snapshot().normalizer.count(), 2 * 3 * kRollout + 1e-4, 1e-9);
  const PpoTimeSplit& split = a.time_split();
  EXPECT_GT(split.environment_ns, 0);
  EXPECT_GT(split.estimator_ns, 0);
  EXPECT_GT(split.update_flops, 0);
}

TEST(PpoTrainerTest, TheObservationBaselineTrains) {
  PpoTrainer trainer(SmallSetup(5, kNoEstimator));
  TrainToTheEnd(trainer);
  const PolicyFile f = trainer.Snapshot();
  EXPECT_EQ(f.estimator, "none");
  EXPECT_EQ(f.features, FeatureKind::kObservation);
  EXPECT_EQ(f.feature_dim, trainer.task().raw_observation_dim());
  EXPECT_EQ(f.input_dim, f.feature_dim + 2);
  EXPECT_TRUE(AllFinite(f.params));
  EXPECT_EQ(trainer.time_split().estimator_ns, 0);
  const auto [ret, cost] = trainer.Evaluate(7, 2);
  EXPECT_TRUE(std::isfinite(ret));
  EXPECT_TRUE(std::isfinite(cost));
}

// eval_every = 128 with 64-step rollouts: after updates 2 and 4 (steps 128 and 256), never after
// 1 and 3; the evaluation is deterministic on its own stream.
TEST(PpoTrainerTest, EvaluationsFallWhereEvalEveryPutsThem) {
  PpoTrainingSetup setup = SmallSetup(6);
  setup.eval_every = std::int64_t{2} * kRollout;
  setup.eval_episodes = 2;
  PpoTrainer trainer(setup);
  TrainToTheEnd(trainer);
  const auto& curve = trainer.curve();
  ASSERT_EQ(curve.size(), 4u);
  EXPECT_TRUE(std::isnan(curve[0].eval_return));
  EXPECT_TRUE(std::isfinite(curve[1].eval_return));
  EXPECT_TRUE(std::isnan(curve[2].eval_return));
  EXPECT_TRUE(std::isfinite(curve[3].eval_return));
  EXPECT_TRUE(std::isfinite(curve[3].eval_cost));
  // The last row's evaluation is the current policy's, on the evaluation stream.
  const auto [ret, cost] = trainer.Evaluate(PpoEvaluationSeed(6), 2);
  EXPECT_EQ(ret, curve[3].eval_return);
  EXPECT_EQ(cost, curve[3].eval_cost);
  EXPECT_GT(trainer.time_split().eval_ns, 0);
}

// The message of the InputError that building the trainer throws.
std::string ErrorOf(const PpoTrainingSetup& setup) {
  try {
    PpoTrainer trainer(setup);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

bool StartsWith(const std::string& text, const std::string& prefix) {
  return text.rfind(prefix, 0) == 0;
}

TEST(PpoTrainerTest, BadSetupsNameTheOption) {
  const std::string unknown = ErrorOf(SmallSetup(1, "sm-ellipsoid", {{"learning_rat", "1e-3"}}));
  EXPECT_TRUE(StartsWith(unknown, "ppo: unknown parameter 'learning_rat' (valid: num_envs, "))
      << unknown;
  EXPECT_EQ(ErrorOf(SmallSetup(1, "sm-ellipsoid", {{"gamma", "2"}})),
            "ppo: gamma: '2' is outside [0, 1]");
  PpoTrainingSetup short_run = SmallSetup(1);
  short_run.steps = kRollout - 1;
  EXPECT_EQ(ErrorOf(short_run), "--steps: 63 is below one rollout (num_envs * num_steps = 64)");
  EXPECT_EQ(ErrorOf(SmallSetup(1, "sm-ellipsoid", {{"num_minibatches", "5"}})),
            "ppo: num_minibatches: num_envs * num_steps = 64 is not a multiple of 5");
  EXPECT_EQ(ErrorOf(SmallSetup(1, "sm-ellipsoid", {{"num_envs", "3"}, {"num_minibatches", "5"}})),
            "ppo: num_minibatches: num_envs * num_steps = 192 is not a multiple of 5");
  const std::string estimator = ErrorOf(SmallSetup(1, "sm-elipsoid"));
  EXPECT_TRUE(StartsWith(estimator, "--estimator: unknown estimator 'sm-elipsoid' (valid: "))
      << estimator;
  EXPECT_NE(estimator.find(", none)"), std::string::npos) << estimator;
  PpoTrainingSetup baseline = SmallSetup(1, kNoEstimator);
  baseline.estimator.params = {{"tolerance", "1e-6"}};
  EXPECT_TRUE(StartsWith(ErrorOf(baseline), "--estimator: estimator none"));
  PpoTrainingSetup bad_param = SmallSetup(1);
  bad_param.estimator.params = {{"tolerence", "1e-6"}};
  EXPECT_TRUE(StartsWith(ErrorOf(bad_param), "--estimator sm-ellipsoid: unknown parameter "))
      << ErrorOf(bad_param);
  PpoTrainingSetup task = SmallSetup(1);
  task.task.type = "mountain-hik";
  EXPECT_TRUE(StartsWith(ErrorOf(task), "--task")) << ErrorOf(task);
  PpoTrainingSetup eval = SmallSetup(1);
  eval.eval_every = -1;
  EXPECT_TRUE(StartsWith(ErrorOf(eval), "--eval-every: ")) << ErrorOf(eval);
}

}  // namespace
}  // namespace bb
