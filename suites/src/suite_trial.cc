#include "bb/suites/suite_trial.h"

#include <fmt/format.h>

#include <vector>

#include "bb/envs/simulate.h"
#include "bb/reports/shell_quote.h"
#include "bb/suites/interrupted.h"
#include "bb/suites/runner.h"
#include "bb/suites/trial.h"

namespace bb {

namespace {

// An estimator entry's stream in a trial: keyed like the trajectory's, plus the entry's name.
Rng EstimatorStream(const Suite& suite, const ScenarioEntry& entry,
                    const EstimatorEntry& estimator_entry, std::int64_t trial) {
  return MakeRng(
      suite.seed,
      {StableHash(fmt::format("{}/{}/{}", entry.name, entry.noise, estimator_entry.name)),
       static_cast<std::uint64_t>(trial)});
}

}  // namespace

Rng SuiteTrialRng(const Suite& suite, const ScenarioEntry& entry, std::int64_t trial) {
  return MakeRng(suite.seed, {StableHash(fmt::format("{}/{}", entry.name, entry.noise)),
                              static_cast<std::uint64_t>(trial)});
}

std::uint64_t SuiteEstimatorSeed(const Suite& suite, const ScenarioEntry& entry,
                                 const EstimatorEntry& estimator_entry, std::int64_t trial) {
  return EstimatorStream(suite, entry, estimator_entry, trial)();
}

Trajectory SimulateSuiteTrial(const Suite& suite, std::size_t scenario_index, std::int64_t trial,
                              const Scenario& scenario, const NoiseGenerator& noise) {
  const ScenarioEntry& entry = suite.scenarios.at(scenario_index);
  Rng rng = SuiteTrialRng(suite, entry, trial);
  return Simulate(scenario, noise,
                  {.steps = suite.steps, .missing_probability = entry.missing_probability}, rng);
}

SuiteTrialStreams OpenSuiteTrialStreams(const Suite& suite, std::size_t scenario_index,
                                        std::int64_t trial) {
  const ScenarioEntry& entry = suite.scenarios.at(scenario_index);
  SuiteTrialStreams streams{SuiteTrialRng(suite, entry, trial), {}};
  std::vector<Rng> estimator_streams;
  estimator_streams.reserve(suite.estimators.size());
  for (const EstimatorEntry& estimator_entry : suite.estimators) {
    estimator_streams.push_back(EstimatorStream(suite, entry, estimator_entry, trial));
  }
  std::vector<Rng*> engines = {&streams.trajectory};
  for (Rng& stream : estimator_streams) engines.push_back(&stream);
  Rng::SeedTogether(engines);
  streams.estimator_seeds.reserve(estimator_streams.size());
  for (Rng& stream : estimator_streams) streams.estimator_seeds.push_back(stream());
  return streams;
}

Trajectory SimulateSuiteTrial(const Suite& suite, std::size_t scenario_index, Rng& stream,
                              const Scenario& scenario, const NoiseGenerator& noise,
                              const Mat& inputs) {
  const ScenarioEntry& entry = suite.scenarios.at(scenario_index);
  return Simulate(scenario, noise,
                  {.steps = suite.steps, .missing_probability = entry.missing_probability}, stream,
                  inputs);
}

Trajectory SimulateSuiteTrial(const Suite& suite, std::size_t scenario_index, std::int64_t trial) {
  const ScenarioEntry& entry = suite.scenarios.at(scenario_index);
  const std::unique_ptr<Scenario> scenario = MakeScenario(entry.type, entry.params, entry.where);
  const std::unique_ptr<NoiseGenerator> noise =
      MakeNoiseGenerator(entry.noise, entry.noise_params, entry.where);
  return SimulateSuiteTrial(suite, scenario_index, trial, *scenario, *noise);
}

SuiteTrialClaim RunSuiteTrial(const Suite& suite, std::size_t scenario_index,
                              std::size_t estimator_index, std::int64_t trial,
                              std::uint64_t estimator_seed, const Registry& registry,
                              const Scenario& scenario, const Trajectory& trajectory,
                              CellAccumulator& stats, CellRecords& records,
                              const std::function<bool()>& stop) {
  // The scenario comes built from the caller's cache; its index is still checked against the suite.
  static_cast<void>(suite.scenarios.at(scenario_index));
  const EstimatorEntry& estimator_entry = suite.estimators.at(estimator_index);
  const std::unique_ptr<Estimator> estimator =
      registry.Create(estimator_entry.type, scenario.model(), estimator_entry.params);
  // The estimator's own stream (pf) is keyed like the trajectory's, plus the entry's name: the
  // same for any thread count, and independent of the other entries.
  estimator->SetSeed(estimator_seed);
  // Each record goes straight into the trial's accumulator (and, for a recorded trial, into its
  // step rows): memory independent of the number of steps otherwise.
  stats.ReserveSteps(suite.steps);
  const bool record_steps = trial < suite.record_steps;
  if (record_steps) {
    records.steps.reserve(records.steps.size() + static_cast<std::size_t>(suite.steps));
  }
  ForEachStep(*estimator, trajectory, scenario.model().initial_set(),
              [&](const StepRecord& record, const Estimator&) {
                stats.AddStep(record);
                if (record_steps) records.steps.push_back(MakeStepFigures(record, trial));
                if ((record.t + 1) % kStopPollSteps == 0 && stop && stop()) throw Interrupted();
              });
  records.trials.push_back(stats.AsTrial(trial));
  SuiteTrialClaim claim;
  claim.guarantee = registry.Info(estimator_entry.type).guarantee;
  claim.level = claim.guarantee == Guarantee::kGuaranteed ? 1.0 : estimator->belief().level;
  return claim;
}

std::string ReplayCommand(const ReplaySpec& spec) {
  std::vector<std::string> words = {"beliefbench"};
  for (const std::string& plugin : spec.plugins) words.insert(words.end(), {"--plugin", plugin});
  words.insert(words.end(), {"estimate", "--scenario", spec.scenario});
  for (const auto& [name, value] : spec.scenario_params) {
    words.insert(words.end(), {"--scenario-param", fmt::format("{}={}", name, value)});
  }
  words.insert(words.end(), {"--data", spec.data, "--estimator", spec.estimator});
  for (const auto& [name, value] : spec.estimator_params) {
    words.insert(words.end(), {"--param", fmt::format("{}={}", name, value)});
  }
  words.insert(words.end(), {"--out", spec.out});
  return ShellCommand(words);
}

}  // namespace bb
