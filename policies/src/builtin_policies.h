// The registry entries of the built-in policies (internal to the policies library).
#pragma once

#include "bb/policies/registry.h"

namespace bb::policies_internal {

PolicyInfo RandomPolicyInfo();  // random_policy.cc
PolicyInfo GreedyPolicyInfo();  // goal_seeking_policy.cc
PolicyInfo OraclePolicyInfo();  // goal_seeking_policy.cc

}  // namespace bb::policies_internal
