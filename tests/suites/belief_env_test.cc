// BeliefEnv, the trainer's view of a closed-loop task, against ClosedLoopEpisodeRunner, the
// evaluation's: acting with a trained policy's mean action on the env's inputs gives, step for
// step and bit for bit, the rewards and costs of the runner's episode with that policy, for the
// set, gaussian and raw-observation inputs, on Mountain Hike and on safe-nav (a double integrator
// among hazards). This is what lets a policy meet in evaluation the inputs it was trained on.
#include "bb/suites/belief_env.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "bb/policies/learned_policy.h"
#include "bb/suites/closed_loop.h"
#include "bb/suites/closed_loop_setup.h"
#include "bb/suites/ppo_trainer.h"

namespace bb {
namespace {

struct EnvCase {
  std::string task, estimator;
};

class BeliefEnvTest : public ::testing::TestWithParam<EnvCase> {};

TEST_P(BeliefEnvTest, StepsAsTheClosedLoopRunnerDoes) {
  const std::string estimator_type = GetParam().estimator;
  PpoTrainingSetup setup;
  setup.task.name = setup.task.type = GetParam().task;
  setup.task.params = {{"horizon", "30"}};
  setup.task.noise = "uniform";
  setup.task.where = "--task";
  setup.estimator.name = setup.estimator.type = estimator_type;
  setup.estimator.where = "--estimator";
  setup.ppo = {
      {"num_steps", "40"}, {"num_minibatches", "2"}, {"update_epochs", "1"}, {"hidden_units", "8"}};
  setup.seed = 3;
  setup.steps = 40;
  PpoTrainer trainer(setup);
  trainer.Iterate();  // weights and normaliser statistics away from their initial values
  auto file = std::make_shared<const PolicyFile>(trainer.Snapshot());
  const ActorCritic agent = file->MakeAgent();

  const std::unique_ptr<Task> task = MakeTaskFromEntry(setup.task);
  const bool baseline = estimator_type == kNoEstimator;
  const auto make_estimator = [&]() -> std::unique_ptr<Estimator> {
    return baseline ? nullptr : BuiltinRegistry().Create(estimator_type, task->model(), {});
  };
  BeliefEnv env(*task, make_estimator(), file->features);
  EXPECT_EQ(env.feature_dim(), file->feature_dim);
  EXPECT_EQ(env.input_dim(), file->input_dim);

  const std::unique_ptr<Estimator> estimator = make_estimator();
  LearnedPolicy policy(file, /*stochastic=*/false, "policy");
  ClosedLoopEpisodeRunner runner(*task, estimator.get(), policy, file->features);

  Mlp::Workspace ws(agent.actor(), 1);
  Mat normalized(file->input_dim, 1);
  for (const int episode : {0, 3}) {
    std::vector<double> rewards, costs;
    runner.RunEpisode(7, episode, [&](const ClosedLoopStep& step) {
      rewards.push_back(step.outcome.reward);
      costs.push_back(step.outcome.cost);
    });
    env.Reset(7, episode);
    for (std::size_t t = 0;; ++t) {
      file->normalizer.Normalize(env.input(), normalized.col(0));
      agent.actor().Forward(file->params.data() + agent.actor_offset(), normalized, ws);
      const BeliefEnvStep step = env.Step(ws.output.col(0));
      ASSERT_LT(t, rewards.size()) << "the env's episode runs longer";
      EXPECT_EQ(step.reward, rewards[t]) << "episode " << episode << ", t = " << t;
      EXPECT_EQ(step.cost, costs[t]) << "episode " << episode << ", t = " << t;
      if (step.done) {
        EXPECT_EQ(t + 1, rewards.size()) << "the env's episode ends earlier";
        break;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Inputs, BeliefEnvTest,
                         ::testing::Values(EnvCase{"mountain-hike", "sm-ellipsoid"},
                                           EnvCase{"mountain-hike", "kf"},
                                           EnvCase{"mountain-hike", "none"},
                                           EnvCase{"safe-nav", "sm-ellipsoid"},
                                           EnvCase{"safe-nav", "none"}),
                         [](const ::testing::TestParamInfo<EnvCase>& param) {
                           std::string name = param.param.task + "_" + param.param.estimator;
                           for (char& c : name) {
                             if (c == '-') c = '_';
                           }
                           return name;
                         });

}  // namespace
}  // namespace bb
