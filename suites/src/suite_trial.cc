#include "bb/suites/suite_trial.h"

#include <fmt/format.h>

#include <vector>

#include "bb/envs/simulate.h"
#include "bb/reports/shell_quote.h"

namespace bb {

Rng SuiteTrialRng(const Suite& suite, const ScenarioEntry& entry, std::int64_t trial) {
  return MakeRng(suite.seed, {StableHash(fmt::format("{}/{}", entry.name, entry.noise)),
                              static_cast<std::uint64_t>(trial)});
}

std::uint64_t SuiteEstimatorSeed(const Suite& suite, const ScenarioEntry& entry,
                                 const EstimatorEntry& estimator_entry, std::int64_t trial) {
  return MakeRng(
      suite.seed,
      {StableHash(fmt::format("{}/{}/{}", entry.name, entry.noise, estimator_entry.name)),
       static_cast<std::uint64_t>(trial)})();
}

Trajectory SimulateSuiteTrial(const Suite& suite, std::size_t scenario_index, std::int64_t trial,
                              const Scenario& scenario, const NoiseGenerator& noise) {
  const ScenarioEntry& entry = suite.scenarios.at(scenario_index);
  Rng rng = SuiteTrialRng(suite, entry, trial);
  return Simulate(scenario, noise,
                  {.steps = suite.steps, .missing_probability = entry.missing_probability}, rng);
}

Trajectory SimulateSuiteTrial(const Suite& suite, std::size_t scenario_index, std::int64_t trial) {
  const ScenarioEntry& entry = suite.scenarios.at(scenario_index);
  const std::unique_ptr<Scenario> scenario = MakeScenario(entry.type, entry.params, entry.where);
  const std::unique_ptr<NoiseGenerator> noise =
      MakeNoiseGenerator(entry.noise, entry.noise_params, entry.where);
  return SimulateSuiteTrial(suite, scenario_index, trial, *scenario, *noise);
}

std::string ReplayCommand(const ReplaySpec& spec) {
  std::vector<std::string> words = {"beliefbench", "estimate", "--scenario", spec.scenario};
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
