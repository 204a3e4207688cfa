// The no-allocation contract of the closed-loop episode: after an episode's resets, its steps
// (estimator update and predict, features, policy, task step, observer call) allocate nothing;
// only the containment check of each step's record does.
#include <gtest/gtest.h>

#include <cstdint>
#include <iostream>
#include <string>

#include "bb/envs/noise.h"
#include "bb/envs/task.h"
#include "bb/estimators/registry.h"
#include "bb/policies/registry.h"
#include "bb/policies/shield.h"
#include "bb/suites/closed_loop.h"
#include "bb/verify/step_record.h"
#include "support/alloc_counter.h"

namespace bb {
namespace {

// Allocations between the observer's call at step 0 and its call at the last step, less those of
// the containment records: every step but the first lies in between (the resets before step 0 may
// allocate). The containment check (core/containment.h) allocates temporaries per call, so the
// observer takes each step's record again, on the same belief and truth, and counts what that
// costs: the runner's own record costs the same, and both are subtracted.
std::int64_t AllocationsAfterFirstStep(ClosedLoopEpisodeRunner& runner, std::uint64_t seed,
                                       int episode, std::int64_t* record_allocations) {
  std::int64_t at_first = 0, at_last = 0, records = 0;
  runner.RunEpisode(seed, episode, [&](const ClosedLoopStep& step) {
    if (step.t == 0) {
      at_first = testing::AllocationCount();
      return;
    }
    if (step.belief != nullptr) {
      testing::AllocationScope scope;
      const StepRecord again = MakeRecord(*step.belief, step.state, step.record->status, 0, step.t);
      records += scope.count();
      EXPECT_EQ(again.contained, step.record->contained);
    }
    at_last = testing::AllocationCount();
  });
  *record_allocations = records;
  return at_last - at_first - 2 * records;
}

TEST(ClosedLoopAllocationTest, StepsAllocateNothing) {
  struct Case {
    const char* task;
    const char* estimator;  // "" for none
    const char* policy;
    FeatureKind features;
    bool shield;
  };
  for (const Case& c : {Case{"mountain-hike", "sm-ellipsoid", "greedy", FeatureKind::kSet, false},
                        Case{"mountain-hike", "kf", "random", FeatureKind::kGaussian, false},
                        Case{"mountain-hike", "", "greedy", FeatureKind::kObservation, false},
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
      std::int64_t records = 0;
      EXPECT_EQ(AllocationsAfterFirstStep(runner, 1, episode, &records), 0)
          << c.task << " " << c.estimator << " " << c.policy;
      if (episode == 0) {
        std::cout << c.task << " " << c.estimator << " " << c.policy << ": containment records "
                  << records << " allocations in 59 steps\n";
      }
    }
  }
}

}  // namespace
}  // namespace bb
