#include "bb/policies/registry.h"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "bb/core/error.h"
#include "bb/core/quote.h"
#include "bb/policies/learned_policy.h"
#include "builtin_policies.h"

namespace bb {

void PolicyRegistry::Add(PolicyInfo info) {
  if (info.name.empty()) throw std::invalid_argument("PolicyRegistry::Add: empty policy name");
  if (Contains(info.name)) {
    throw std::invalid_argument(
        fmt::format("PolicyRegistry::Add: '{}' is already registered", info.name));
  }
  if (!info.factory) {
    throw std::invalid_argument(fmt::format("PolicyRegistry::Add: '{}' has no factory", info.name));
  }
  entries_.push_back(std::move(info));
}

bool PolicyRegistry::Contains(std::string_view name) const {
  return std::any_of(entries_.begin(), entries_.end(),
                     [&](const PolicyInfo& e) { return e.name == name; });
}

std::vector<std::string> PolicyRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& entry : entries_) out.push_back(entry.name);
  std::sort(out.begin(), out.end());
  return out;
}

const PolicyInfo& PolicyRegistry::Info(std::string_view name) const {
  for (const auto& entry : entries_) {
    if (entry.name == name) return entry;
  }
  throw InputError("policy", fmt::format("unknown policy {} (valid: {})", QuoteExcerpt(name),
                                         fmt::join(names(), ", ")));
}

std::unique_ptr<Policy> PolicyRegistry::Create(std::string_view name, const RawParams& raw) const {
  const PolicyInfo& info = Info(name);
  const ParamValues params = ParamValues::Parse(info.params, raw, fmt::format("policy {}", name));
  return info.factory(params);
}

void RegisterBuiltinPolicies(PolicyRegistry& registry) {
  registry.Add(policies_internal::RandomPolicyInfo());
  registry.Add(policies_internal::GreedyPolicyInfo());
  registry.Add(policies_internal::OraclePolicyInfo());
  registry.Add(policies_internal::FilePolicyInfo());
}

PolicyRegistry& PluginHostPolicyRegistry() {
  static PolicyRegistry registry = [] {
    PolicyRegistry r;
    RegisterBuiltinPolicies(r);
    return r;
  }();
  return registry;
}

const PolicyRegistry& BuiltinPolicyRegistry() { return PluginHostPolicyRegistry(); }

}  // namespace bb
