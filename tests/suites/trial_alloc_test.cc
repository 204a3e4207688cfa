// The no-allocation contract of the open-loop trial loop: after the trial's set-up (the reset and
// the record's workspace), a whole step (update, the containment record against the truth,
// predict) allocates nothing, for every kind of estimator, at small and larger state dimensions.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/registry.h"
#include "bb/suites/trial.h"
#include "support/alloc_counter.h"

namespace bb {
namespace {

TEST(TrialAllocationTest, StepsWithTheirRecordsAllocateNothing) {
  for (int n : {2, 4, 20}) {
    const auto scenario = MakeScenario("random-stable", {{"state_dim", std::to_string(n)},
                                                         {"input_dim", "1"},
                                                         {"obs_dim", std::to_string(n / 2)},
                                                         {"noise_shape", "box"},
                                                         {"seed", "7"}});
    const auto noise = MakeNoiseGenerator("boundary", {});
    Rng rng = MakeRng(29, {static_cast<std::uint64_t>(n)});
    // Missing observations too (UpdateMissing), and enough steps for misses of the Kalman set.
    const Trajectory trajectory =
        Simulate(*scenario, *noise, {.steps = 60, .missing_probability = 0.2}, rng);
    for (const char* name : {"sm-ellipsoid", "kf", "ukf", "pf"}) {
      const auto estimator = BuiltinRegistry().Create(name, scenario->model());
      estimator->SetSeed(3);
      // Allocations between the observer's call for step 0 and its call for the last step: every
      // step but the first (the reset before step 0 may allocate) with its record.
      std::int64_t at_first = 0, at_last = 0;
      int steps = 0;
      ForEachStep(*estimator, trajectory, scenario->model().initial_set(),
                  [&](const StepRecord& record, const Estimator& /*estimator*/) {
                    if (record.t == 0) at_first = testing::AllocationCount();
                    at_last = testing::AllocationCount();
                    ++steps;
                  });
      EXPECT_EQ(steps, 60);
      EXPECT_EQ(at_last - at_first, 0) << name << " at n = " << n;
    }
  }
}

}  // namespace
}  // namespace bb
