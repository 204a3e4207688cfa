// The small suite the CLI tests run: two scenarios (one with missing observations) x two
// estimators, 20 steps, `trials` trials. Suites that differ only in their trial count let a test
// tell a results.json and a summary.csv from different runs apart.
#pragma once

#include <string>

namespace bb::testing {

inline std::string SmallSuite(int trials) {
  return "name: small\nseed: 3\ntrials: " + std::to_string(trials) + R"(
steps: 20
scenarios:
  - type: scalar
    noise: boundary
  - type: constant-velocity
    noise: uniform
    missing_probability: 0.2
estimators:
  - type: sm-ellipsoid
  - type: kf
)";
}

}  // namespace bb::testing
