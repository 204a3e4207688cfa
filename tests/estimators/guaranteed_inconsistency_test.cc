// Every estimator the registry declares guaranteed flags an observation that its predicted set and
// the declared bound prove impossible (StepStatus::kInconsistent), keeps its predicted set for that
// step, and never flags data that the bounds allow (boundary and vertex noise), on linear models
// with box and ellipsoidal bounds, on a 2-output model where only a correlated direction separates
// the data from the set, and on nonlinear observation models.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "bb/core/random.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/registry.h"

namespace bb {
namespace {

std::vector<std::string> GuaranteedEstimators() {
  std::vector<std::string> out;
  for (const std::string& name : BuiltinRegistry().names()) {
    if (BuiltinRegistry().Info(name).guarantee == Guarantee::kGuaranteed) out.push_back(name);
  }
  return out;
}

struct Case {
  std::string label;
  SystemModel model;
  Vec impossible;  // an observation at t = 0 that the initial set and the bound rule out
};

Case FromScenario(const std::string& label, const std::string& scenario, const RawParams& params,
                  double y) {
  const auto s = MakeScenario(scenario, params);
  return {label, s->model(), Vec::Constant(s->model().obs_dim(), y)};
}

// x in E(0, P) with P = [[1, 0.99], [0.99, 1]] (thin along (1, -1)), y = x + v, |v_i| <= 0.01:
// y = (0.9, -0.9) passes each row's test (|y_i| <= 1.01) but is 1.27 from the set along (1, -1)
// / sqrt(2), where the set and the noise reach only 0.1 + 0.014.
Case Correlated() {
  LinearModel m;
  m.A = Mat::Identity(2, 2);
  m.B = Mat::Zero(2, 0);
  m.C = Mat::Identity(2, 2);
  m.process_noise = NoiseBound::MakeBox(Vec::Constant(2, 0.01));
  m.observation_noise = NoiseBound::MakeBox(Vec::Constant(2, 0.01));
  Mat p(2, 2);
  p << 1, 0.99, 0.99, 1;
  m.initial_set = Ellipsoid(Vec::Zero(2), p);
  Vec y(2);
  y << 0.9, -0.9;
  return {"correlated", m, y};
}

std::vector<Case> Cases() {
  return {
      // The cart of examples/constant_velocity and the README: y0 = 50 with |v| <= 0.1.
      FromScenario("constant-velocity", "constant-velocity", {}, 50),
      FromScenario("random-stable/ellipsoid", "random-stable", {{"noise_shape", "ellipsoid"}}, 50),
      FromScenario("scalar/ellipsoid", "scalar", {{"noise_shape", "ellipsoid"}}, 50),
      Correlated(),
      // |sin(theta)| <= 1 (length 1), |v| small: a horizontal position of 5 is impossible.
      FromScenario("pendulum/horizontal", "pendulum", {{"measurement", "horizontal"}}, 5),
      FromScenario("pendulum/position", "pendulum", {{"measurement", "position"}}, 5),
      FromScenario("pendulum/angle", "pendulum", {}, 50),
  };
}

TEST(GuaranteedInconsistency, EveryGuaranteedEstimatorFlagsImpossibleDataAndKeepsItsSet) {
  const std::vector<std::string> names = GuaranteedEstimators();
  ASSERT_GE(names.size(), 3u);  // sm-ellipsoid, sbm, sm-sdp
  for (const std::string& name : names) {
    const EstimatorInfo& info = BuiltinRegistry().Info(name);
    for (const Case& c : Cases()) {
      if (!c.model.is_linear() && !info.accepts_nonlinear) continue;
      // sm-box holds the bounding box of the initial ellipsoid, [-1, 1]^2 here, which contains
      // y - v: for its set the correlated data are consistent (docs/estimators/sm-box.md).
      if (name == "sm-box" && c.label == "correlated") continue;
      const std::string label = name + " on " + c.label;
      auto estimator = BuiltinRegistry().Create(name, c.model);
      estimator->Reset(c.model.initial_set());
      const Ellipsoid predicted = estimator->belief().set;
      EXPECT_EQ(estimator->Update(c.impossible), StepStatus::kInconsistent) << label;
      EXPECT_EQ(estimator->status(), StepStatus::kInconsistent) << label;
      // The documented recovery: the predicted set, unchanged.
      EXPECT_EQ(estimator->belief().set.center(), predicted.center()) << label;
      EXPECT_EQ(estimator->belief().set.shape(), predicted.shape()) << label;
    }
  }
}

// Data the bounds allow are never flagged: x_0 on the boundary of the initial set and noise on
// its bound (the tightest consistent data), 10 trials x 40 steps per generator.
TEST(GuaranteedInconsistency, ConsistentDataOnTheBoundaryAreNeverFlagged) {
  struct Scenario {
    std::string name;
    RawParams params;
  };
  const std::vector<Scenario> scenarios = {
      {"constant-velocity", {}},
      {"random-stable", {{"noise_shape", "ellipsoid"}}},
      {"scalar", {}},
      {"pendulum", {{"measurement", "horizontal"}}},
      {"pendulum", {{"measurement", "position"}}},
  };
  for (const std::string& name : GuaranteedEstimators()) {
    const EstimatorInfo& info = BuiltinRegistry().Info(name);
    for (const Scenario& s : scenarios) {
      const auto scenario = MakeScenario(s.name, s.params);
      if (!scenario->model().is_linear() && !info.accepts_nonlinear) continue;
      auto estimator = BuiltinRegistry().Create(name, scenario->model());
      const int trials = name == "sm-sdp" ? 2 : 10;  // one SDP per step
      for (const char* generator_name : {"boundary", "vertex"}) {
        const auto generator = MakeNoiseGenerator(generator_name, {});
        int flagged = 0;
        for (int trial = 0; trial < trials; ++trial) {
          Rng rng = MakeRng(7, {StableHash(generator_name), static_cast<std::uint64_t>(trial)});
          const Trajectory data = Simulate(*scenario, *generator, {.steps = 40}, rng);
          estimator->Reset(scenario->model().initial_set());
          for (int t = 0; t < data.steps(); ++t) {
            if (estimator->Update(data.observations.col(t)) == StepStatus::kInconsistent) {
              ++flagged;
            }
            estimator->Predict(data.inputs.col(t));
          }
        }
        EXPECT_EQ(flagged, 0) << name << " on " << s.name << " under " << generator_name;
      }
    }
  }
}

}  // namespace
}  // namespace bb
