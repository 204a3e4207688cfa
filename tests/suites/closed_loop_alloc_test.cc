// The no-allocation contract of the closed-loop episode: after an episode's resets, its steps
// (estimator update and predict, the containment record, features, policy, task step, observer
// call) allocate nothing.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "bb/envs/noise.h"
#include "bb/envs/task.h"
#include "bb/estimators/registry.h"
#include "bb/policies/registry.h"
#include "bb/policies/shield.h"
#include "bb/suites/closed_loop.h"
#include "support/alloc_counter.h"

namespace bb {
namespace {

// Allocations between the observer's call at step 0 and its call at the last step: every step but
// the first lies in between (the resets before step 0 may allocate).
std::int64_t AllocationsAfterFirstStep(ClosedLoopEpisodeRunner& runner, std::uint64_t seed,
                                       int episode) {
  std::int64_t at_first = 0, at_last = 0;
  runner.RunEpisode(seed, episode, [&](const ClosedLoopStep& step) {
    if (step.t == 0) at_first = testing::AllocationCount();
    at_last = testing::AllocationCount();
  });
  return at_last - at_first;
}

TEST(ClosedLoopAllocationTest, StepsAllocateNothing) {
  struct Case {
    const char* task;
    const char* estimator;  // "" for none
    const char* policy;
    FeatureKind features;
    bool shield;
  };
  for (const Case& c :
       {Case{"mountain-hike", "sm-ellipsoid", "greedy", FeatureKind::kSet, false},
        Case{"mountain-hike", "kf", "random", FeatureKind::kGaussian, false},
        Case{"mountain-hike", "", "greedy", FeatureKind::kObservation, false},
        // The raw observation behind an estimator: the distractor stream is
        // opened by the first observed step's draw, inside the loop.
        Case{"mountain-hike", "sm-ellipsoid", "random", FeatureKind::kObservation, false},
        Case{"safe-nav", "sm-ellipsoid", "greedy", FeatureKind::kSet, true}}) {
    const auto task = MakeTask(c.task, {{"flicker", "0.2"}, {"horizon", "60"}},
                               MakeNoiseGenerator("uniform", {}));
    const auto estimator = std::string(c.estimator).empty()
                               ? nullptr
                               : BuiltinRegistry().Create(c.estimator, task->model());
    std::unique_ptr<Policy> policy = BuiltinPolicyRegistry().Create(c.policy);
    if (c.shield) policy = MakeShield(std::move(policy), task->model(), {{"grid", "5"}});
    ClosedLoopEpisodeRunner runner(*task, estimator.get(), *policy, c.features);
    for (int episode = 0; episode < 2; ++episode) {
      EXPECT_EQ(AllocationsAfterFirstStep(runner, 1, episode), 0)
          << c.task << " " << c.estimator << " " << c.policy;
    }
  }
}

}  // namespace
}  // namespace bb
