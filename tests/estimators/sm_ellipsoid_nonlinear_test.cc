// sm-ellipsoid on nonlinear models (derivations.md §5): zero containment misses on pendulum (all
// three measurements) and van-der-pol under boundary, vertex and uniform noise with box and
// ellipsoid bounds, and a pure linearisation (the same filter with the Lagrange remainder dropped)
// that misses on the same data, so the remainder is what makes the filter sound.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "bb/core/random.h"
#include "bb/core/smooth_map.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/registry.h"

namespace bb {
namespace {

constexpr int kLateStep = 20;

struct Counts {
  int steps = 0;
  int misses = 0;
  int inconsistent = 0;
  int degenerate = 0;
  double max_distance = 0;
  double max_late_distance = 0;  // from step kLateStep on, once the initial set is forgotten
  double trace_sum = 0;
  double mean_trace() const { return steps > 0 ? trace_sum / steps : 0; }
};

// Runs sm-ellipsoid built on `model` over trajectories simulated from `scenario` (the truth always
// follows the scenario's own model) and counts misses against the truth.
Counts RunTrials(const Scenario& scenario, const SystemModel& model, const std::string& noise_name,
                 const RawParams& estimator_params, int trials, int steps, double missing) {
  const auto noise = MakeNoiseGenerator(noise_name, {});
  auto estimator = BuiltinRegistry().Create("sm-ellipsoid", model, estimator_params);
  Counts counts;
  for (int trial = 0; trial < trials; ++trial) {
    Rng rng = MakeRng(2024, {StableHash(noise_name), static_cast<std::uint64_t>(trial)});
    const Trajectory traj =
        Simulate(scenario, *noise, {.steps = steps, .missing_probability = missing}, rng);
    estimator->Reset(model.initial_set());
    for (int t = 0; t < traj.steps(); ++t) {
      const StepStatus status = traj.observed[t] ? estimator->Update(traj.observations.col(t))
                                                 : estimator->UpdateMissing();
      counts.inconsistent += status == StepStatus::kInconsistent ? 1 : 0;
      counts.degenerate += status == StepStatus::kDegenerate ? 1 : 0;
      const Ellipsoid& set = estimator->belief().set;
      const double distance = set.NormalizedDistance(traj.states.col(t));
      counts.max_distance = std::max(counts.max_distance, distance);
      if (t >= kLateStep) counts.max_late_distance = std::max(counts.max_late_distance, distance);
      counts.misses += set.Contains(traj.states.col(t)) ? 0 : 1;
      counts.trace_sum += set.Trace();
      ++counts.steps;
      const StepStatus predicted = estimator->Predict(traj.inputs.col(t));
      counts.degenerate += predicted == StepStatus::kDegenerate ? 1 : 0;
    }
  }
  return counts;
}

struct NonlinearCase {
  std::string scenario;     // pendulum or van-der-pol
  std::string measurement;  // pendulum only: angle, horizontal, position
  std::string bounds;       // box or ellipsoid
  std::string noise;
  std::string criterion;
  int trials;

  RawParams ScenarioParams() const {
    RawParams raw = {{"noise_shape", bounds}};
    if (!measurement.empty()) raw["measurement"] = measurement;
    return raw;
  }
  std::string Name() const {
    std::string name = scenario + (measurement.empty() ? "" : "_" + measurement) + "_" + bounds +
                       "_" + noise + "_" + criterion;
    for (char& ch : name) ch = ch == '-' ? '_' : ch;
    return name;
  }
};

void PrintTo(const NonlinearCase& c, std::ostream* os) { *os << c.Name(); }

class SmEllipsoidNonlinearGuarantee : public ::testing::TestWithParam<NonlinearCase> {};

// The guarantee on nonlinear models: zero misses (normalised distance <= 1 + kContainmentTol).
TEST_P(SmEllipsoidNonlinearGuarantee, NeverMisses) {
  const NonlinearCase& c = GetParam();
  const auto scenario = MakeScenario(c.scenario, c.ScenarioParams());
  const Counts counts = RunTrials(*scenario, scenario->model(), c.noise,
                                  {{"criterion", c.criterion}}, c.trials, 150, /*missing=*/0.1);
  EXPECT_EQ(counts.misses, 0) << "max distance " << counts.max_distance;
  EXPECT_EQ(counts.inconsistent, 0);
  EXPECT_EQ(counts.degenerate, 0);
  // Not vacuous: long after the start the truth still reaches well into the set's outer part (a
  // set inflated tenfold in every direction would keep it below 0.1). Outer bounds of sums are
  // conservative, so under worst-case noise it reaches 0.4 to 0.85 here, under uniform noise
  // 0.2 to 0.4.
  EXPECT_GT(counts.max_late_distance, c.noise == "uniform" ? 0.15 : 0.3);
  std::printf(
      "[ figures  ] %s: %d steps, %d misses, max distance %.4f (%.4f from step %d), "
      "mean trace %.5g\n",
      c.Name().c_str(), counts.steps, counts.misses, counts.max_distance, counts.max_late_distance,
      kLateStep, counts.mean_trace());
}

std::vector<NonlinearCase> Cases() {
  std::vector<NonlinearCase> cases;
  const std::vector<std::pair<std::string, std::string>> configs = {{"pendulum", "angle"},
                                                                    {"pendulum", "horizontal"},
                                                                    {"pendulum", "position"},
                                                                    {"van-der-pol", ""}};
  for (const auto& [scenario, measurement] : configs) {
    for (const char* bounds : {"box", "ellipsoid"}) {
      for (const char* noise : {"boundary", "vertex", "uniform"}) {
        cases.push_back({scenario, measurement, bounds, noise, "trace", 200});
      }
      // The min-determinant prediction and update, on fewer trials (it iterates per step).
      cases.push_back({scenario, measurement, bounds, "boundary", "determinant", 50});
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Scenarios, SmEllipsoidNonlinearGuarantee, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<NonlinearCase>& param_info) {
                           return param_info.param.Name();
                         });

// The map with its Hessian bound replaced by zero: what a pure linearisation (an extended
// set-membership filter without the remainder) would use. Local to this test, never in the
// product.
class WithoutRemainder final : public SmoothMap {
 public:
  explicit WithoutRemainder(std::shared_ptr<const SmoothMap> map)
      : SmoothMap(map->state_dim(), map->input_dim(), map->out_dim()), map_(std::move(map)) {}
  void Evaluate(const VecRef& x, const VecRef& u, Eigen::Ref<Vec> out) const override {
    map_->Evaluate(x, u, out);
  }
  void Jacobian(const VecRef& x, const VecRef& u, Eigen::Ref<Mat> jac) const override {
    map_->Jacobian(x, u, jac);
  }
  void HessianBound(const VecRef& /*center*/, const VecRef& /*delta*/, const VecRef& /*u*/,
                    Eigen::Ref<Mat> bound) const override {
    bound.setZero();
  }

 private:
  std::shared_ptr<const SmoothMap> map_;
};

SystemModel DropRemainder(SystemModel model) {
  if (model.dynamics) model.dynamics = std::make_shared<WithoutRemainder>(model.dynamics);
  if (model.observation) model.observation = std::make_shared<WithoutRemainder>(model.observation);
  return model;
}

// Strongly nonlinear settings: a wide initial set around a large swing measured through l sin,
// and a stiffer Van der Pol oscillator from a wide initial set. The sound filter never misses on
// them; the pure linearisation does, on the very same trajectories.
TEST(SmEllipsoidNonlinear, TheRemainderIsWhatMakesItSound) {
  struct Setting {
    std::string scenario;
    RawParams params;
  };
  const std::vector<Setting> settings = {
      {"pendulum",
       {{"measurement", "horizontal"}, {"initial_angle", "0.8"}, {"initial_angle_radius", "0.4"}}},
      {"van-der-pol", {{"mu", "2"}, {"initial_radius", "0.5"}}},
  };
  for (const auto& setting : settings) {
    const auto scenario = MakeScenario(setting.scenario, setting.params);
    for (const char* noise : {"boundary", "vertex"}) {
      const Counts sound = RunTrials(*scenario, scenario->model(), noise, {}, 100, 150, 0.0);
      const Counts linearised =
          RunTrials(*scenario, DropRemainder(scenario->model()), noise, {}, 100, 150, 0.0);
      EXPECT_EQ(sound.misses, 0) << setting.scenario << " " << noise;
      EXPECT_GT(linearised.misses, 0) << setting.scenario << " " << noise;
      EXPECT_GT(linearised.max_distance, 1.01) << setting.scenario << " " << noise;
      std::printf(
          "[ figures  ] %s %s: sound %d misses (max distance %.4f, mean trace %.5g); "
          "without remainder %d misses (max distance %.4f, mean trace %.5g)\n",
          setting.scenario.c_str(), noise, sound.misses, sound.max_distance, sound.mean_trace(),
          linearised.misses, linearised.max_distance, linearised.mean_trace());
    }
  }
}

TEST(SmEllipsoidNonlinear, IsRegisteredAsAcceptingNonlinearModels) {
  EXPECT_TRUE(BuiltinRegistry().Info("sm-ellipsoid").accepts_nonlinear);
  const auto scenario = MakeScenario("pendulum", {{"measurement", "horizontal"}});
  EXPECT_NO_THROW(BuiltinRegistry().Create("sm-ellipsoid", scenario->model()));
}

}  // namespace
}  // namespace bb
