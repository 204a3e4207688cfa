// The suites `beliefbench report`'s CLI and browser tests run: small and fast, with steps recorded
// so that every section of the page has data.
#pragma once

#include <string>

namespace bb::testing {

// Two scenarios x two estimators, 3 trials of 30 steps, the first two trials' steps recorded.
inline std::string ReportOpenLoopSuite(int seed) {
  return "name: report-open\nseed: " + std::to_string(seed) + R"(
trials: 3
steps: 30
record_steps: 2
scenarios:
  - type: scalar
    noise: boundary
  - type: random-stable
    params: {state_dim: 3, input_dim: 1, obs_dim: 1, spectral_radius: 0.9, seed: 1}
    noise: uniform
estimators:
  - type: sm-ellipsoid
  - type: kf
)";
}

// Two tasks (one with a safety cost) x two estimators and the raw observation x two policies,
// and on Mountain Hike with sm-ellipsoid the PPO policy file `policy` (whose learning curve lies
// beside it); 3 episodes, the first two recorded.
inline std::string ReportClosedLoopSuite(const std::string& policy) {
  return R"(name: report-closed
seed: 5
trials: 3
record_steps: 2
tasks:
  - {name: hike, type: mountain-hike, noise: uniform}
  - {name: safe-nav, type: safe-nav, params: {horizon: 200}, noise: uniform}
estimators:
  - type: sm-ellipsoid
  - type: kf
  - type: none
policies:
  - type: random
  - type: greedy
  - {name: ppo, type: file, params: {path: ')" +
         policy + R"('}, tasks: [hike], estimators: [sm-ellipsoid]}
)";
}

// A committed PPO policy for Mountain Hike on sm-ellipsoid, with its curve file.
inline std::string CommittedHikePolicy() {
  return std::string(BB_SOURCE_DIR) + "/docs/results/ppo/mountain-hike/sm-ellipsoid-seed1.json";
}

}  // namespace bb::testing
