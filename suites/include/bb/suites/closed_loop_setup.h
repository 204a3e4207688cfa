// The parts of a closed-loop run, built from names as a suite file or the command line gives
// them: the task with its noise generator, the estimator (or none), the policy (behind the shield
// when asked) and the feature map the estimator's belief calls for. Suites and `simulate` build
// their runs here, so a combination means the same in both and is refused with the same message.
#pragma once

#include <memory>

#include "bb/envs/task.h"
#include "bb/estimators/estimator.h"
#include "bb/estimators/registry.h"
#include "bb/policies/features.h"
#include "bb/policies/policy.h"
#include "bb/policies/registry.h"
#include "bb/suites/suite.h"

namespace bb {

// The task of `entry`, driven by its noise generator. InputError at entry.where (".type",
// ".params", ".noise", ".noise.params") for an unknown name or a bad parameter.
std::unique_ptr<Task> MakeTaskFromEntry(const TaskEntry& entry);

// The checks of an estimator entry that need no task: a known name (or kNoEstimator, which the
// list of valid names includes) and no parameters for the baseline. InputError at entry.where.
void CheckEstimatorEntry(const EstimatorEntry& entry, const Registry& registry = BuiltinRegistry());

struct ClosedLoopParts {
  std::unique_ptr<Estimator> estimator;  // null for kNoEstimator: the observation baseline
  std::unique_ptr<Policy> policy;        // a Shield wrapping the entry's policy when entry.shield
  // set / gaussian / particle after the estimator's BeliefForm; observation without one.
  FeatureKind features = FeatureKind::kObservation;
};

// Builds one combination for `task`, each part checked as ClosedLoopEpisodeRunner would check it
// (so a combination that comes back runs). InputError naming the entry (estimator.where,
// policy.where) for an unknown estimator or policy, a bad parameter, an estimator that rejects the
// task's model, and a shield without an estimator (it needs a belief set to predict from) or on a
// task it cannot guard (a nonlinear model, an input that is not planar).
ClosedLoopParts MakeClosedLoopParts(const Task& task, const EstimatorEntry& estimator,
                                    const PolicyEntry& policy,
                                    const Registry& registry = BuiltinRegistry(),
                                    const PolicyRegistry& policies = BuiltinPolicyRegistry());

}  // namespace bb
