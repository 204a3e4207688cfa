// The no-allocation contract of the open-loop trial loop: after the trial's set-up (the reset and
// the record's workspace), a whole step (update, the containment record against the truth,
// predict) allocates nothing, for every kind of estimator, at small and larger state dimensions.
// And the whole trial as RunSuite runs it (its streams, the simulation, the estimator's creation,
// the steps, their aggregation and the merge into the cell) allocates as often for 400 steps as
// for 40 (up to the merge of the slow steps' timings, which the clock decides): nothing per step,
// in the simulation (noise draws, inputs) and the aggregation (the timing histogram) included, for
// every noise generator on box and ellipsoidal bounds.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/registry.h"
#include "bb/suites/suite.h"
#include "bb/suites/suite_trial.h"
#include "bb/suites/trial.h"
#include "bb/verify/summarize.h"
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

// A one-scenario suite of `steps` steps with the trial-loop estimators; trial 0 is recorded step
// by step.
Suite OneScenarioSuite(const std::string& type, const RawParams& params, const std::string& noise,
                       int steps) {
  Suite suite;
  suite.name = "alloc";
  suite.seed = 11;
  suite.trials = 4;
  suite.steps = steps;
  suite.record_steps = 1;
  ScenarioEntry entry;
  entry.name = type;
  entry.type = type;
  entry.params = params;
  entry.noise = noise;
  entry.missing_probability = 0.2;
  entry.where = "test";
  suite.scenarios = {entry};
  for (const char* name : {"sm-ellipsoid", "kf", "ukf", "pf"}) {
    suite.estimators.push_back(
        EstimatorEntry{.name = name, .type = name, .params = {}, .where = "test"});
  }
  return suite;
}

// The allocations of trial `trial` of the suite, everything RunSuite does for it: the streams, the
// trajectory, every estimator's trial and the merge of its accumulator into the cell's.
std::int64_t WholeTrialAllocations(const Suite& suite, std::int64_t trial) {
  const ScenarioEntry& entry = suite.scenarios[0];
  const auto scenario = MakeScenario(entry.type, entry.params);
  const auto noise = MakeNoiseGenerator(entry.noise, entry.noise_params);
  const Mat inputs = InputSchedule(*scenario, suite.steps);
  std::vector<CellAccumulator> cells(suite.estimators.size());
  const std::int64_t before = testing::AllocationCount();
  SuiteTrialStreams streams = OpenSuiteTrialStreams(suite, 0, trial);
  const Trajectory trajectory =
      SimulateSuiteTrial(suite, 0, streams.trajectory, *scenario, *noise, inputs);
  for (std::size_t e = 0; e < suite.estimators.size(); ++e) {
    CellAccumulator stats;
    CellRecords records;
    RunSuiteTrial(suite, 0, e, trial, streams.estimator_seeds[e], BuiltinRegistry(), *scenario,
                  trajectory, stats, records, nullptr);
    cells[e].Merge(stats);
  }
  return testing::AllocationCount() - before;
}

TEST(TrialAllocationTest, WholeTrialsAllocateNothingPerStep) {
  struct Case {
    const char* scenario;
    RawParams params;
  };
  const Case cases[] = {
      {"constant-velocity", {}},
      {"random-stable",
       {{"state_dim", "4"}, {"input_dim", "1"}, {"obs_dim", "2"}, {"noise_shape", "ellipsoid"}}},
  };
  for (const Case& c : cases) {
    for (const char* noise :
         {"uniform", "boundary", "vertex", "truncated-gaussian", "bimodal", "sinusoid", "bias"}) {
      const Suite short_suite = OneScenarioSuite(c.scenario, c.params, noise, 40);
      const Suite long_suite = OneScenarioSuite(c.scenario, c.params, noise, 400);
      for (std::int64_t trial : {0, 1}) {  // recorded, not recorded
        // A first trial on this thread may size the per-thread workspaces (the noise generators'
        // scratch vectors, the principal-axes cache); the second shows what a trial costs.
        WholeTrialAllocations(short_suite, trial);
        WholeTrialAllocations(long_suite, trial);
        const std::int64_t short_count = WholeTrialAllocations(short_suite, trial);
        const std::int64_t long_count = WholeTrialAllocations(long_suite, trial);
        // Merging a trial's timings into the cell allocates once for the steps slower than the
        // histogram's exact range (1024 ns) when there are any, which the clock decides: at most
        // one allocation per estimator. An allocation per step would be 360 more.
        const auto timing_dependent = static_cast<std::int64_t>(short_suite.estimators.size());
        EXPECT_LE(long_count, short_count + timing_dependent)
            << c.scenario << " with " << noise << " noise, trial " << trial;
        EXPECT_GE(long_count, short_count - timing_dependent)
            << c.scenario << " with " << noise << " noise, trial " << trial;
      }
    }
  }
}

}  // namespace
}  // namespace bb
