// A suite: which scenarios (each with a noise generator) to run which estimators on, for how many
// trials and steps, from which seed; or, closed loop, which tasks to run which estimators and
// policies on, for how many episodes. Read from a YAML file by ReadSuiteFile (suite_file.h); the
// schema is documented there and in docs/file-formats.md.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bb/core/params.h"

namespace bb {

// One scenario entry: a built-in scenario with its parameters, driven by one noise generator.
// A suite may list the same scenario type several times (other noise, other parameters).
struct ScenarioEntry {
  std::string name;  // label in the reports; defaults to `type`
  std::string type;  // a name from Scenarios(), e.g. "constant-velocity"
  RawParams params;
  std::string noise;  // a name from NoiseGenerators(), e.g. "boundary"
  RawParams noise_params;
  double missing_probability = 0.0;  // each y_t is dropped with this probability
  std::string where;                 // "suite.yaml: scenarios[1]", for messages
};

// One estimator entry: a registered estimator with its parameters.
struct EstimatorEntry {
  std::string name;  // label in the reports; defaults to `type`
  std::string type;  // a name in BuiltinRegistry(), e.g. "kf"
  RawParams params;
  std::string where;  // "suite.yaml: estimators[0]"
};

// One task entry (closed loop): a built-in task with its parameters (flicker and horizon among
// them) and the generator of its process and observation noise.
struct TaskEntry {
  std::string name;  // label in the reports; defaults to `type`
  std::string type;  // a name from Tasks(), e.g. "mountain-hike"
  RawParams params;
  std::string noise;  // a name from NoiseGenerators()
  RawParams noise_params;
  std::string where;  // "suite.yaml: tasks[0]", for messages
};

// One policy entry (closed loop): a registered policy with its parameters, optionally behind the
// safety shield with the shield's parameters.
struct PolicyEntry {
  std::string name;  // label in the reports; defaults to `type`, "+shield" appended when shielded
  std::string type;  // a name in BuiltinPolicyRegistry(), e.g. "greedy"
  RawParams params;
  bool shield = false;
  RawParams shield_params;
  // The task and estimator labels it runs with; empty: every task, every estimator.
  std::vector<std::string> tasks;
  std::vector<std::string> estimators;
  std::string where;  // "suite.yaml: policies[1]"
};

// The estimator type of the closed-loop baseline that acts on the raw observation (no estimator).
inline constexpr const char* kNoEstimator = "none";

struct Suite {
  std::string file;  // the path it was read from, as given (messages and results.json)
  std::string name;  // [A-Za-z0-9._-]+; the default output folder is results/<name>
  std::string description;
  std::uint64_t seed = 0;
  int trials = 1;
  int steps = 1;
  std::optional<int> threads;  // absent: the command line or the hardware decides
  // Trials (episodes) 0 .. record_steps - 1 have their steps stored in results.sqlite; 0: none.
  int record_steps = 0;
  std::vector<ScenarioEntry> scenarios;
  std::vector<EstimatorEntry> estimators;
  // Closed loop: a suite has scenarios or tasks, never both. With tasks, `trials` counts episodes
  // and `steps` is unused (each task has its horizon); the estimators may include kNoEstimator.
  std::vector<TaskEntry> tasks;
  std::vector<PolicyEntry> policies;
};

}  // namespace bb
