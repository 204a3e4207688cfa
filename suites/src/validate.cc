#include "bb/suites/validate.h"

#include <fmt/format.h>

#include <algorithm>
#include <memory>

#include "bb/core/error.h"
#include "bb/core/quote.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/estimators/registry.h"
#include "bb/suites/closed_loop_setup.h"
#include "bb/suites/runner.h"

namespace bb {
namespace {

template <typename Info>
const Info* Find(const std::vector<Info>& infos, const std::string& name) {
  const auto it =
      std::find_if(infos.begin(), infos.end(), [&](const Info& i) { return i.name == name; });
  return it == infos.end() ? nullptr : &*it;
}

template <typename Info>
std::string Names(const std::vector<Info>& infos) {
  std::vector<std::string> names;
  names.reserve(infos.size());
  for (const Info& info : infos) names.push_back(info.name);
  return fmt::format("{}", fmt::join(names, ", "));
}

// Every cell's parts built once: the messages of MakeClosedLoopParts, naming the entries.
void ValidateClosedLoop(const Suite& suite, const Registry& registry) {
  std::vector<std::unique_ptr<Task>> tasks;
  for (const TaskEntry& t : suite.tasks) tasks.push_back(MakeTaskFromEntry(t));
  for (const ClosedLoopCellSpec& cell : ExpandClosedLoopCells(suite)) {
    MakeClosedLoopParts(*tasks[static_cast<std::size_t>(cell.task)],
                        suite.estimators[static_cast<std::size_t>(cell.estimator)],
                        suite.policies[static_cast<std::size_t>(cell.policy)], registry);
  }
}

}  // namespace

void ValidateSuite(const Suite& suite, const Registry& registry) {
  const bool closed_loop = !suite.tasks.empty();
  for (const EstimatorEntry& e : suite.estimators) {
    if (e.type == kNoEstimator) {
      if (!closed_loop) {
        throw InputError(e.where + ".type",
                         "estimator none (the raw-observation baseline) runs only in a "
                         "closed-loop suite, with tasks and policies");
      }
      if (!e.params.empty()) {
        throw InputError(e.where + ".params", "estimator none has no parameters");
      }
      continue;
    }
    if (!registry.Contains(e.type)) {
      throw InputError(e.where + ".type",
                       fmt::format("unknown estimator {} (valid: {})", QuoteExcerpt(e.type),
                                   fmt::join(registry.names(), ", ")));
    }
    ParamValues::Parse(registry.Info(e.type).params, e.params, e.where + ".params");
  }
  for (const ScenarioEntry& s : suite.scenarios) {
    const ScenarioInfo* scenario = Find(Scenarios(), s.type);
    if (scenario == nullptr) {
      throw InputError(s.where + ".type", fmt::format("unknown scenario {} (valid: {})",
                                                      QuoteExcerpt(s.type), Names(Scenarios())));
    }
    ParamValues::Parse(scenario->params, s.params, s.where + ".params");
    const NoiseGeneratorInfo* noise = Find(NoiseGenerators(), s.noise);
    if (noise == nullptr) {
      throw InputError(s.where + ".noise",
                       fmt::format("unknown noise generator {} (valid: {})", QuoteExcerpt(s.noise),
                                   Names(NoiseGenerators())));
    }
    ParamValues::Parse(noise->params, s.noise_params, s.where + ".noise.params");

    const std::unique_ptr<Scenario> built =
        InputErrorAt(s.where, [&] { return MakeScenario(s.type, s.params, s.where); });
    InputErrorAt(s.where + ".noise",
                 [&] { return MakeNoiseGenerator(s.noise, s.noise_params, s.where); });
    for (const EstimatorEntry& e : suite.estimators) {
      // The registry's own InputError names only the estimator ("estimator sm-sdp: needs a
      // linear model"), so unlike the scenario's it is prefixed with both suite entries.
      const std::string where =
          fmt::format("{} on {}", e.where, s.where.substr(s.where.rfind(' ') + 1));
      try {
        registry.Create(e.type, built->model(), e.params);
      } catch (const std::exception& error) {
        // Once, whether the factory raised an InputError or rejected the combination otherwise.
        throw InputError(where, error.what());
      }
    }
  }
  if (closed_loop) ValidateClosedLoop(suite, registry);
}

}  // namespace bb
