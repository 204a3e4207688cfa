// Estimators by name: a factory, its declared parameters and the guarantee it carries.
//
// Filled by an explicit RegisterBuiltinEstimators() call (no static initialisers: a static library
// drops objects nobody references). Plugins add themselves the same way, from their entry point;
// see docs/plugins.md.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bb/core/belief.h"
#include "bb/core/params.h"
#include "bb/core/system_model.h"
#include "bb/estimators/estimator.h"

namespace bb {

using EstimatorFactory =
    std::function<std::unique_ptr<Estimator>(const SystemModel& model, const ParamValues& params)>;

struct EstimatorInfo {
  std::string name;         // "sm-ellipsoid"
  std::string description;  // one line
  Guarantee guarantee = Guarantee::kGuaranteed;
  // kGaussian and kParticle beliefs publish moments (Belief::has_moments).
  BeliefForm belief_form = BeliefForm::kSet;
  std::vector<ParamSpec> params;
  // True when the factory accepts models with a nonlinear f or h; Create rejects nonlinear models
  // with an InputError otherwise (never a silently linearised filter).
  bool accepts_nonlinear = false;
  EstimatorFactory factory;
};

class Registry {
 public:
  // Throws std::invalid_argument if the name is taken or empty.
  void Add(EstimatorInfo info);
  bool Contains(std::string_view name) const;
  // Sorted.
  std::vector<std::string> names() const;
  // Sorted names of the estimators that accept nonlinear models.
  std::vector<std::string> NonlinearNames() const;
  // Throws InputError naming the unknown estimator and listing the valid ones.
  const EstimatorInfo& Info(std::string_view name) const;
  // Validates `raw` against the declared parameters (InputError on an unknown name, a bad value,
  // listing the valid ones), validates the model, rejects a nonlinear model for an estimator that
  // does not accept one (InputError naming the estimator), then calls the factory.
  std::unique_ptr<Estimator> Create(std::string_view name, const SystemModel& model,
                                    const RawParams& raw = {}) const;

 private:
  std::vector<EstimatorInfo> entries_;
};

// The three functions below are defined in bb::estimators, next to the built-in families, not in
// bb::estimator_api: a plugin, which links only the API, reaches the built-ins through the host's
// registry handed to its entry point (bb/estimators/plugin.h), never through these.

// Registers every built-in estimator (set-membership, Gaussian and particle families) explicitly:
// a new built-in is one more line in builtin_registry.cc.
void RegisterBuiltinEstimators(Registry& registry);

// The registry of the executables: the built-ins, and whatever the plugins loaded into this process
// added (beliefbench --plugin, before the command runs).
const Registry& BuiltinRegistry();

// The same object, writable, for the plugin loader. Add to it only before the command starts
// (before any other thread reads it): the registry has no lock.
Registry& PluginHostRegistry();

}  // namespace bb
