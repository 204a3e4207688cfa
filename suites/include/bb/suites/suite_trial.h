// One trial of a suite's scenario entry, simulated exactly as the runner simulates it, and the
// command line that replays an estimator on it (`beliefbench estimate --scenario ... --data ...`).
// RunSuite uses SimulateSuiteTrial itself, so a replay and the run it came from cannot drift.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "bb/core/belief.h"
#include "bb/core/params.h"
#include "bb/core/random.h"
#include "bb/core/trajectory.h"
#include "bb/core/trial_records.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/estimators/registry.h"
#include "bb/suites/suite.h"
#include "bb/verify/summarize.h"

namespace bb {

// The random stream of trial `trial` of `entry`: MakeRng(seed, {StableHash("<name>/<noise>"),
// trial}), so a trial's data do not change when other entries are added, removed or reordered.
Rng SuiteTrialRng(const Suite& suite, const ScenarioEntry& entry, std::int64_t trial);

// The seed RunSuite gives to estimator `estimator_entry`'s own stream (Estimator::SetSeed) in
// that trial: keyed like the trajectory, plus the estimator entry's name.
std::uint64_t SuiteEstimatorSeed(const Suite& suite, const ScenarioEntry& entry,
                                 const EstimatorEntry& estimator_entry, std::int64_t trial);

// Trial `trial` of suite.scenarios[scenario_index] with the given scenario and noise generator
// (built from that entry): suite.steps steps, the entry's missing_probability.
Trajectory SimulateSuiteTrial(const Suite& suite, std::size_t scenario_index, std::int64_t trial,
                              const Scenario& scenario, const NoiseGenerator& noise);
// The streams of trial `trial` of scenario entry `scenario_index`, opened together (the
// trajectory's, SuiteTrialRng, and the seed of every estimator entry, SuiteEstimatorSeed): the same
// streams, seeded in about the time of one (Rng::SeedTogether), where one by one each costs a
// chain of dependent steps. RunSuite opens them once per work item.
struct SuiteTrialStreams {
  Rng trajectory;
  std::vector<std::uint64_t> estimator_seeds;  // by estimator entry
};
SuiteTrialStreams OpenSuiteTrialStreams(const Suite& suite, std::size_t scenario_index,
                                        std::int64_t trial);

// The trial whose trajectory stream `stream` is (OpenSuiteTrialStreams), with the scenario's
// inputs given (InputSchedule(scenario, suite.steps), computed once per scenario by the runner):
// the same trajectory as above.
Trajectory SimulateSuiteTrial(const Suite& suite, std::size_t scenario_index, Rng& stream,
                              const Scenario& scenario, const NoiseGenerator& noise,
                              const Mat& inputs);
// The same, building the scenario and the noise generator from the entry.
Trajectory SimulateSuiteTrial(const Suite& suite, std::size_t scenario_index, std::int64_t trial);

// What a cell's verdict is on: the guarantee the estimator's registry entry declares (what it
// promises, not what its belief says about itself) and the level, the belief's for a confidence
// set (a parameter of the estimator), 1 for a guarantee.
struct SuiteTrialClaim {
  Guarantee guarantee = Guarantee::kGuaranteed;
  double level = 1.0;
};

// RunSuite's work for estimator entry `estimator_index` in trial `trial` of scenario entry
// `scenario_index`, on that trial's trajectory (SimulateSuiteTrial) of `scenario` (built from the
// entry): the estimator created from its entry in `registry`, seeded with `estimator_seed`
// (SuiteEstimatorSeed, from OpenSuiteTrialStreams) and stepped through the trajectory from the
// model's initial set (ForEachStep, trial.h). Each step's
// record goes into `stats`, an accumulator of this trial alone (AddStep), and, for a recorded
// trial (trial < suite.record_steps), its step row into records.steps; then the trial's row
// (AsTrial) into records.trials. `stop` (may be empty) is polled every kStopPollSteps steps
// (runner.h); once it returns true, Interrupted is thrown. Exceptions of the estimator propagate.
// The benchmarks of the trial loop call it as the runner does.
SuiteTrialClaim RunSuiteTrial(const Suite& suite, std::size_t scenario_index,
                              std::size_t estimator_index, std::int64_t trial,
                              std::uint64_t estimator_seed, const Registry& registry,
                              const Scenario& scenario, const Trajectory& trajectory,
                              CellAccumulator& stats, CellRecords& records,
                              const std::function<bool()>& stop);

// What a replay command runs.
struct ReplaySpec {
  std::string scenario;  // a scenario type
  RawParams scenario_params;
  std::string data;       // the data file
  std::string estimator;  // an estimator type
  RawParams estimator_params;
  std::string out = "out.csv";
  // Plugin libraries the estimator comes from (beliefbench --plugin), repeated before the command.
  std::vector<std::string> plugins = {};
};

// "beliefbench [--plugin P ...] estimate --scenario S [--scenario-param k=v ...] --data D
// --estimator E
// [--param k=v ...] --out F", every word quoted for the POSIX shell (ShellQuote) where needed.
std::string ReplayCommand(const ReplaySpec& spec);

}  // namespace bb
