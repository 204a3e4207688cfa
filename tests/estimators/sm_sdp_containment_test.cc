// sm-sdp end to end on the built-in linear scenarios: zero containment misses under boundary and
// vertex noise (the hardest inputs for soundness) over Monte Carlo trials, in both forms. Runs are
// short (an SDP per step costs milliseconds).
#include <gtest/gtest.h>

#include <string>

#include "bb/core/random.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/registry.h"
#include "bb/estimators/set_membership/sm_ellipsoid.h"
#include "bb/estimators/set_membership/sm_sdp.h"
#include "registry_of.h"

namespace bb {
namespace {

const Registry& TestRegistry() {
  return testing::RegistryOf<&RegisterSmEllipsoid, &RegisterSmSdp>();
}

struct Counts {
  int steps = 0;
  int misses = 0;
  int not_ok = 0;
  double max_distance = 0;
};

struct ContainmentCase {
  std::string scenario;
  RawParams scenario_params;
  std::string noise;
  std::string form;
  std::string label;
};

class SmSdpContainment : public ::testing::TestWithParam<ContainmentCase> {};

TEST_P(SmSdpContainment, NeverMissesUnderWorstCaseNoise) {
  const ContainmentCase& c = GetParam();
  const auto scenario = MakeScenario(c.scenario, c.scenario_params);
  const auto noise = MakeNoiseGenerator(c.noise, {});
  auto estimator = TestRegistry().Create("sm-sdp", scenario->model(), {{"form", c.form}});
  Counts counts;
  constexpr int kTrials = 2;
  constexpr int kSteps = 15;
  for (int trial = 0; trial < kTrials; ++trial) {
    Rng rng = MakeRng(41, {StableHash(c.label), static_cast<std::uint64_t>(trial)});
    const Trajectory traj =
        Simulate(*scenario, *noise, {.steps = kSteps, .missing_probability = 0.1}, rng);
    estimator->Reset(scenario->model().initial_set());
    for (int t = 0; t < traj.steps(); ++t) {
      const StepStatus status = traj.observed[t] ? estimator->Update(traj.observations.col(t))
                                                 : estimator->UpdateMissing();
      counts.not_ok += status == StepStatus::kOk ? 0 : 1;
      const Ellipsoid& set = estimator->belief().set;
      counts.max_distance =
          std::max(counts.max_distance, set.NormalizedDistance(traj.states.col(t)));
      counts.misses += set.Contains(traj.states.col(t)) ? 0 : 1;
      ++counts.steps;
      estimator->Predict(traj.inputs.col(t));
    }
  }
  EXPECT_EQ(counts.misses, 0) << "max distance " << counts.max_distance;
  // The SDP converged and verified at every step (no fallback, no inconsistency).
  EXPECT_EQ(counts.not_ok, 0);
  // Not vacuous: worst-case noise drives the truth towards the boundary.
  EXPECT_GT(counts.max_distance, 0.3);
}

std::vector<ContainmentCase> Cases() {
  std::vector<ContainmentCase> out;
  const std::vector<std::pair<std::string, RawParams>> scenarios = {
      {"constant-velocity", {}},
      {"random-stable", {{"state_dim", "4"}, {"obs_dim", "2"}, {"noise_shape", "box"}}},
      {"random-stable", {{"state_dim", "4"}, {"obs_dim", "2"}, {"noise_shape", "ellipsoid"}}},
  };
  for (const auto& [name, params] : scenarios) {
    for (const char* noise : {"boundary", "vertex"}) {
      for (const char* form : {"nullspace", "gain"}) {
        std::string label = name;
        if (params.count("noise_shape")) label += "_" + params.at("noise_shape");
        label += std::string("_") + noise + "_" + form;
        for (char& ch : label) ch = ch == '-' ? '_' : ch;
        // The gain form on one scenario and noise only: it is as sound, and the suite stays quick
        // (an SDP per step costs milliseconds; the conformance suite covers sm-sdp too).
        if (std::string(form) == "gain" &&
            (name != "constant-velocity" || std::string(noise) != "vertex")) {
          continue;
        }
        out.push_back({name, params, noise, form, label});
      }
    }
  }
  return out;
}

INSTANTIATE_TEST_SUITE_P(Scenarios, SmSdpContainment, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<ContainmentCase>& param_info) {
                           return param_info.param.label;
                         });

}  // namespace
}  // namespace bb
