// Policies by name: a factory, its declared parameters and what it reads, so that suites and the
// command line make them by name and `beliefbench list` can show them. Filled explicitly by
// RegisterBuiltinPolicies() (no static initialisers), as the estimators' registry is.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "bb/core/params.h"
#include "bb/policies/policy.h"

namespace bb {

using PolicyFactory = std::function<std::unique_ptr<Policy>(const ParamValues& params)>;

struct PolicyInfo {
  std::string name;         // "greedy"
  std::string description;  // one line
  std::vector<ParamSpec> params;
  bool needs_true_state = false;  // the oracle: the runner passes x_t
  PolicyFactory factory;
};

class PolicyRegistry {
 public:
  // Throws std::invalid_argument if the name is empty or taken, or the factory is missing.
  void Add(PolicyInfo info);
  bool Contains(std::string_view name) const;
  // Sorted.
  std::vector<std::string> names() const;
  // Throws InputError("policy", ...) naming the unknown policy and listing the valid ones.
  const PolicyInfo& Info(std::string_view name) const;
  // Validates `raw` against the declared parameters (InputError("policy <name>", ...) on an
  // unknown name or a bad value, listing the valid ones), then calls the factory.
  std::unique_ptr<Policy> Create(std::string_view name, const RawParams& raw = {}) const;

 private:
  std::vector<PolicyInfo> entries_;
};

// Registers random, greedy and oracle: a new built-in is one more line in registry.cc.
void RegisterBuiltinPolicies(PolicyRegistry& registry);

// The registry of the executables: the built-ins, and whatever the plugins loaded into this process
// added (beliefbench --plugin, before the command runs).
const PolicyRegistry& BuiltinPolicyRegistry();

// The same object, writable, for the plugin loader. Add to it only before the command starts
// (before any other thread reads it): the registry has no lock.
PolicyRegistry& PluginHostPolicyRegistry();

}  // namespace bb
