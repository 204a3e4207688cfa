// The two instances of ekf and of ukf (estimators/src/gaussian/ekf.cc, ukf.cc): the fixed-size one
// that `impl=auto` picks for n in {2, 4} with p in {1, 2} and the dynamic-size one
// (`impl=dynamic`) must give the same beliefs and statuses on linear and nonlinear models, for the
// defaults and a second setting of each (ekf's short-form update, ukf's negative centre weight),
// with missing observations; neither may allocate per step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bb/core/error.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/gaussian/ekf.h"
#include "bb/estimators/gaussian/ukf.h"
#include "bb/estimators/registry.h"
#include "registry_of.h"
#include "step_allocations.h"

namespace bb {
namespace {

// The instances differ only in the order Eigen's kernels add products (unrolled fixed-size loops
// against dynamic gemv/gemm), a few ulps per step; the covariance recursion of a stable filter
// contracts old errors. The worst relative deviation measured over 200 steps is ~1e-15 on the
// linear models and ~1e-13 on the pendulum; 1e-10 keeps three decades of margin and still
// catches an algebraic difference (1e-3 or more).
constexpr double kPathTol = 1e-10;
// With alpha = 1e-3 the sigma points sit 1e-3 standard deviations from the mean, so a map's
// deviations f(m + L_i) - f(m) keep about three digits fewer than the arithmetic (ukf.md), and a
// last-bit difference in m or L shows 1e3 times larger (measured worst: 8e-10 on van-der-pol).
constexpr double kSmallAlphaPathTol = 1e-7;

const Registry& Filters() {
  return testing::RegistryOf<&RegisterExtendedKalmanFilter, &RegisterUnscentedKalmanFilter>();
}

// Each filter's defaults and one other setting that takes another code path.
struct FilterCase {
  std::string name;
  RawParams params;
};

const std::vector<FilterCase>& FilterCases() {
  static const std::vector<FilterCase> cases = {
      {"ekf", {}}, {"ekf", {{"update", "standard"}}}, {"ukf", {}}, {"ukf", {{"alpha", "0.001"}}}};
  return cases;
}

double RelativeDeviation(const Mat& a, const Mat& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

double BeliefDeviation(const Belief& a, const Belief& b) {
  return std::max({RelativeDeviation(a.set.center(), b.set.center()),
                   RelativeDeviation(a.set.shape(), b.set.shape()),
                   RelativeDeviation(a.mean, b.mean),
                   RelativeDeviation(a.covariance, b.covariance)});
}

double CompareOn(const SystemModel& model, const Trajectory& trajectory, const FilterCase& filter,
                 const std::string& label) {
  const RawParams& params = filter.params;
  RawParams fixed_params = params;
  fixed_params["impl"] = "fixed";
  RawParams dynamic_params = params;
  dynamic_params["impl"] = "dynamic";
  auto fixed = Filters().Create(filter.name, model, fixed_params);
  auto dynamic = Filters().Create(filter.name, model, dynamic_params);
  double worst = BeliefDeviation(fixed->belief(), dynamic->belief());
  for (int t = 0; t < trajectory.steps(); ++t) {
    const bool missing = t % 4 == 2;
    const StepStatus a =
        missing ? fixed->UpdateMissing() : fixed->Update(trajectory.observations.col(t));
    const StepStatus b =
        missing ? dynamic->UpdateMissing() : dynamic->Update(trajectory.observations.col(t));
    EXPECT_EQ(a, b) << label << " update at t=" << t;
    worst = std::max(worst, BeliefDeviation(fixed->belief(), dynamic->belief()));
    EXPECT_EQ(fixed->Predict(trajectory.inputs.col(t)), dynamic->Predict(trajectory.inputs.col(t)))
        << label << " predict at t=" << t;
    worst = std::max(worst, BeliefDeviation(fixed->belief(), dynamic->belief()));
  }
  return worst;
}

struct ScenarioCase {
  std::string name;
  RawParams params;
};

std::vector<ScenarioCase> Scenarios() {
  std::vector<ScenarioCase> cases;
  for (int n : {2, 4}) {
    for (int p : {1, 2}) {
      cases.push_back(
          {"random-stable",
           {{"state_dim", std::to_string(n)}, {"obs_dim", std::to_string(p)}, {"input_dim", "1"}}});
    }
  }
  cases.push_back({"constant-velocity", {}});
  cases.push_back({"pendulum", {}});  // nonlinear f, h: the sigma points go through the maps
  cases.push_back({"pendulum", {{"measurement", "position"}}});
  cases.push_back({"van-der-pol", {}});
  return cases;
}

TEST(EkfUkfFixedSizeTest, EveryFixedSizeMatchesTheDynamicPath) {
  const auto noise = MakeNoiseGenerator("uniform", {});
  for (const ScenarioCase& c : Scenarios()) {
    const auto scenario = MakeScenario(c.name, c.params);
    Rng rng = MakeRng(5, {});
    const Trajectory traj = Simulate(*scenario, *noise, {.steps = 200}, rng);
    for (const FilterCase& filter : FilterCases()) {
      // "<scenario> <its params> <filter> <its params>"
      std::string label = c.name;
      for (const auto& [key, value] : c.params) {
        label.append(" ").append(key).append("=").append(value);
      }
      label.append(" ").append(filter.name);
      for (const auto& [key, value] : filter.params) {
        label.append(" ").append(key).append("=").append(value);
      }
      const bool small_alpha = filter.params.count("alpha") > 0;
      EXPECT_LT(CompareOn(scenario->model(), traj, filter, label),
                small_alpha ? kSmallAlphaPathTol : kPathTol)
          << label;
    }
  }
}

TEST(EkfUkfFixedSizeTest, ImplParameter) {
  const auto in_list = MakeScenario("constant-velocity", {});
  const auto off_list =
      MakeScenario("random-stable", {{"state_dim", "3"}, {"obs_dim", "1"}, {"input_dim", "1"}});
  for (const char* name : {"ekf", "ukf"}) {
    EXPECT_NO_THROW(Filters().Create(name, in_list->model(), {{"impl", "fixed"}})) << name;
    try {
      Filters().Create(name, off_list->model(), {{"impl", "fixed"}});
      ADD_FAILURE() << name << ": impl=fixed accepted for n = 3";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("no fixed-size instance for n = 3, p = 1"),
                std::string::npos)
          << e.what();
    }
    EXPECT_NO_THROW(Filters().Create(name, off_list->model(), {{"impl", "auto"}})) << name;
  }
}

TEST(EkfUkfFixedSizeTest, NoHeapAllocationPerStepOnEitherPath) {
  const auto noise = MakeNoiseGenerator("uniform", {});
  for (const char* scenario_name : {"constant-velocity", "pendulum"}) {
    const auto scenario = MakeScenario(scenario_name, {});
    Rng rng = MakeRng(1, {});
    const Trajectory traj = Simulate(*scenario, *noise, {.steps = 50}, rng);
    for (const auto& [filter, impl] :
         {std::pair{"ekf", "fixed"}, {"ekf", "dynamic"}, {"ukf", "fixed"}, {"ukf", "dynamic"}}) {
      auto estimator = Filters().Create(filter, scenario->model(), {{"impl", impl}});
      EXPECT_TRUE(estimator->allocation_free());
      const std::int64_t allocations =
          testing::AllocationsWhileStepping(*estimator, scenario->model().initial_set(), traj);
      EXPECT_EQ(allocations, 0) << scenario_name << " " << filter << " impl=" << impl;
    }
  }
}

}  // namespace
}  // namespace bb
