// A test plugin that reuses the host's built-ins through the registries it receives:
// "plugin-sm-ellipsoid" makes a built-in sm-ellipsoid at run time, "plugin-random" a built-in
// random policy. The CLI tests load it into every command that takes an estimator or a policy.
#include <memory>

#include "bb/estimators/plugin.h"
#include "bb/estimators/registry.h"
#include "bb/policies/registry.h"

namespace {

// The validated values (defaults filled in) as text again, for the built-in's own validation.
bb::RawParams Raw(const bb::ParamValues& params) {
  return bb::RawParams(params.values().begin(), params.values().end());
}

void RegisterAliases(bb::PluginContext& context) {
  bb::Registry& estimators = context.estimators;
  const bb::EstimatorInfo& base = estimators.Info("sm-ellipsoid");
  estimators.Add({
      .name = "plugin-sm-ellipsoid",
      .description = "test plugin: the host's sm-ellipsoid, made by name at run time",
      .guarantee = base.guarantee,
      .belief_form = base.belief_form,
      .params = base.params,
      .accepts_nonlinear = base.accepts_nonlinear,
      // The host's registry outlives every estimator made from it.
      .factory =
          [&estimators](const bb::SystemModel& model, const bb::ParamValues& params) {
            return estimators.Create("sm-ellipsoid", model, Raw(params));
          },
  });
  bb::PolicyRegistry& policies = context.policies;
  const bb::PolicyInfo& random = policies.Info("random");
  policies.Add({
      .name = "plugin-random",
      .description = "test plugin: the host's random policy, made by name at run time",
      .params = random.params,
      .needs_true_state = random.needs_true_state,
      .factory =
          [&policies](const bb::ParamValues& params) {
            return policies.Create("random", Raw(params));
          },
  });
}

}  // namespace

BB_PLUGIN_ENTRY_POINT(RegisterAliases)
