// sbm end to end (docs/estimators/sbm.md): zero containment misses for ANY gain (optimal, random,
// bad, zero) and any eta under boundary and vertex noise on linear and nonlinear scenarios, the
// parameters and their named errors, and the documented behaviour of a missing observation.
#include "bb/estimators/set_membership/sbm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bb/core/error.h"
#include "bb/core/random.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/registry.h"
#include "sbm_test_support.h"
#include "support/alloc_counter.h"

namespace bb {
namespace {

struct Counts {
  int steps = 0;
  int misses = 0;
  int degenerate = 0;
  double max_distance = 0;
  double trace_sum = 0;
};

Counts RunTrials(const Scenario& scenario, const std::string& noise_name, const RawParams& params,
                 int trials, int steps, double missing, std::uint64_t seed) {
  const auto noise = MakeNoiseGenerator(noise_name, {});
  auto estimator = BuiltinRegistry().Create("sbm", scenario.model(), params);
  Counts counts;
  for (int trial = 0; trial < trials; ++trial) {
    Rng rng = MakeRng(seed, {StableHash(noise_name), static_cast<std::uint64_t>(trial)});
    const Trajectory traj =
        Simulate(scenario, *noise, {.steps = steps, .missing_probability = missing}, rng);
    estimator->Reset(scenario.model().initial_set());
    for (int t = 0; t < traj.steps(); ++t) {
      const StepStatus status = traj.observed[t] ? estimator->Update(traj.observations.col(t))
                                                 : estimator->UpdateMissing();
      counts.degenerate += status == StepStatus::kDegenerate ? 1 : 0;
      const Ellipsoid& set = estimator->belief().set;
      const double distance = set.NormalizedDistance(traj.states.col(t));
      counts.max_distance = std::max(counts.max_distance, distance);
      counts.misses += set.Contains(traj.states.col(t)) ? 0 : 1;
      counts.trace_sum += set.Trace();
      ++counts.steps;
      estimator->Predict(traj.inputs.col(t));
    }
  }
  return counts;
}

using testing::GainText;

struct Case {
  std::string scenario;
  RawParams scenario_params;
  std::string label;
};

std::vector<Case> LinearCases() {
  return {
      {"constant-velocity", {}, "constant_velocity"},
      {"scalar", {{"a", "0.95"}}, "scalar"},
      {"random-stable", {{"state_dim", "2"}, {"obs_dim", "1"}, {"seed", "3"}}, "rs2_box"},
      {"random-stable",
       {{"state_dim", "4"}, {"obs_dim", "2"}, {"noise_shape", "ellipsoid"}, {"seed", "4"}},
       "rs4_ellipsoid"},
      {"random-stable", {{"state_dim", "5"}, {"obs_dim", "3"}, {"seed", "5"}}, "rs5_box"},
  };
}

class SbmLinearGuarantee : public ::testing::TestWithParam<Case> {};

// The guarantee holds for ANY gain: the per-step optimal one, random gains of every scale
// (including destabilising ones), the zero gain, with random and optimal eta, under the noise that
// is hardest for soundness (boundary and vertex).
TEST_P(SbmLinearGuarantee, NeverMissesForAnyGain) {
  const Case& c = GetParam();
  const auto scenario = MakeScenario(c.scenario, c.scenario_params);
  const int n = scenario->model().state_dim(), p = scenario->model().obs_dim();
  Rng rng = MakeRng(41, {StableHash(c.label)});
  std::vector<RawParams> settings = {{}, {{"eta", "0.3"}}};
  settings.push_back({{"gain", "fixed"}, {"gain_matrix", GainText(Mat::Zero(n, p))}});
  for (int g = 0; g < 4; ++g) {
    Mat k(n, p);
    const double scale = std::pow(10.0, Uniform(rng, -1.5, 1));  // up to 10: unstable I - K C
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < p; ++j) k(i, j) = scale * StandardNormal(rng);
    }
    const std::string eta = g % 2 == 0 ? "0" : std::to_string(Uniform(rng, 0.05, 0.95));
    settings.push_back({{"gain", "fixed"}, {"gain_matrix", GainText(k)}, {"eta", eta}});
  }
  for (const char* noise : {"boundary", "vertex"}) {
    for (const RawParams& params : settings) {
      const Counts counts = RunTrials(*scenario, noise, params, 8, 60, 0.1, 7);
      std::string what = noise;
      for (const auto& [key, value] : params) {
        what.append(" ").append(key).append("=").append(value);
      }
      EXPECT_EQ(counts.misses, 0) << what << " max distance " << counts.max_distance;
      if (params.empty()) {
        // Not vacuous: worst-case noise drives the truth close to the boundary of the set.
        EXPECT_GT(counts.max_distance, 0.3) << what;
        EXPECT_EQ(counts.degenerate, 0) << what;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Scenarios, SbmLinearGuarantee, ::testing::ValuesIn(LinearCases()),
                         [](const auto& param_info) { return param_info.param.label; });

// Nonlinear h and f: the linearisation remainder enters R (h) and the shared prediction (f).
TEST(Sbm, NonlinearScenariosNeverMiss) {
  for (const char* name : {"pendulum", "van-der-pol"}) {
    const auto scenario = MakeScenario(name, {});
    const int n = scenario->model().state_dim(), p = scenario->model().obs_dim();
    // A constant gain that corrects every state from the first output (one that leaves a state
    // uncorrected can let the remainder grow the set until it overflows: sound, but no bound).
    Mat k = Mat::Zero(n, p);
    k.col(0).setConstant(0.5);
    for (const RawParams& params :
         std::vector<RawParams>{{}, {{"gain", "fixed"}, {"gain_matrix", GainText(k)}}}) {
      for (const char* noise : {"boundary", "vertex"}) {
        const Counts counts = RunTrials(*scenario, noise, params, 6, 80, 0.0, 8);
        EXPECT_EQ(counts.misses, 0) << name << " " << noise << " max " << counts.max_distance;
      }
    }
  }
}

// No allocation per step with every gain mode, on a nonlinear model too (per-step Jacobian,
// remainder and R).
TEST(Sbm, StepsDoNotAllocate) {
  for (const char* name : {"pendulum", "random-stable"}) {
    const auto scenario = MakeScenario(name, {});
    const SystemModel& model = scenario->model();
    const int n = model.state_dim(), p = model.obs_dim();
    Mat k = Mat::Constant(n, p, 0.3);
    for (const RawParams& params : std::vector<RawParams>{
             {}, {{"eta", "0.4"}}, {{"gain", "fixed"}, {"gain_matrix", GainText(k)}}}) {
      auto estimator = BuiltinRegistry().Create("sbm", model, params);
      const auto noise = MakeNoiseGenerator("uniform", {});
      Rng rng = MakeRng(3, {});
      const Trajectory traj = Simulate(*scenario, *noise, {.steps = 40}, rng);
      estimator->Reset(model.initial_set());
      testing::AllocationScope scope;
      for (int t = 0; t < traj.steps(); ++t) {
        if (t % 7 == 3) {
          estimator->UpdateMissing();
        } else {
          estimator->Update(traj.observations.col(t));
        }
        estimator->Predict(traj.inputs.col(t));
      }
      EXPECT_EQ(scope.count(), 0) << name;
    }
  }
}

TEST(Sbm, RegisteredWithItsParameters) {
  const EstimatorInfo& info = BuiltinRegistry().Info("sbm");
  EXPECT_EQ(info.guarantee, Guarantee::kGuaranteed);
  EXPECT_TRUE(info.accepts_nonlinear);
  std::vector<std::string> names;
  for (const ParamSpec& spec : info.params) names.push_back(spec.name);
  EXPECT_EQ(names, (std::vector<std::string>{"gain", "eta", "gain_matrix", "gain_file", "impl"}));
}

// A missing observation leaves the prediction; a zero gain leaves the predicted centre (and the
// shape up to the round-off cover).
TEST(Sbm, MissingObservationAndZeroGain) {
  const auto scenario = MakeScenario("constant-velocity", {});
  auto estimator = BuiltinRegistry().Create(
      "sbm", scenario->model(), {{"gain", "fixed"}, {"gain_matrix", "0,0;0,0;0,0;0,0"}});
  estimator->Reset(scenario->model().initial_set());
  estimator->Predict(scenario->Input(0));
  const Ellipsoid predicted = estimator->belief().set;
  EXPECT_EQ(estimator->UpdateMissing(), StepStatus::kOk);
  EXPECT_EQ(estimator->belief().set.shape(), predicted.shape());
  EXPECT_EQ(estimator->Update(Vec::Constant(2, 0.3)), StepStatus::kOk);
  EXPECT_EQ(estimator->belief().set.center(), predicted.center());
  // Up to the round-off cover (SbmUpdate::kShapeRoundoff: relative ~1e-13 n).
  EXPECT_NEAR(estimator->belief().set.Trace(), predicted.Trace(), 1e-11 * predicted.Trace());
}

// The update with the optimal gain never enlarges the set (K = 0 is a member of the family).
TEST(Sbm, OptimalUpdateNeverIncreasesTheTrace) {
  const auto scenario = MakeScenario("random-stable", {{"state_dim", "4"}, {"obs_dim", "2"}});
  auto estimator = BuiltinRegistry().Create("sbm", scenario->model());
  const auto noise = MakeNoiseGenerator("uniform", {});
  Rng rng = MakeRng(9, {});
  const Trajectory traj = Simulate(*scenario, *noise, {.steps = 60}, rng);
  estimator->Reset(scenario->model().initial_set());
  for (int t = 0; t < traj.steps(); ++t) {
    const double before = estimator->belief().set.Trace();
    estimator->Update(traj.observations.col(t));
    // Slack: the round-off cover (relative ~1e-13 n).
    EXPECT_LE(estimator->belief().set.Trace(), before * (1 + 1e-11)) << "t=" << t;
    estimator->Predict(traj.inputs.col(t));
  }
}

// Deliberately bad gains may blow the set up, which is sound (it still contains the truth) and
// never throws; the status says so once the numbers overflow.
TEST(Sbm, DivergingGainIsSoundAndReportedWhenItOverflows) {
  const auto scenario = MakeScenario("scalar", {{"a", "0.9"}});
  auto estimator = BuiltinRegistry().Create("sbm", scenario->model(),
                                            {{"gain", "fixed"}, {"gain_matrix", "30"}});
  estimator->Reset(scenario->model().initial_set());
  bool degenerate = false;
  for (int t = 0; t < 400 && !degenerate; ++t) {
    degenerate = estimator->Update(Vec::Constant(1, 0.0)) == StepStatus::kDegenerate;
    if (!degenerate) {
      degenerate =
          estimator->Predict(Vec::Zero(scenario->model().input_dim())) == StepStatus::kDegenerate;
    }
  }
  EXPECT_TRUE(degenerate);
}

TEST(Sbm, ParameterErrorsNameTheParameter) {
  const auto scenario = MakeScenario("random-stable", {{"state_dim", "2"}, {"obs_dim", "1"}});
  const SystemModel& model = scenario->model();
  const auto message = [&](const RawParams& params) -> std::string {
    try {
      BuiltinRegistry().Create("sbm", model, params);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_NE(message({{"gain", "fixed"}}).find("estimator sbm: gain"), std::string::npos);
  EXPECT_NE(message({{"gain", "fixed"}, {"gain_matrix", "1"}, {"gain_file", "g.yaml"}})
                .find("exactly one of gain_matrix and gain_file"),
            std::string::npos);
  EXPECT_NE(message({{"gain_matrix", "1;2"}}).find("gain_matrix: is only used with gain: fixed"),
            std::string::npos);
  EXPECT_NE(message({{"gain_file", "g.yaml"}}).find("gain_file"), std::string::npos);
  EXPECT_NE(message({{"gain", "learned"}}).find("learned needs gain_file"), std::string::npos);
  // Shape and value errors of gain_matrix name the row and entry.
  EXPECT_NE(message({{"gain", "fixed"}, {"gain_matrix", "1,2;3,4"}}).find("gain_matrix: row 1"),
            std::string::npos);
  EXPECT_NE(message({{"gain", "fixed"}, {"gain_matrix", "1"}}).find("expected 2 rows"),
            std::string::npos);
  EXPECT_NE(message({{"gain", "fixed"}, {"gain_matrix", "1;nan"}}).find("row 2, entry 1: 'nan'"),
            std::string::npos);
  EXPECT_NE(message({{"gain", "fixed"}, {"gain_matrix", "1;x"}})
                .find("row 2, entry 1: 'x' is not a number"),
            std::string::npos);
  EXPECT_NE(message({{"gain", "fixed"}, {"gain_matrix", "1;2\n"}}).find("single line"),
            std::string::npos);
  EXPECT_NE(message({{"eta", "1"}}).find("eta"), std::string::npos);
  EXPECT_NE(message({{"gain", "fixed"}, {"gain_file", "/nonexistent/g.yaml"}})
                .find("/nonexistent/g.yaml: no such file"),
            std::string::npos);
  // A good one parses (spaces allowed).
  EXPECT_EQ(message({{"gain", "fixed"}, {"gain_matrix", " 0.5 ; -1e-3 "}}), "(no error)");
}

}  // namespace
}  // namespace bb
