#include "bb/envs/simulate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "bb/core/ellipsoid.h"
#include "bb/core/random.h"

namespace bb {
namespace {

// A statistical check at this many standard errors fails by chance with probability < 1e-6
// (normal approximation); seeds are fixed.
constexpr double kSigmas = 5.0;

std::vector<std::string> GeneratorNames() {
  std::vector<std::string> names;
  for (const auto& info : NoiseGenerators()) names.push_back(info.name);
  return names;
}

struct NamedScenario {
  std::string label;
  std::unique_ptr<Scenario> scenario;
};

std::vector<NamedScenario> TestScenarios() {
  std::vector<NamedScenario> out;
  out.push_back({"constant-velocity", MakeScenario("constant-velocity", {})});
  out.push_back({"scalar", MakeScenario("scalar", {{"input_amplitude", "1"}})});
  out.push_back({"scalar ellipsoid", MakeScenario("scalar", {{"noise_shape", "ellipsoid"}})});
  for (const char* shape : {"box", "ellipsoid"}) {
    out.push_back({std::string("random-stable ") + shape,
                   MakeScenario("random-stable", {{"state_dim", "5"},
                                                  {"input_dim", "2"},
                                                  {"obs_dim", "3"},
                                                  {"noise_shape", shape},
                                                  {"seed", "3"}})});
  }
  return out;
}

TEST(SimulateTest, TrajectoryHasTheDocumentedLayout) {
  const auto scenario = MakeScenario("constant-velocity", {});
  const auto noise = MakeNoiseGenerator("uniform", {});
  Rng rng = MakeRng(1, {});
  const Trajectory traj = Simulate(*scenario, *noise, {.steps = 50}, rng);
  ASSERT_EQ(traj.steps(), 50);
  EXPECT_EQ(traj.states.rows(), 4);
  EXPECT_EQ(traj.states.cols(), 50);
  EXPECT_EQ(traj.inputs.rows(), 2);
  EXPECT_EQ(traj.observations.rows(), 2);
  EXPECT_TRUE(traj.has_truth());
  for (int t = 0; t < 50; ++t) {
    EXPECT_EQ(traj.times[static_cast<std::size_t>(t)], t);
    EXPECT_EQ(traj.observed[static_cast<std::size_t>(t)], 1);
    EXPECT_TRUE(traj.inputs.col(t) == scenario->Input(t)) << t;
  }
  EXPECT_EQ(Simulate(*scenario, *noise, {.steps = 0}, rng).steps(), 0);
}

// Every w_t and v_t, recovered from the trajectory, lies in its bound; x_0 lies in the initial set
// (on its boundary for the worst-case generators). Recovering w_t costs a few roundings of |x|,
// about 1e-15 * |x| / q ~ 1e-13 in gauge here, far below kContainmentTol.
TEST(SimulateTest, NoiseRespectsTheBoundsForEveryGeneratorAndBoundKind) {
  for (const NamedScenario& ns : TestScenarios()) {
    const LinearModel& model = ns.scenario->model().linear;
    for (const std::string& name : GeneratorNames()) {
      const auto noise = MakeNoiseGenerator(name, {});
      Rng rng = MakeRng(17, {StableHash(name), StableHash(ns.label)});
      for (int trial = 0; trial < 3; ++trial) {
        const Trajectory traj = Simulate(*ns.scenario, *noise, {.steps = 60}, rng);
        const double d0 = model.initial_set.NormalizedDistance(traj.states.col(0));
        if (noise->initial_on_boundary()) {
          EXPECT_NEAR(d0, 1.0, kContainmentTol) << ns.label << " " << name;
        } else {
          EXPECT_LE(d0, 1 + kContainmentTol) << ns.label << " " << name;
        }
        double worst_w = 0;
        double worst_v = 0;
        for (int t = 0; t < traj.steps(); ++t) {
          const Vec v = traj.observations.col(t) - model.C * traj.states.col(t);
          worst_v = std::max(worst_v, model.observation_noise.Gauge(v));
          if (t + 1 < traj.steps()) {
            const Vec w = traj.states.col(t + 1) - model.A * traj.states.col(t) -
                          model.B * traj.inputs.col(t);
            worst_w = std::max(worst_w, model.process_noise.Gauge(w));
          }
        }
        EXPECT_LE(worst_w, 1 + kContainmentTol) << ns.label << " " << name;
        EXPECT_LE(worst_v, 1 + kContainmentTol) << ns.label << " " << name;
      }
    }
  }
}

bool SameTrajectory(const Trajectory& a, const Trajectory& b) {
  if (a.observed != b.observed || a.times != b.times) return false;
  if (!(a.states == b.states) || !(a.inputs == b.inputs)) return false;
  for (int t = 0; t < a.steps(); ++t) {
    if (a.observed[static_cast<std::size_t>(t)] &&
        !(a.observations.col(t) == b.observations.col(t))) {
      return false;
    }
  }
  return true;
}

TEST(SimulateTest, DeterministicInTheRngState) {
  const auto scenario = MakeScenario("random-stable", {});
  for (const std::string& name : GeneratorNames()) {
    const auto noise = MakeNoiseGenerator(name, {});
    Rng a = MakeRng(5, {1});
    Rng b = MakeRng(5, {1});
    Rng c = MakeRng(5, {2});
    const SimulationOptions options{.steps = 40, .missing_probability = 0.2};
    const Trajectory ta = Simulate(*scenario, *noise, options, a);
    EXPECT_TRUE(SameTrajectory(ta, Simulate(*scenario, *noise, options, b))) << name;
    EXPECT_FALSE(SameTrajectory(ta, Simulate(*scenario, *noise, options, c))) << name;
  }
}

TEST(SimulateTest, MissingObservationsHaveTheRequestedRateAndKeepTheTruth) {
  const auto scenario = MakeScenario("constant-velocity", {});
  const auto noise = MakeNoiseGenerator("uniform", {});
  const int steps = 4000;
  const double probability = 0.3;
  Rng rng = MakeRng(9, {});
  Rng same = MakeRng(9, {});
  const Trajectory traj =
      Simulate(*scenario, *noise, {.steps = steps, .missing_probability = probability}, rng);
  const Trajectory full = Simulate(*scenario, *noise, {.steps = steps}, same);
  int missing = 0;
  for (int t = 0; t < steps; ++t) {
    if (traj.observed[static_cast<std::size_t>(t)]) {
      EXPECT_TRUE(traj.observations.col(t) == full.observations.col(t)) << t;
    } else {
      ++missing;
      EXPECT_TRUE(traj.observations.col(t).array().isNaN().all()) << t;
    }
  }
  // Binomial(steps, probability).
  const double sd = std::sqrt(steps * probability * (1 - probability));
  EXPECT_NEAR(missing, steps * probability, kSigmas * sd);
  // Common random numbers: the truth does not depend on the missing probability.
  EXPECT_TRUE(traj.states == full.states);

  Rng all_rng = MakeRng(9, {});
  const Trajectory none_observed =
      Simulate(*scenario, *noise, {.steps = 100, .missing_probability = 1.0}, all_rng);
  for (auto observed : none_observed.observed) EXPECT_EQ(observed, 0);
}

TEST(SimulateTest, RejectsInvalidOptions) {
  const auto scenario = MakeScenario("scalar", {});
  const auto noise = MakeNoiseGenerator("uniform", {});
  Rng rng = MakeRng(1, {});
  EXPECT_THROW(Simulate(*scenario, *noise, {.steps = -1}, rng), std::invalid_argument);
  EXPECT_THROW(Simulate(*scenario, *noise, {.steps = 5, .missing_probability = 1.5}, rng),
               std::invalid_argument);
  EXPECT_THROW(Simulate(*scenario, *noise, {.steps = 5, .missing_probability = NAN}, rng),
               std::invalid_argument);
}

TEST(SampleInitialStateTest, UniformInsideWithTheUniformCovarianceOrOnTheBoundary) {
  Mat shape(3, 3);
  shape << 4, 1, 0, 1, 2, 0.5, 0, 0.5, 1;
  const Vec center = (Vec(3) << 1, -2, 3).finished();
  const Ellipsoid set(center, shape);
  Rng rng = MakeRng(33, {});
  const int count = 20000;
  std::vector<Vec> samples;
  for (int i = 0; i < count; ++i) {
    const Vec x = SampleInitialState(set, false, rng);
    ASSERT_LE(set.NormalizedDistance(x), 1 + kContainmentTol);
    samples.push_back(x - center);
    EXPECT_NEAR(set.NormalizedDistance(SampleInitialState(set, true, rng)), 1.0, kContainmentTol);
  }
  // Uniform in an n-ellipsoid E(c, P): mean c, covariance P / (n + 2).
  const Mat expected = shape / 5;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j <= i; ++j) {
      double sum = 0;
      double sum2 = 0;
      for (const Vec& x : samples) {
        sum += x(i) * x(j);
        sum2 += x(i) * x(j) * x(i) * x(j);
      }
      const double mean = sum / count;
      const double se = std::sqrt((sum2 / count - mean * mean) / count);
      EXPECT_NEAR(mean, expected(i, j), kSigmas * se) << i << "," << j;
    }
  }
  // A point set stays the point.
  const Ellipsoid point(3);
  EXPECT_TRUE(SampleInitialState(point, true, rng).isZero());
}

}  // namespace
}  // namespace bb
