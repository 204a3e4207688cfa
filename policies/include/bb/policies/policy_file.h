// A trained policy on disk: one small, versioned JSON document holding everything needed to act
// again and to know what it was trained on (docs/file-formats.md describes every key).
//
//   format "beliefbench-policy", version 1, partial (a stopped run's policy so far)
//   architecture  input_dim, action_dim, hidden widths, activation "tanh"
//   features      the feature map and its length (the input is features + the relative target)
//   estimator     the estimator it was trained behind and its parameters ("none": observation)
//   task          the task, its parameters, its noise generator and that generator's parameters
//   normalizer    the running mean and variance of the inputs, their count and the clip
//   weights       per layer of the actor and the critic: weight (rows of out x in) and bias; and
//                 the Gaussian's log_std
//   training      seed, env steps, updates, wall seconds, every PPO parameter
//   beliefbench   version and git commit of the build that trained it
//
// Doubles are written with the shortest text that reads back to the same double, so a policy
// read back acts bit for bit as the one written.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bb/core/linalg.h"
#include "bb/core/params.h"
#include "bb/policies/actor_critic.h"
#include "bb/policies/features.h"
#include "bb/policies/learned_input.h"
#include "bb/policies/running_normalizer.h"

namespace bb {

inline constexpr int kPolicyFileVersion = 1;

struct PolicyFile {
  bool partial = false;
  std::vector<int> hidden;
  int input_dim = 0;
  int action_dim = 0;
  FeatureKind features = FeatureKind::kSet;
  int feature_dim = 0;
  std::string estimator;  // "none" for the observation baseline
  RawParams estimator_params;
  std::string task;
  RawParams task_params;
  std::string noise;
  RawParams noise_params;
  RunningNormalizer normalizer;
  Vec params;  // ActorCritic's flat layout: actor, critic, log_std
  // Training record.
  std::uint64_t seed = 0;
  std::int64_t steps = 0;
  std::int64_t updates = 0;
  double wall_seconds = 0;
  RawParams ppo_params;
  std::string beliefbench_version;
  std::string git_commit;

  // The networks the architecture describes.
  ActorCritic MakeAgent() const { return ActorCritic(input_dim, action_dim, hidden); }
};

// The JSON text (pretty-printed, newline-terminated). std::invalid_argument when a weight or
// statistic is not finite or the sizes disagree with the architecture.
std::string PolicyFileText(const PolicyFile& policy);

// Parses and checks a policy file's text: InputError(where, ...) naming the key for invalid JSON
// (a truncated file), another format or version, a missing or mistyped key, a weight matrix whose
// shape disagrees with the architecture, or a non-finite value.
PolicyFile ParsePolicyFile(const std::string& text, const std::string& where);

// ReadTextFile(path), then ParsePolicyFile with the path as `where`.
PolicyFile ReadPolicyFile(const std::string& path);

}  // namespace bb
