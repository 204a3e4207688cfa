// Building closed-loop parts from entries, and the cell statistics over episodes.
#include "bb/suites/closed_loop_setup.h"

#include <gtest/gtest.h>

#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <string>

#include "bb/core/error.h"
#include "bb/suites/closed_loop_stats.h"

namespace bb {
namespace {

TaskEntry Entry(const std::string& type, RawParams params = {},
                const std::string& noise = "uniform") {
  TaskEntry entry;
  entry.name = entry.type = type;
  entry.params = std::move(params);
  entry.noise = noise;
  entry.where = "s.yaml: tasks[0]";
  return entry;
}

EstimatorEntry Estimator(const std::string& type) {
  EstimatorEntry entry;
  entry.name = entry.type = type;
  entry.where = "s.yaml: estimators[0]";
  return entry;
}

PolicyEntry Policy(const std::string& type, bool shield = false) {
  PolicyEntry entry;
  entry.name = entry.type = type;
  entry.shield = shield;
  entry.where = "s.yaml: policies[0]";
  return entry;
}

CellLabels Labels(const std::string& task) {
  CellLabels labels;
  labels.scenario = task;
  return labels;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(ClosedLoopSetupTest, FeatureMapFollowsTheBeliefForm) {
  const auto task = MakeTaskFromEntry(Entry("safe-nav"));
  const struct {
    const char* estimator;
    FeatureKind features;
  } cases[] = {{"sm-ellipsoid", FeatureKind::kSet}, {"sbm", FeatureKind::kSet},
               {"kf", FeatureKind::kGaussian},      {"ukf", FeatureKind::kGaussian},
               {"pf", FeatureKind::kParticle},      {"none", FeatureKind::kObservation}};
  for (const auto& c : cases) {
    const ClosedLoopParts parts =
        MakeClosedLoopParts(*task, Estimator(c.estimator), Policy("greedy"));
    EXPECT_EQ(parts.features, c.features) << c.estimator;
    EXPECT_EQ(parts.estimator == nullptr, std::string(c.estimator) == "none") << c.estimator;
  }
}

// Every registered estimator's declared form agrees with what its belief publishes.
TEST(ClosedLoopSetupTest, DeclaredBeliefFormMatchesThePublishedMoments) {
  const auto task = MakeTaskFromEntry(Entry("mountain-hike"));
  for (const std::string& name : BuiltinRegistry().names()) {
    const auto estimator = BuiltinRegistry().Create(name, task->model());
    const bool moments = BuiltinRegistry().Info(name).belief_form != BeliefForm::kSet;
    EXPECT_EQ(estimator->belief().has_moments, moments) << name;
  }
}

TEST(ClosedLoopSetupTest, ShieldWrapsThePolicyBehindASetBelief) {
  const auto task = MakeTaskFromEntry(Entry("safe-nav"));
  const ClosedLoopParts parts =
      MakeClosedLoopParts(*task, Estimator("sm-ellipsoid"), Policy("greedy", true));
  EXPECT_EQ(parts.policy->name(), "shield");
}

TEST(ClosedLoopSetupTest, BadCombinationsNameTheEntry) {
  const auto task = MakeTaskFromEntry(Entry("safe-nav"));
  EXPECT_EQ(ErrorOf([&] { MakeClosedLoopParts(*task, Estimator("none"), Policy("greedy", true)); }),
            "s.yaml: policies[0].shield: the shield predicts from the estimator's belief set, and "
            "estimator none has none");
  // A known estimator that refuses its parameters (or the task's model) names the task too.
  EstimatorEntry bad_param = Estimator("kf");
  bad_param.params = {{"confidence", "2"}};
  EXPECT_NE(ErrorOf([&] {
              MakeClosedLoopParts(*task, bad_param, Policy("greedy"));
            }).find("s.yaml: estimators[0] on task safe-nav: estimator kf: confidence"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              MakeClosedLoopParts(*task, Estimator("kf"), Policy("nope"));
            }).find("s.yaml: policies[0]: "),
            std::string::npos);
  // An unknown name is reported at the entry once, and the baseline is among the estimators.
  EXPECT_EQ(ErrorOf([&] { MakeClosedLoopParts(*task, Estimator("kff"), Policy("greedy")); }),
            "s.yaml: estimators[0]: unknown estimator 'kff' (valid: ekf, kf, pf, sbm, "
            "sm-box, sm-ellipsoid, sm-sdp, ukf, none)");
  EXPECT_EQ(ErrorOf([&] { MakeClosedLoopParts(*task, Estimator("kf"), Policy("gredy")); }),
            "s.yaml: policies[0]: unknown policy 'gredy' (valid: file, greedy, oracle, random)");
  EstimatorEntry none = Estimator("none");
  none.params = {{"confidence", "0.9"}};
  EXPECT_EQ(ErrorOf([&] { MakeClosedLoopParts(*task, none, Policy("greedy")); }),
            "s.yaml: estimators[0]: estimator none (the observation baseline) takes no "
            "parameters; got 'confidence'");
  EXPECT_NE(ErrorOf([&] { MakeTaskFromEntry(Entry("nope")); }).find("s.yaml: tasks[0]"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              MakeTaskFromEntry(Entry("safe-nav", {{"flicker", "1.5"}}));
            }).find("flicker"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              MakeTaskFromEntry(Entry("safe-nav", {}, "nope"));
            }).find("s.yaml: tasks[0].noise"),
            std::string::npos);
}

ClosedLoopSummary Episode(double total_reward, double cost, int steps) {
  ClosedLoopSummary s;
  s.steps = steps;
  s.total_reward = total_reward;
  s.total_cost = cost;
  s.violated = cost > 0;
  s.violation_steps = static_cast<std::int64_t>(cost);
  s.environment_ns = 10 * static_cast<std::int64_t>(steps);
  return s;
}

// Returns 1, 2, 3, 4: mean 2.5, sample variance 5/3, interval 2.5 -+ t(3, 0.975) sqrt(5/3) / 2.
TEST(ClosedLoopStatsTest, ReturnMeanStdAndStudentInterval) {
  ClosedLoopAccumulator acc;
  for (int k = 1; k <= 4; ++k) acc.AddEpisode(Episode(k, k == 2 ? 3 : 0, 5), CellAccumulator());
  const ClosedLoopCellSummary s = acc.Finish(Labels("safe-nav"), "greedy", false);
  const double half =
      boost::math::quantile(boost::math::students_t(3), 0.975) * std::sqrt(5.0 / 3.0) / 2.0;
  EXPECT_NEAR(half, 3.182446305284263 * std::sqrt(5.0 / 3.0) / 2.0, 1e-12);
  EXPECT_EQ(s.episodes, 4);
  EXPECT_EQ(s.steps, 20);
  EXPECT_DOUBLE_EQ(s.return_mean, 2.5);
  EXPECT_NEAR(s.return_std, std::sqrt(5.0 / 3.0), 1e-14);
  EXPECT_NEAR(s.return_ci_low, 2.5 - half, 1e-12);
  EXPECT_NEAR(s.return_ci_high, 2.5 + half, 1e-12);
  EXPECT_DOUBLE_EQ(s.cost_mean, 0.75);
  EXPECT_EQ(s.violation_episodes, 1);
  EXPECT_EQ(s.violation_steps, 3);
  EXPECT_DOUBLE_EQ(s.environment_ns, 10.0);
}

TEST(ClosedLoopStatsTest, OneEpisodeHasADegenerateInterval) {
  ClosedLoopAccumulator acc;
  acc.AddEpisode(Episode(-3, 0, 1), CellAccumulator());
  const ClosedLoopCellSummary s = acc.Finish({}, "random", false);
  EXPECT_EQ(s.return_std, 0);
  EXPECT_EQ(s.return_ci_low, -3);
  EXPECT_EQ(s.return_ci_high, -3);
}

// The runner merges one-episode accumulators block by block; the result must not depend on how
// the episodes were grouped.
TEST(ClosedLoopStatsTest, MergingInEpisodeOrderIsBitIdentical) {
  ClosedLoopAccumulator sequential, left, right, merged;
  for (int k = 0; k < 37; ++k) {
    const ClosedLoopSummary e = Episode(std::sin(k) * 1e3 + 0.1 * k, k % 3, 7);
    sequential.AddEpisode(e, CellAccumulator());
    ClosedLoopAccumulator one;
    one.AddEpisode(e, CellAccumulator());
    merged.Merge(one);
  }
  const ClosedLoopCellSummary a = sequential.Finish({}, "p", false);
  const ClosedLoopCellSummary b = merged.Finish({}, "p", false);
  EXPECT_EQ(a.return_mean, b.return_mean);
  EXPECT_EQ(a.return_std, b.return_std);
  EXPECT_EQ(a.cost_mean, b.cost_mean);
}

TEST(ClosedLoopStatsTest, RunAccumulatedEpisodeCountsContainmentAlongTheLoop) {
  const auto task = MakeTaskFromEntry(Entry("mountain-hike", {{"horizon", "20"}}, "boundary"));
  const ClosedLoopParts parts =
      MakeClosedLoopParts(*task, Estimator("sm-ellipsoid"), Policy("greedy"));
  ClosedLoopEpisodeRunner runner(*task, parts.estimator.get(), *parts.policy, parts.features);
  int seen = 0;
  const ClosedLoopAccumulator acc =
      RunAccumulatedEpisode(runner, 5, 0, [&](const ClosedLoopStep&) { ++seen; });
  const ClosedLoopCellSummary s = acc.Finish(Labels("mountain-hike"), "greedy", true);
  EXPECT_EQ(seen, 20);
  EXPECT_EQ(s.containment.steps, 20);
  EXPECT_EQ(s.containment.misses, 0);
  EXPECT_TRUE(s.containment.guarantee_held);
}

}  // namespace
}  // namespace bb
