// Reading a suite file (YAML). Strict: an unknown key anywhere, a missing required key, a value of
// the wrong type or outside its range is an InputError that names the file and the key path
// ("suite.yaml: scenarios[1].nosie: unknown key (valid: name, type, params, noise,
// missing_probability)").
//
// Schema (see suites/default.yaml and docs/file-formats.md):
//
//   name: default                # required; [A-Za-z0-9._-], at most 64 characters
//   description: "..."           # optional text
//   seed: 1                      # required; integer in [0, 2^53 - 1] (kMaxSeed)
//   trials: 100                  # required; integer in [1, kMaxTrials]
//   steps: 200                   # required; integer in [1, kMaxSteps]
//   threads: 2                   # optional; integer in [1, kMaxThreads]; --threads overrides
//   record_steps: 10             # optional; true (every trial), false (none, the default) or N:
//                                # the first N trials' steps go into results.sqlite's `step` table
//   scenarios:                   # required; a non-empty list of
//     - name: cv-boundary        #   optional label, defaults to the type; same character set
//       type: constant-velocity  #   required; a scenario (beliefbench list)
//       params: {dt: 0.1}        #   optional map of the scenario's parameters
//       noise: boundary          #   required; a noise generator name, or a map
//                                #   {type: truncated-gaussian, params: {sigma: 0.5}}
//       missing_probability: 0.1 #   optional, in [0, 1], default 0
//   estimators:                  # required; a non-empty list of
//     - name: kf-99              #   optional label, defaults to the type
//       type: kf                 #   required; a registered estimator
//       params: {confidence: 0.99}  # optional map of the estimator's parameters
//
// A closed-loop suite has, instead of `steps` and `scenarios` (docs/file-formats.md):
//
//   tasks:                       # required; a non-empty list of
//     - name: hike               #   optional label, defaults to the type
//       type: mountain-hike      #   required; a task (beliefbench list)
//       params: {flicker: 0.5}   #   optional map of the task's parameters
//       noise: boundary          #   required; as for a scenario
//   estimators: [...]            # as above; type `none` (kNoEstimator) is the raw-observation
//                                # baseline, labelled "observation" by default
//   policies:                    # required; a non-empty list of
//     - name: greedy+shield      #   optional label; defaults to the type, "+shield" if shielded
//       type: greedy             #   required; a registered policy
//       params: {...}            #   optional map of the policy's parameters
//       shield: true             #   optional; true, false or a map of the shield's parameters
//       tasks: [hike]            #   optional; the task labels it runs with (default: all)
//       estimators: [kf]         #   optional; the estimator labels it runs with (default: all)
//
// `trials` counts episodes there. A suite with both scenarios and tasks, `steps` with tasks or
// `policies` with scenarios is an error naming the key.
//
// Parameter values are YAML scalars; they are checked against the declared ParamSpecs. A row of
// the table is (scenario name, noise) x estimator name: two scenario entries may not share both
// name and noise, and estimator names must be unique. Duplicate keys in a map are errors.
#pragma once

#include <string>

#include "bb/estimators/registry.h"
#include "bb/suites/suite.h"

namespace YAML {
class Node;
}

namespace bb {

inline constexpr int kMaxTrials = 10'000'000;
inline constexpr int kMaxSteps = 10'000'000;
inline constexpr int kMaxThreads = 1024;

// The schema check only: YAML text -> Suite. `file` names the file in messages. Scenario, noise
// and estimator names and their parameters are not looked up here (see ValidateSuite).
Suite ParseSuite(const std::string& yaml_text, const std::string& file);
// The same for a document already in memory (the Python module builds one from a dict): the same
// checks and messages, without a line and column where the node has none.
Suite SuiteFromNode(const YAML::Node& root, const std::string& file);

// Reads the file (InputError if it is missing or unreadable), ParseSuite()s it and ValidateSuite()s
// it against the registries, so a suite that comes back can run.
Suite ReadSuiteFile(const std::string& path, const Registry& registry = BuiltinRegistry());

}  // namespace bb
