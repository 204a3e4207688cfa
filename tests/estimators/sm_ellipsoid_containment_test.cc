// sm-ellipsoid end to end: the guarantee (zero misses under worst-case noise on random models of
// both bound kinds), the analytic 1-D case, and the documented recovery from inconsistent data.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "bb/core/error.h"
#include "bb/core/random.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/registry.h"

namespace bb {
namespace {

struct Counts {
  int steps = 0;
  int misses = 0;
  int inconsistent = 0;
  double max_distance = 0;
};

// Runs the estimator over `trials` simulated trajectories and counts misses against the truth.
Counts RunTrials(const Scenario& scenario, const std::string& noise_name,
                 const RawParams& estimator_params, int trials, int steps, double missing) {
  const auto noise = MakeNoiseGenerator(noise_name, {});
  auto estimator = BuiltinRegistry().Create("sm-ellipsoid", scenario.model(), estimator_params);
  Counts counts;
  for (int trial = 0; trial < trials; ++trial) {
    Rng rng = MakeRng(99, {StableHash(noise_name), static_cast<std::uint64_t>(trial)});
    const Trajectory traj =
        Simulate(scenario, *noise, {.steps = steps, .missing_probability = missing}, rng);
    estimator->Reset(scenario.model().initial_set());
    for (int t = 0; t < traj.steps(); ++t) {
      const StepStatus status = traj.observed[t] ? estimator->Update(traj.observations.col(t))
                                                 : estimator->UpdateMissing();
      counts.inconsistent += status == StepStatus::kInconsistent ? 1 : 0;
      const double distance = estimator->belief().set.NormalizedDistance(traj.states.col(t));
      counts.max_distance = std::max(counts.max_distance, distance);
      counts.misses += estimator->belief().set.Contains(traj.states.col(t)) ? 0 : 1;
      ++counts.steps;
      estimator->Predict(traj.inputs.col(t));
    }
  }
  return counts;
}

struct GuaranteeCase {
  int n;
  int p;
  std::string bounds;     // "box" or "ellipsoid"
  std::string noise;      // a worst-case generator
  std::string criterion;  // "trace" or "determinant"
};

class SmEllipsoidGuarantee : public ::testing::TestWithParam<GuaranteeCase> {};

// The guarantee of docs/estimators/sm-ellipsoid.md: with noise on the boundary or at the vertices
// of its bounds (the hardest inputs for soundness), the truth is inside the set at every step.
TEST_P(SmEllipsoidGuarantee, NeverMissesUnderWorstCaseNoise) {
  const GuaranteeCase& c = GetParam();
  const auto scenario = MakeScenario("random-stable", {{"state_dim", std::to_string(c.n)},
                                                       {"obs_dim", std::to_string(c.p)},
                                                       {"input_dim", "1"},
                                                       {"noise_shape", c.bounds},
                                                       {"seed", std::to_string(10 + c.n)}});
  const Counts counts =
      RunTrials(*scenario, c.noise, {{"criterion", c.criterion}}, 40, 100, /*missing=*/0.1);
  EXPECT_EQ(counts.misses, 0) << "max distance " << counts.max_distance;
  EXPECT_EQ(counts.inconsistent, 0);
  // The bound is not vacuous: worst-case noise drives the truth close to the boundary.
  EXPECT_GT(counts.max_distance, 0.5);
}

std::vector<GuaranteeCase> GuaranteeCases() {
  std::vector<GuaranteeCase> cases;
  for (auto [n, p] : {std::pair{1, 1}, {2, 1}, {4, 2}, {8, 3}}) {
    for (const char* bounds : {"box", "ellipsoid"}) {
      for (const char* noise : {"boundary", "vertex", "bias"}) {
        for (const char* criterion : {"trace", "determinant"}) {
          cases.push_back({n, p, bounds, noise, criterion});
        }
      }
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(RandomStable, SmEllipsoidGuarantee, ::testing::ValuesIn(GuaranteeCases()),
                         [](const ::testing::TestParamInfo<GuaranteeCase>& param_info) {
                           const GuaranteeCase& c = param_info.param;
                           return "n" + std::to_string(c.n) + "_p" + std::to_string(c.p) + "_" +
                                  c.bounds + "_" + c.noise + "_" + c.criterion;
                         });

TEST(SmEllipsoid, ConstantVelocityNeverMisses) {
  const auto scenario = MakeScenario("constant-velocity", {});
  for (const char* noise : {"boundary", "vertex", "uniform", "sinusoid"}) {
    const Counts counts = RunTrials(*scenario, noise, {}, 30, 150, 0.2);
    EXPECT_EQ(counts.misses, 0) << noise;
  }
}

// In 1-D every set is an interval and both operations are exact interval arithmetic:
// predict [c - h, c + h] -> a c + u +- (|a| h + q); update -> [c - h, c + h] ∩ [y - r, y + r].
TEST(SmEllipsoid, ScalarCaseIsExactIntervalArithmetic) {
  const double a = -0.8, q = 0.1, r = 0.3;
  const auto scenario = MakeScenario("scalar", {{"a", std::to_string(a)},
                                                {"q", std::to_string(q)},
                                                {"r", std::to_string(r)},
                                                {"initial_half_width", "1"}});
  auto estimator = BuiltinRegistry().Create("sm-ellipsoid", scenario->model());
  estimator->Reset(scenario->model().initial_set());
  double lo = -1, hi = 1;
  Rng rng = MakeRng(3, {});
  for (int t = 0; t < 50; ++t) {
    // An observation consistent with the current interval (somewhere in [lo - r, hi + r]).
    const double y = Uniform(rng, lo - r, hi + r);
    ASSERT_EQ(estimator->Update(Vec::Constant(1, y)), StepStatus::kOk) << "t=" << t;
    lo = std::max(lo, y - r);
    hi = std::min(hi, y + r);
    const Ellipsoid& set = estimator->belief().set;
    // Tolerance: the update is computed through the family's formulas in double precision; a
    // relative 1e-9 of the interval width is far above round-off and far below any real error.
    const double tol = 1e-9 * std::max(1.0, hi - lo);
    EXPECT_NEAR(set.center()(0), (lo + hi) / 2, tol) << "t=" << t;
    EXPECT_NEAR(std::sqrt(set.shape()(0, 0)), (hi - lo) / 2, tol) << "t=" << t;
    const double u = 0.05 * t;
    estimator->Predict(Vec::Constant(1, u));
    const double center = a * (lo + hi) / 2 + u;
    const double half = std::abs(a) * (hi - lo) / 2 + q;
    lo = center - half;
    hi = center + half;
    EXPECT_NEAR(estimator->belief().set.center()(0), center, tol) << "t=" << t;
    EXPECT_NEAR(std::sqrt(estimator->belief().set.shape()(0, 0)), half, tol) << "t=" << t;
  }
}

// Data that contradict the bounds: status inconsistent, the predicted set is kept, the filter
// carries on and is sound again on the following consistent data.
TEST(SmEllipsoid, InconsistentObservationKeepsThePredictedSet) {
  for (const char* bounds : {"box", "ellipsoid"}) {
    const auto scenario = MakeScenario(
        "random-stable", {{"state_dim", "3"}, {"obs_dim", "2"}, {"noise_shape", bounds}});
    auto estimator = BuiltinRegistry().Create("sm-ellipsoid", scenario->model());
    estimator->Reset(scenario->model().initial_set());
    estimator->Predict(Vec::Zero(scenario->model().input_dim()));
    const Ellipsoid predicted = estimator->belief().set;
    const Vec far = Vec::Constant(2, 1e3);
    EXPECT_EQ(estimator->Update(far), StepStatus::kInconsistent) << bounds;
    EXPECT_EQ(estimator->status(), StepStatus::kInconsistent);
    EXPECT_EQ(estimator->belief().set.center(), predicted.center()) << bounds;
    EXPECT_EQ(estimator->belief().set.shape(), predicted.shape()) << bounds;
    // A consistent observation afterwards is an ordinary step again.
    const Vec y = scenario->model().linear.C * predicted.center();
    EXPECT_EQ(estimator->Update(y), StepStatus::kOk) << bounds;
    EXPECT_LE(estimator->belief().set.Trace(), predicted.Trace() * (1 + 1e-12)) << bounds;
  }
}

// The update never enlarges the set in the chosen criterion (lambda = 0 is always allowed).
TEST(SmEllipsoid, UpdateNeverIncreasesTheCriterion) {
  const auto scenario = MakeScenario("random-stable", {{"state_dim", "5"}, {"obs_dim", "3"}});
  const auto noise = MakeNoiseGenerator("uniform", {});
  for (const char* criterion : {"trace", "determinant"}) {
    auto estimator =
        BuiltinRegistry().Create("sm-ellipsoid", scenario->model(), {{"criterion", criterion}});
    Rng rng = MakeRng(4, {});
    const Trajectory traj = Simulate(*scenario, *noise, {.steps = 100}, rng);
    estimator->Reset(scenario->model().initial_set());
    for (int t = 0; t < traj.steps(); ++t) {
      const Ellipsoid before = estimator->belief().set;
      estimator->Update(traj.observations.col(t));
      const Ellipsoid& after = estimator->belief().set;
      if (std::string(criterion) == "trace") {
        EXPECT_LE(after.Trace(), before.Trace() * (1 + 1e-12)) << "t=" << t;
      } else {
        EXPECT_LE(after.LogVolume(), before.LogVolume() + 1e-9) << "t=" << t;
      }
      estimator->Predict(traj.inputs.col(t));
    }
  }
}

TEST(SmEllipsoid, BadParameterIsAnInputError) {
  const auto scenario = MakeScenario("scalar", {});
  EXPECT_THROW(
      BuiltinRegistry().Create("sm-ellipsoid", scenario->model(), {{"criterion", "volume"}}),
      InputError);
  EXPECT_THROW(
      BuiltinRegistry().Create("sm-ellipsoid", scenario->model(), {{"det_iterations", "0"}}),
      InputError);
}

}  // namespace
}  // namespace bb
