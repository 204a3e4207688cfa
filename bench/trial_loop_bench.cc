// The cost of the open-loop trial loop (`beliefbench run`) against the estimator it drives, on the
// default suite's constant-velocity cells (suites/default.yaml: uniform, boundary, vertex and
// truncated-gaussian noise, one observation in ten missing, 200 steps, its seed) with
// sm-ellipsoid (n = 4), on one thread. Names, parsed by main.cc for its targets:
//   trial-loop/constant-velocity/sm-ellipsoid/whole      a whole trial as RunSuite runs it
//   trial-loop/constant-velocity/sm-ellipsoid/simulate   SimulateSuiteTrial: the trajectory
//   trial-loop/constant-velocity/sm-ellipsoid/setup      creating and seeding the estimator
//   trial-loop/constant-velocity/sm-ellipsoid/estimator  Reset, then Update + Predict per step
//   trial-loop/constant-velocity/sm-ellipsoid/check      the record: containment, distance, trace
//   trial-loop/constant-velocity/sm-ellipsoid/aggregate  the record into the trial's accumulator,
//                                                        the trial's row, the merge into the cell
//   trial-loop/constant-velocity/sm-ellipsoid/timing     the clock readings of a step (StepClock)
// One benchmark iteration is one step: a trial is a batch of 200 iterations, so the per-trial
// work (streams, allocation of the trajectory, the estimator's creation and reset, the merge) is
// part of the step. `whole` calls the library's own trial functions (SimulateSuiteTrial,
// RunSuiteTrial, CellAccumulator::Merge: what RunSuite calls per work item); each other benchmark
// runs one piece of it on the same trials (the same trajectories, beliefs and records), so the
// pieces add up to the whole but for the loop's glue. The trials cycled are ones the suite does not
// record step by step (trial >= record_steps), as almost every trial of a run is.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "bb/core/containment.h"
#include "bb/core/step_clock.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/registry.h"
#include "bb/estimators/step_loop.h"
#include "bb/suites/suite_file.h"
#include "bb/suites/suite_trial.h"
#include "bb/verify/step_record.h"
#include "bb/verify/summarize.h"

namespace bb {
namespace {

// Trials cycled per cell: enough that the figures do not hang on one trajectory, few enough that
// the precomputed beliefs and records stay in cache, as the loop's own data do.
constexpr int kTrialsPerCell = 4;
// The first trial cycled: past the suite's recorded trials.
constexpr std::int64_t kFirstTrial = 100;

// One trial of one cell: its trajectory, the estimator's beliefs along it and their records.
struct TrialData {
  std::size_t scenario_index = 0;
  std::int64_t trial = 0;
  Trajectory trajectory;
  std::vector<Belief> beliefs;  // after the update at t
  std::vector<StepStatus> statuses;
  std::vector<StepRecord> records;
};

struct LoopFixture {
  Suite suite;
  std::size_t estimator_index = 0;
  std::vector<std::unique_ptr<Scenario>> scenarios;  // by scenario index (cv entries only)
  std::vector<std::unique_ptr<NoiseGenerator>> noises;
  std::vector<Mat> inputs;             // the scenarios' input schedules, as the runner keeps them
  std::vector<TrialData> trials;       // cell-major
  std::vector<CellAccumulator> cells;  // by scenario index
};

LoopFixture MakeLoopFixture() {
  LoopFixture f;
  f.suite = ReadSuiteFile(BB_SOURCE_DIR "/suites/default.yaml");
  bool found = false;
  for (std::size_t e = 0; e < f.suite.estimators.size(); ++e) {
    if (f.suite.estimators[e].type == "sm-ellipsoid") {
      f.estimator_index = e;
      found = true;
      break;
    }
  }
  if (!found) throw std::runtime_error("suites/default.yaml has no sm-ellipsoid entry");
  const std::size_t count = f.suite.scenarios.size();
  f.scenarios.resize(count);
  f.noises.resize(count);
  f.inputs.resize(count);
  f.cells.resize(count);
  const EstimatorEntry& est = f.suite.estimators[f.estimator_index];
  for (std::size_t s = 0; s < count; ++s) {
    const ScenarioEntry& entry = f.suite.scenarios[s];
    if (entry.type != "constant-velocity") continue;
    f.scenarios[s] = MakeScenario(entry.type, entry.params, entry.where);
    f.noises[s] = MakeNoiseGenerator(entry.noise, entry.noise_params, entry.where);
    f.inputs[s] = InputSchedule(*f.scenarios[s], f.suite.steps);
    const Scenario& scenario = *f.scenarios[s];
    for (int k = 0; k < kTrialsPerCell; ++k) {
      TrialData d;
      d.scenario_index = s;
      d.trial = kFirstTrial + k;
      d.trajectory = SimulateSuiteTrial(f.suite, s, d.trial, scenario, *f.noises[s]);
      const auto estimator = BuiltinRegistry().Create(est.type, scenario.model(), est.params);
      estimator->SetSeed(SuiteEstimatorSeed(f.suite, entry, est, d.trial));
      estimator->Reset(scenario.model().initial_set());
      ContainmentChecker checker(scenario.model().state_dim());
      StepStatus predict_status = StepStatus::kOk;
      StepThrough(*estimator, d.trajectory, [&](StepPhase phase, int t, StepStatus status) {
        if (phase == StepPhase::kPredict) {
          predict_status = status;
          return true;
        }
        const StepStatus worst = Worst(predict_status, status);
        d.beliefs.push_back(estimator->belief());
        d.statuses.push_back(worst);
        d.records.push_back(
            MakeRecord(estimator->belief(), d.trajectory.states.col(t), worst, 500, t, checker));
        return true;
      });
      f.trials.push_back(std::move(d));
    }
  }
  if (f.trials.empty()) throw std::runtime_error("suites/default.yaml has no constant-velocity");
  return f;
}

// The benchmark loop over the fixture's trials, one trial per batch of suite.steps iterations.
template <typename PerTrial>
void ForEachTrial(benchmark::State& state, LoopFixture& f, PerTrial&& per_trial) {
  std::size_t next = 0;
  while (state.KeepRunningBatch(f.suite.steps)) {
    per_trial(f.trials[next]);
    next = (next + 1) % f.trials.size();
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_Whole(benchmark::State& state) {
  LoopFixture f = MakeLoopFixture();
  ForEachTrial(state, f, [&](const TrialData& d) {
    const std::size_t s = d.scenario_index;
    SuiteTrialStreams streams = OpenSuiteTrialStreams(f.suite, s, d.trial);
    const Trajectory trajectory = SimulateSuiteTrial(f.suite, s, streams.trajectory,
                                                     *f.scenarios[s], *f.noises[s], f.inputs[s]);
    CellAccumulator stats;
    CellRecords records;
    const SuiteTrialClaim claim = RunSuiteTrial(
        f.suite, s, f.estimator_index, d.trial, streams.estimator_seeds[f.estimator_index],
        BuiltinRegistry(), *f.scenarios[s], trajectory, stats, records, nullptr);
    benchmark::DoNotOptimize(claim.level);
    f.cells[s].Merge(stats);
  });
}

void BM_Simulate(benchmark::State& state) {
  LoopFixture f = MakeLoopFixture();
  ForEachTrial(state, f, [&](const TrialData& d) {
    const std::size_t s = d.scenario_index;
    // The trial's streams (the trajectory's and the estimator seeds, opened together) are part
    // of the simulation; the estimator's creation and seeding are the setup's.
    SuiteTrialStreams streams = OpenSuiteTrialStreams(f.suite, s, d.trial);
    const Trajectory trajectory = SimulateSuiteTrial(f.suite, s, streams.trajectory,
                                                     *f.scenarios[s], *f.noises[s], f.inputs[s]);
    benchmark::DoNotOptimize(trajectory.states.data());
  });
}

void BM_Setup(benchmark::State& state) {
  LoopFixture f = MakeLoopFixture();
  const EstimatorEntry& est = f.suite.estimators[f.estimator_index];
  ForEachTrial(state, f, [&](const TrialData& d) {
    const std::size_t s = d.scenario_index;
    const auto estimator = BuiltinRegistry().Create(est.type, f.scenarios[s]->model(), est.params);
    estimator->SetSeed(static_cast<std::uint64_t>(d.trial));
    benchmark::DoNotOptimize(estimator.get());
  });
}

void BM_Estimator(benchmark::State& state) {
  LoopFixture f = MakeLoopFixture();
  const EstimatorEntry& est = f.suite.estimators[f.estimator_index];
  std::vector<std::unique_ptr<Estimator>> estimators(f.scenarios.size());
  for (std::size_t s = 0; s < f.scenarios.size(); ++s) {
    if (f.scenarios[s]) {
      estimators[s] = BuiltinRegistry().Create(est.type, f.scenarios[s]->model(), est.params);
    }
  }
  ForEachTrial(state, f, [&](const TrialData& d) {
    Estimator& estimator = *estimators[d.scenario_index];
    estimator.Reset(f.scenarios[d.scenario_index]->model().initial_set());
    StepThrough(estimator, d.trajectory, [](StepPhase, int, StepStatus) { return true; });
    benchmark::DoNotOptimize(estimator.belief().set.shape().data());
  });
}

void BM_Check(benchmark::State& state) {
  LoopFixture f = MakeLoopFixture();
  ContainmentChecker checker(4);
  ForEachTrial(state, f, [&](const TrialData& d) {
    for (int t = 0; t < static_cast<int>(d.beliefs.size()); ++t) {
      const auto i = static_cast<std::size_t>(t);
      const StepRecord record =
          MakeRecord(d.beliefs[i], d.trajectory.states.col(t), d.statuses[i], 500, t, checker);
      benchmark::DoNotOptimize(record);
    }
  });
}

void BM_Aggregate(benchmark::State& state) {
  LoopFixture f = MakeLoopFixture();
  ForEachTrial(state, f, [&](const TrialData& d) {
    CellAccumulator stats;
    CellRecords records;
    for (const StepRecord& record : d.records) stats.AddStep(record);
    records.trials.push_back(stats.AsTrial(d.trial));
    benchmark::DoNotOptimize(records.trials.data());
    f.cells[d.scenario_index].Merge(stats);
  });
}

void BM_Timing(benchmark::State& state) {
  LoopFixture f = MakeLoopFixture();
  // What the trial loop does to time a step (ForEachStep in suites/src/trial.cc): two readings
  // and one conversion.
  ForEachTrial(state, f, [&](const TrialData& d) {
    for (std::size_t t = 0; t < d.records.size(); ++t) {
      const StepClock::Reading start = StepClock::Now();
      benchmark::DoNotOptimize(StepClock::Nanoseconds(start, StepClock::Now()));
    }
  });
}

BENCHMARK(BM_Whole)->Name("trial-loop/constant-velocity/sm-ellipsoid/whole");
BENCHMARK(BM_Simulate)->Name("trial-loop/constant-velocity/sm-ellipsoid/simulate");
BENCHMARK(BM_Setup)->Name("trial-loop/constant-velocity/sm-ellipsoid/setup");
BENCHMARK(BM_Estimator)->Name("trial-loop/constant-velocity/sm-ellipsoid/estimator");
BENCHMARK(BM_Check)->Name("trial-loop/constant-velocity/sm-ellipsoid/check");
BENCHMARK(BM_Aggregate)->Name("trial-loop/constant-velocity/sm-ellipsoid/aggregate");
BENCHMARK(BM_Timing)->Name("trial-loop/constant-velocity/sm-ellipsoid/timing");

}  // namespace
}  // namespace bb
