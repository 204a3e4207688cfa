// CheckNoiseAgainstBounds: data simulated inside the bounds (noise on the bound included) pass, and
// every kind of violation is found at its step: a process noise, an observation noise, the initial
// state, with box and ellipsoidal bounds and a nonlinear model.
#include "bb/verify/noise_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "bb/core/random.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"

namespace bb {
namespace {

Trajectory Simulated(const Scenario& scenario, const std::string& generator, int steps) {
  const auto noise = MakeNoiseGenerator(generator, {});
  Rng rng = MakeRng(11, {StableHash(generator)});
  return Simulate(scenario, *noise, {.steps = steps, .missing_probability = 0.2}, rng);
}

struct ScenarioCase {
  std::string name;
  RawParams params;
};

const std::vector<ScenarioCase>& Scenarios() {
  static const std::vector<ScenarioCase> cases = {
      {"constant-velocity", {}},
      {"random-stable", {{"noise_shape", "ellipsoid"}}},
      {"pendulum", {{"measurement", "position"}}},
      {"van-der-pol", {{"noise_shape", "ellipsoid"}}},
  };
  return cases;
}

TEST(NoiseCheck, NoiseOnItsBoundPasses) {
  for (const ScenarioCase& c : Scenarios()) {
    const auto scenario = MakeScenario(c.name, c.params);
    for (const char* generator : {"boundary", "vertex", "uniform"}) {
      const Trajectory data = Simulated(*scenario, generator, 60);
      EXPECT_TRUE(CheckNoiseAgainstBounds(scenario->model(), data).empty())
          << c.name << " under " << generator;
    }
  }
}

TEST(NoiseCheck, FindsEachViolationAtItsStep) {
  for (const ScenarioCase& c : Scenarios()) {
    const auto scenario = MakeScenario(c.name, c.params);
    const SystemModel& model = scenario->model();
    const Trajectory clean = Simulated(*scenario, "boundary", 30);
    // Three times the largest admissible extent along the first coordinate added to a noise on
    // its bound: the gauge (a norm) is then at least 3 - 1.
    {
      Trajectory data = clean;
      data.states.col(8)(0) += 3 * model.process_noise().half_widths()(0) + 1e-6;
      const std::vector<NoiseViolation> found = CheckNoiseAgainstBounds(model, data);
      // x_8 moved: w_7, and v_8 and w_8 may change too; w_7 comes first.
      ASSERT_FALSE(found.empty()) << c.name;
      EXPECT_EQ(found[0].term, NoiseTerm::kProcess) << c.name;
      EXPECT_EQ(found[0].t, 7) << c.name;
      EXPECT_GT(found[0].gauge, 1) << c.name;
    }
    {
      Trajectory data = clean;
      int t = 12;
      while (!data.observed[static_cast<std::size_t>(t)]) ++t;
      data.observations.col(t)(0) += 2.5 * model.observation_noise().half_widths()(0);
      const std::vector<NoiseViolation> found = CheckNoiseAgainstBounds(model, data);
      ASSERT_EQ(found.size(), 1u) << c.name;
      EXPECT_EQ(found[0].term, NoiseTerm::kObservation) << c.name;
      EXPECT_EQ(found[0].t, t) << c.name;
      EXPECT_GT(found[0].gauge, 1.4) << c.name;
    }
    {
      // x_0 outside the initial set, and the rest of the trajectory re-simulated from it with the
      // clean noise: only the initial state is wrong.
      Trajectory data = clean;
      const Ellipsoid& initial = model.initial_set();
      const double reach = std::sqrt(initial.shape()(0, 0));
      data.states(0, 0) = initial.center()(0) + 1.5 * reach;
      const Vec w0 = clean.states.col(1) - [&] {
        Vec f(model.state_dim());
        model.Propagate(clean.states.col(0), clean.inputs.col(0), f);
        return f;
      }();
      Vec f(model.state_dim());
      model.Propagate(data.states.col(0), data.inputs.col(0), f);
      // v_0 and w_0 as in the clean data: y_0 and x_1 re-derived from the moved x_0.
      Vec h(model.obs_dim()), h_clean(model.obs_dim());
      model.Observe(data.states.col(0), h);
      model.Observe(clean.states.col(0), h_clean);
      data.observations.col(0) = h + (clean.observations.col(0) - h_clean);
      data.states.col(1) = f + w0;
      const std::vector<NoiseViolation> found = CheckNoiseAgainstBounds(model, data);
      ASSERT_FALSE(found.empty()) << c.name;
      EXPECT_EQ(found[0].term, NoiseTerm::kInitialState) << c.name;
      EXPECT_EQ(found[0].t, 0) << c.name;
      EXPECT_GT(found[0].gauge, 1.4) << c.name;
    }
  }
}

TEST(NoiseCheck, ToleratesRoundOffButNotMore) {
  // Scalar, box: x_1 = a x_0 + w_0 with w_0 exactly on its bound q = 0.1, then nudged out by
  // 100 times the allowance (a violation) and by a tenth of it (round-off: no violation).
  const auto scenario = MakeScenario("scalar", {});
  const SystemModel& model = scenario->model();
  Trajectory data;
  data.inputs = Mat::Zero(1, 2);
  data.observations = Mat::Zero(1, 2);
  data.observed = {1, 1};
  data.times = {0, 1};
  data.states = Mat::Zero(1, 2);
  data.states(0, 0) = 0.5;
  const double f = 0.9 * 0.5;
  const double x1 = f + 0.1;
  const double allowance = kNoiseCheckRelTol * (std::abs(x1) + std::abs(f));
  data.observations(0, 0) = 0.5;
  data.observations(0, 1) = x1;
  data.states(0, 1) = x1 + 0.1 * allowance;
  EXPECT_TRUE(CheckNoiseAgainstBounds(model, data).empty());
  data.states(0, 1) = x1 + 100 * allowance + 0.1 * kContainmentTol;
  data.observations(0, 1) = data.states(0, 1);
  const std::vector<NoiseViolation> found = CheckNoiseAgainstBounds(model, data);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].term, NoiseTerm::kProcess);
}

TEST(NoiseCheck, NeedsTheTruth) {
  const auto scenario = MakeScenario("scalar", {});
  Trajectory data = Simulated(*scenario, "uniform", 5);
  data.states.resize(0, 0);
  EXPECT_THROW(CheckNoiseAgainstBounds(scenario->model(), data), std::invalid_argument);
}

}  // namespace
}  // namespace bb
