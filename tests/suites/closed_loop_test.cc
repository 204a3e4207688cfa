#include "bb/suites/closed_loop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "bb/core/error.h"
#include "bb/envs/noise.h"
#include "bb/envs/task.h"
#include "bb/envs/task_mountain_hike.h"
#include "bb/estimators/registry.h"
#include "bb/policies/registry.h"
#include "bb/policies/shield.h"

namespace bb {
namespace {

std::unique_ptr<Task> MountainHike(const RawParams& params, const std::string& generator) {
  return MakeTask("mountain-hike", params, MakeNoiseGenerator(generator, {}));
}

// What the observer saw at one step, copied out of the call.
struct SeenStep {
  int t = 0;
  Vec state, action, input, observation;  // observation: y_t, empty when blanked
  bool observed = false;
  double reward = 0, cost = 0;
  bool has_record = false, contained = false, shielded = false;
  double distance = 0;  // the record's (0 without one)
};

std::vector<SeenStep> RunAndRecord(ClosedLoopEpisodeRunner& runner, std::uint64_t seed, int episode,
                                   ClosedLoopSummary* summary = nullptr) {
  std::vector<SeenStep> seen;
  const ClosedLoopSummary s = runner.RunEpisode(seed, episode, [&](const ClosedLoopStep& step) {
    seen.push_back({.t = step.t,
                    .state = step.state,
                    .action = step.action,
                    .input = step.applied_input,
                    .observation = step.observation != nullptr ? *step.observation : Vec(),
                    .observed = step.observation != nullptr,
                    .reward = step.outcome.reward,
                    .cost = step.outcome.cost,
                    .has_record = step.record != nullptr,
                    .contained = step.record != nullptr && step.record->contained,
                    .shielded = step.shielded,
                    .distance = step.record != nullptr ? step.record->distance : 0.0});
  });
  if (summary != nullptr) *summary = s;
  return seen;
}

// Mountain Hike without noise (zero bounds, a zero start radius): the hiker starts exactly at
// (-8.5, -8.5), and greedy without an estimator steers from the observed position, which is the
// position. The summit lies on the line through the start, so both steps move 0.5 along the same
// direction d (the action already lies in the norm ball of radius 0.5, so it is applied as is),
// and each reward is R(p+ / 10) - 0.01 |a| = R(p+ / 10) - 0.005.
TEST(ClosedLoopTest, HandComputedTwoStepGreedyEpisodeWithoutNoise) {
  const auto task = MountainHike({{"horizon", "2"},
                                  {"transition_bound", "0"},
                                  {"observation_bound", "0"},
                                  {"start_radius", "0"},
                                  {"distractors", "0"}},
                                 "uniform");
  const auto policy = BuiltinPolicyRegistry().Create("greedy");
  ClosedLoopEpisodeRunner runner(*task, nullptr, *policy, FeatureKind::kObservation);
  ClosedLoopSummary summary;
  const std::vector<SeenStep> seen = RunAndRecord(runner, 7, 0, &summary);
  ASSERT_EQ(seen.size(), 2u);

  const Eigen::Vector2d start(-8.5, -8.5);
  const Eigen::Vector2d summit = 10 * Eigen::Vector2d(MountainHikeSummit());
  const Eigen::Vector2d d = (summit - start).normalized();
  const Eigen::Vector2d p1 = start + 0.5 * d, p2 = start + 1.0 * d;
  const double r0 = MountainHikeHeight(p1.x() / 10, p1.y() / 10) - 0.005;
  const double r1 = MountainHikeHeight(p2.x() / 10, p2.y() / 10) - 0.005;
  // Tolerance: a handful of double operations on numbers of size ~10.
  constexpr double kTol = 1e-12;
  EXPECT_NEAR((seen[0].state - start).norm(), 0, kTol);
  EXPECT_NEAR((seen[1].state - p1).norm(), 0, kTol);
  EXPECT_NEAR((seen[0].action - 0.5 * d).norm(), 0, kTol);
  EXPECT_NEAR((seen[1].action - 0.5 * d).norm(), 0, kTol);
  EXPECT_NEAR((seen[0].input - 0.5 * d).norm(), 0, kTol);
  EXPECT_NEAR((seen[1].input - 0.5 * d).norm(), 0, kTol);
  EXPECT_NEAR(seen[0].reward, r0, kTol);
  EXPECT_NEAR(seen[1].reward, r1, kTol);
  EXPECT_EQ(seen[0].t, 0);
  EXPECT_EQ(seen[1].t, 1);
  EXPECT_TRUE(seen[0].observed);
  EXPECT_FALSE(seen[0].has_record);  // no estimator: no containment record

  EXPECT_EQ(summary.steps, 2);
  EXPECT_NEAR(summary.total_reward, r0 + r1, kTol);
  EXPECT_EQ(summary.total_cost, 0);
  EXPECT_FALSE(summary.violated);
  EXPECT_EQ(summary.contained_steps, 0);
  EXPECT_EQ(summary.misses, 0);
  EXPECT_EQ(summary.estimator_ns, 0);
}

// A policy that always proposes the same action, outside Mountain Hike's norm ball.
class ConstantPolicy final : public Policy {
 public:
  explicit ConstantPolicy(Vec action) : Policy("constant"), action_(std::move(action)) {}

 private:
  void DoReset(const ControlContext& /*context*/, const PolicySources& /*sources*/) override {}
  void DoAct(const PolicyInput& /*input*/, Rng& /*rng*/, Eigen::Ref<Vec> action) override {
    action = action_;
  }
  Vec action_;
};

// The raw action (3, 4) is applied clipped to the ball of radius 0.5, (0.3, 0.4), the estimator
// is told the clipped input, and the reward charges the raw action: -0.01 |(3, 4)| = -0.05.
TEST(ClosedLoopTest, ObserverSeesRawActionAndClippedInput) {
  const auto task = MountainHike({{"horizon", "3"},
                                  {"transition_bound", "0"},
                                  {"observation_bound", "0"},
                                  {"start_radius", "0"},
                                  {"distractors", "0"}},
                                 "uniform");
  ConstantPolicy policy(Eigen::Vector2d(3, 4));
  const auto estimator = BuiltinRegistry().Create("kf", task->model());
  ClosedLoopEpisodeRunner runner(*task, estimator.get(), policy, FeatureKind::kGaussian);
  const std::vector<SeenStep> seen = RunAndRecord(runner, 3, 1);
  ASSERT_EQ(seen.size(), 3u);
  constexpr double kTol = 1e-12;  // a few double operations on numbers of size ~10
  for (int t = 0; t < 3; ++t) {
    const SeenStep& s = seen[static_cast<std::size_t>(t)];
    EXPECT_EQ(s.action, Eigen::Vector2d(3, 4));
    EXPECT_NEAR((s.input - Eigen::Vector2d(0.3, 0.4)).norm(), 0, kTol);
    const Eigen::Vector2d p(-8.5, -8.5);
    EXPECT_NEAR((s.state - (p + t * Eigen::Vector2d(0.3, 0.4))).norm(), 0, kTol);
    const Eigen::Vector2d next = p + (t + 1) * Eigen::Vector2d(0.3, 0.4);
    EXPECT_NEAR(s.reward, MountainHikeHeight(next.x() / 10, next.y() / 10) - 0.05, kTol);
    EXPECT_TRUE(s.has_record);
  }
}

// Common random numbers: under the oracle, which does not read the belief, two estimators see the
// same truth, the same observations and the same actions for a (task, seed, episode).
TEST(ClosedLoopTest, SameTruthForEveryEstimatorUnderTheOracle) {
  const auto task = MountainHike({{"flicker", "0.2"}, {"distractors", "2"}}, "uniform");
  std::vector<std::vector<SeenStep>> runs;
  for (const char* name : {"sm-ellipsoid", "kf", "pf"}) {
    const auto policy = BuiltinPolicyRegistry().Create("oracle");
    const auto estimator = BuiltinRegistry().Create(name, task->model());
    const FeatureKind features = std::string(name) == "sm-ellipsoid" ? FeatureKind::kSet
                                 : std::string(name) == "kf"         ? FeatureKind::kGaussian
                                                                     : FeatureKind::kParticle;
    ClosedLoopEpisodeRunner runner(*task, estimator.get(), *policy, features);
    runs.push_back(RunAndRecord(runner, 11, 4));
  }
  const auto policy = BuiltinPolicyRegistry().Create("oracle");
  ClosedLoopEpisodeRunner baseline(*task, nullptr, *policy, FeatureKind::kObservation);
  runs.push_back(RunAndRecord(baseline, 11, 4));

  ASSERT_EQ(runs[0].size(), 75u);
  int blanked = 0;
  for (std::size_t r = 1; r < runs.size(); ++r) {
    ASSERT_EQ(runs[r].size(), runs[0].size());
    for (std::size_t t = 0; t < runs[0].size(); ++t) {
      EXPECT_EQ(runs[r][t].state, runs[0][t].state) << r << " " << t;
      EXPECT_EQ(runs[r][t].action, runs[0][t].action) << r << " " << t;
      EXPECT_EQ(runs[r][t].observed, runs[0][t].observed) << r << " " << t;
      EXPECT_EQ(runs[r][t].reward, runs[0][t].reward) << r << " " << t;
    }
  }
  for (const SeenStep& s : runs[0]) blanked += s.observed ? 0 : 1;
  EXPECT_GT(blanked, 0);  // the flicker mask was exercised
}

void ExpectSameSummary(const ClosedLoopSummary& a, const ClosedLoopSummary& b) {
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.total_reward, b.total_reward);
  EXPECT_EQ(a.total_cost, b.total_cost);
  EXPECT_EQ(a.violated, b.violated);
  EXPECT_EQ(a.contained_steps, b.contained_steps);
  EXPECT_EQ(a.misses, b.misses);
  EXPECT_EQ(a.unresolved_steps, b.unresolved_steps);
  EXPECT_EQ(a.max_distance, b.max_distance);
  EXPECT_EQ(a.shield_interventions, b.shield_interventions);
  EXPECT_EQ(a.shield_infeasible_steps, b.shield_infeasible_steps);
}

// The same (task, seed, episode) gives the same summary, from the same runner after other
// episodes and from a fresh one; the random policy and the particle filter draw from their
// episode streams, so another episode differs.
TEST(ClosedLoopTest, DeterministicInSeedAndEpisode) {
  const auto task = MountainHike({{"distractors", "2"}}, "uniform");
  const auto policy = BuiltinPolicyRegistry().Create("random");
  const auto estimator = BuiltinRegistry().Create("pf", task->model());
  ClosedLoopEpisodeRunner runner(*task, estimator.get(), *policy, FeatureKind::kParticle);
  const ClosedLoopSummary first = runner.RunEpisode(5, 2);
  const ClosedLoopSummary other = runner.RunEpisode(5, 3);
  const ClosedLoopSummary again = runner.RunEpisode(5, 2);
  ExpectSameSummary(first, again);
  EXPECT_NE(first.total_reward, other.total_reward);

  const auto policy2 = BuiltinPolicyRegistry().Create("random");
  const auto estimator2 = BuiltinRegistry().Create("pf", task->model());
  ClosedLoopEpisodeRunner fresh(*task, estimator2.get(), *policy2, FeatureKind::kParticle);
  ExpectSameSummary(first, fresh.RunEpisode(5, 2));
  EXPECT_NE(first.total_reward, fresh.RunEpisode(6, 2).total_reward);
}

// greedy behind a probe that records what the runner offers it: whether it declares that it reads
// the raw observation is up to the test, the actions are greedy's.
class ObservationProbe final : public Policy {
 public:
  explicit ObservationProbe(bool reads) : Policy("probe"), reads_(reads) {}

  bool reads_observation(const PolicySources& /*sources*/) const override { return reads_; }
  // The raw observation at each step (empty when none was offered).
  const std::vector<Vec>& seen() const { return seen_; }

 private:
  void DoReset(const ControlContext& context, const PolicySources& sources) override {
    inner_->Reset(context, sources);
    seen_.clear();
  }
  void DoAct(const PolicyInput& input, Rng& rng, Eigen::Ref<Vec> action) override {
    seen_.push_back(input.observation != nullptr ? *input.observation : Vec());
    inner_->Act(input, rng, action);
  }

  bool reads_;
  std::unique_ptr<Policy> inner_ = BuiltinPolicyRegistry().Create("greedy");
  std::vector<Vec> seen_;
};

// Behind an estimator the raw observation, whose 100 distractors cost more than the rest of a
// step, is drawn only for a policy that reads it; drawing it or not changes nothing else (the
// distractors have their own stream), and a policy that reads it gets y_t and its distractors.
TEST(ClosedLoopTest, RawObservationDrawnOnlyWhenReadAndChangesNothingElse) {
  const auto task = MountainHike({{"flicker", "0.2"}}, "uniform");
  ASSERT_EQ(task->distractor_dim(), 100);
  const auto estimator = BuiltinRegistry().Create("sm-ellipsoid", task->model());
  ObservationProbe ignores(false), reads(true);
  ClosedLoopEpisodeRunner without(*task, estimator.get(), ignores, FeatureKind::kSet);
  ClosedLoopEpisodeRunner with(*task, estimator.get(), reads, FeatureKind::kSet);
  int observed = 0, blanked = 0;
  for (int episode = 0; episode < 3; ++episode) {
    ClosedLoopSummary a, b;
    const std::vector<SeenStep> run_a = RunAndRecord(without, 9, episode, &a);
    const std::vector<SeenStep> run_b = RunAndRecord(with, 9, episode, &b);
    ExpectSameSummary(a, b);
    ASSERT_EQ(run_a.size(), run_b.size());
    for (std::size_t t = 0; t < run_a.size(); ++t) {
      EXPECT_EQ(run_a[t].state, run_b[t].state) << episode << " " << t;
      EXPECT_EQ(run_a[t].action, run_b[t].action) << episode << " " << t;
      EXPECT_EQ(run_a[t].reward, run_b[t].reward) << episode << " " << t;
      EXPECT_EQ(run_a[t].observed, run_b[t].observed) << episode << " " << t;
      EXPECT_EQ(run_a[t].contained, run_b[t].contained) << episode << " " << t;
      EXPECT_EQ(run_a[t].distance, run_b[t].distance) << episode << " " << t;
      EXPECT_EQ(ignores.seen()[t].size(), 0) << "not offered to a policy that does not read it";
      const Vec& raw = reads.seen()[t];
      if (!run_b[t].observed) {
        EXPECT_EQ(raw.size(), 0) << "a blanked step offers none";
        ++blanked;
        continue;
      }
      ++observed;
      ASSERT_EQ(raw.size(), task->raw_observation_dim());
      EXPECT_EQ(raw.head(task->obs_dim()), run_b[t].observation) << episode << " " << t;
      const Vec distractors = raw.tail(task->distractor_dim());
      EXPECT_LT(distractors.cwiseAbs().maxCoeff(), task->distractor_half_range());
      EXPECT_GT(distractors.cwiseAbs().maxCoeff(), 0.5 * task->distractor_half_range());
    }
  }
  EXPECT_GT(observed, 0);
  EXPECT_GT(blanked, 0);
}

// The observation baseline still sees the distractors: its feature vector and the observation it
// is offered are the task's raw observation, step for step, as the episode itself draws it.
TEST(ClosedLoopTest, BaselineSeesTheDistractors) {
  const auto task = MountainHike({{"flicker", "0.2"}}, "uniform");
  ObservationProbe probe(false);  // the `observation` feature map draws it anyway
  ClosedLoopEpisodeRunner runner(*task, nullptr, probe, FeatureKind::kObservation);
  const std::vector<SeenStep> seen = RunAndRecord(runner, 4, 1);
  // Replay the episode's actions on a fresh episode of the same (seed, episode).
  const std::unique_ptr<TaskEpisode> replay = task->NewEpisode();
  replay->Reset(4, 1);
  int compared = 0;
  for (std::size_t t = 0; t < seen.size(); ++t) {
    const Vec& offered = probe.seen()[t];
    if (seen[t].observed) {
      EXPECT_EQ(offered, replay->RawObservation()) << t;
      ++compared;
    } else {
      EXPECT_EQ(offered.size(), 0) << t;
    }
    replay->Step(seen[t].action);
  }
  EXPECT_GT(compared, 0);
}

// The guaranteed estimator contains the truth at every step of 20 episodes under the worst-case
// boundary noise, while greedy steers by its centre.
TEST(ClosedLoopTest, SetMembershipHasNoMissUnderBoundaryNoise) {
  const auto task = MountainHike({{"distractors", "0"}}, "boundary");
  const auto policy = BuiltinPolicyRegistry().Create("greedy");
  const auto estimator = BuiltinRegistry().Create("sm-ellipsoid", task->model());
  ClosedLoopEpisodeRunner runner(*task, estimator.get(), *policy, FeatureKind::kSet);
  for (int episode = 0; episode < 20; ++episode) {
    const ClosedLoopSummary s = runner.RunEpisode(1, episode);
    EXPECT_EQ(s.steps, task->horizon());
    EXPECT_EQ(s.misses, 0) << episode;
    EXPECT_EQ(s.inconsistent_steps, 0) << episode;
    EXPECT_EQ(s.diverged_steps, 0) << episode;
    EXPECT_EQ(s.unresolved_steps, 0) << episode;
    EXPECT_EQ(s.contained_steps, task->horizon()) << episode;
    EXPECT_GT(s.estimator_ns, 0);
    EXPECT_GT(s.policy_ns, 0);
    EXPECT_GT(s.environment_ns, 0);
  }
}

// A shield's interventions reach the observer and the summary, and agree with its own count.
TEST(ClosedLoopTest, ShieldInterventionsAreReported) {
  const auto task = MakeTask("safe-nav", {{"horizon", "300"}}, MakeNoiseGenerator("uniform", {}));
  const auto estimator = BuiltinRegistry().Create("sm-ellipsoid", task->model());
  const auto shield =
      MakeShield(BuiltinPolicyRegistry().Create("greedy"), task->model(), {{"grid", "9"}});
  ClosedLoopEpisodeRunner runner(*task, estimator.get(), *shield, FeatureKind::kSet);
  ASSERT_EQ(runner.shield(), shield.get());
  ClosedLoopSummary summary;
  int shielded = 0;
  for (const SeenStep& s : RunAndRecord(runner, 2, 0, &summary)) shielded += s.shielded ? 1 : 0;
  EXPECT_EQ(summary.shield_interventions, shielded);
  EXPECT_EQ(summary.shield_interventions, shield->interventions());
  EXPECT_EQ(summary.shield_infeasible_steps, shield->infeasible_steps());
  EXPECT_GT(summary.shield_interventions, 0);
  EXPECT_EQ(summary.misses, 0);
}

TEST(ClosedLoopTest, RejectsPartsThatDoNotFit) {
  const auto task = MountainHike({}, "uniform");
  const auto policy = BuiltinPolicyRegistry().Create("greedy");
  // A belief feature without an estimator.
  EXPECT_THROW(ClosedLoopEpisodeRunner(*task, nullptr, *policy, FeatureKind::kSet), InputError);
  // Moments from a set-membership estimator, which has none.
  const auto sm = BuiltinRegistry().Create("sm-ellipsoid", task->model());
  EXPECT_THROW(ClosedLoopEpisodeRunner(*task, sm.get(), *policy, FeatureKind::kGaussian),
               InputError);
  // An estimator built for another model.
  const auto other = MakeTask("safe-nav", {}, MakeNoiseGenerator("uniform", {}));
  const auto wrong = BuiltinRegistry().Create("kf", other->model());
  EXPECT_THROW(ClosedLoopEpisodeRunner(*task, wrong.get(), *policy, FeatureKind::kSet),
               std::invalid_argument);
  ClosedLoopEpisodeRunner runner(*task, nullptr, *policy, FeatureKind::kObservation);
  EXPECT_THROW(runner.RunEpisode(1, -1), std::invalid_argument);
}

}  // namespace
}  // namespace bb
