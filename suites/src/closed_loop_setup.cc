#include "bb/suites/closed_loop_setup.h"

#include <fmt/format.h>

#include <string>
#include <utility>
#include <vector>

#include "bb/core/error.h"
#include "bb/core/quote.h"
#include "bb/envs/noise.h"
#include "bb/policies/shield.h"
#include "bb/suites/closed_loop.h"

namespace bb {
std::unique_ptr<Task> MakeTaskFromEntry(const TaskEntry& entry) {
  std::shared_ptr<const NoiseGenerator> noise = InputErrorAt(entry.where + ".noise", [&] {
    return std::shared_ptr<const NoiseGenerator>(
        MakeNoiseGenerator(entry.noise, entry.noise_params, entry.where + ".noise"));
  });
  return InputErrorAt(entry.where,
                      [&] { return MakeTask(entry.type, entry.params, noise, entry.where); });
}

void CheckEstimatorEntry(const EstimatorEntry& estimator, const Registry& registry) {
  const bool baseline = estimator.type == kNoEstimator;
  // An unknown name is reported at the entry alone (the registry's own message would repeat
  // "estimator" after it), and the estimators listed include the baseline.
  if (!baseline && !registry.Contains(estimator.type)) {
    std::vector<std::string> valid = registry.names();
    valid.emplace_back(kNoEstimator);
    throw InputError(estimator.where,
                     fmt::format("unknown estimator {} (valid: {})", QuoteExcerpt(estimator.type),
                                 fmt::join(valid, ", ")));
  }
  if (baseline && !estimator.params.empty()) {
    throw InputError(estimator.where,
                     fmt::format("estimator {} (the observation baseline) takes no parameters; got "
                                 "{}",
                                 kNoEstimator, QuoteExcerpt(estimator.params.begin()->first)));
  }
}

ClosedLoopParts MakeClosedLoopParts(const Task& task, const EstimatorEntry& estimator,
                                    const PolicyEntry& policy, const Registry& registry,
                                    const PolicyRegistry& policies) {
  ClosedLoopParts parts;
  const bool baseline = estimator.type == kNoEstimator;
  CheckEstimatorEntry(estimator, registry);
  // As for the estimator, an unknown policy is reported at the entry alone.
  if (!policies.Contains(policy.type)) {
    throw InputError(policy.where,
                     fmt::format("unknown policy {} (valid: {})", QuoteExcerpt(policy.type),
                                 fmt::join(policies.names(), ", ")));
  }
  if (!baseline) {
    // The registry's messages name only the estimator; prefix the entry and the task.
    try {
      parts.estimator = registry.Create(estimator.type, task.model(), estimator.params);
    } catch (const std::exception& e) {
      throw InputError(fmt::format("{} on task {}", estimator.where, task.name()), e.what());
    }
    parts.features = FeaturesFor(registry.Info(estimator.type).belief_form);
  }

  try {
    parts.policy = policies.Create(policy.type, policy.params);
  } catch (const std::exception& e) {
    throw InputError(policy.where, e.what());
  }
  if (policy.shield) {
    if (baseline) {
      throw InputError(policy.where + ".shield",
                       fmt::format("the shield predicts from the estimator's belief set, and "
                                   "estimator {} has none",
                                   estimator.name.empty() ? estimator.type : estimator.name));
    }
    try {
      parts.policy = MakeShield(std::move(parts.policy), task.model(), policy.shield_params);
    } catch (const std::exception& e) {
      throw InputError(fmt::format("{}.shield on task {}", policy.where, task.name()), e.what());
    }
  }

  // The runner's own checks (dimensions, feature sources, the policy's objections to the task),
  // now, with the entries named.
  InputErrorAt(
      fmt::format("{} with {} on task {}", policy.where, estimator.where, task.name()), [&] {
        ClosedLoopEpisodeRunner check(task, parts.estimator.get(), *parts.policy, parts.features);
        return 0;
      });
  return parts;
}

}  // namespace bb
