// kf's two instances of one filter (estimators/src/gaussian/kf.cc): the fixed-size one that
// `impl=auto` picks for the sizes of KalmanFixedSizes() and the dynamic-size one (`impl=dynamic`)
// must give the same beliefs and statuses, including missing observations and a singular
// innovation covariance, and neither may allocate per step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>

#include "bb/core/error.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/gaussian/kf.h"
#include "bb/estimators/registry.h"
#include "gaussian_test_support.h"
#include "step_allocations.h"

namespace bb {
namespace {

// Both instances run the same template code; only Eigen's product kernels differ (fixed-size
// vectorised loops vs the dynamic coefficient-based and gemv paths), so the order of the
// floating-point sums differs. Each step is O(n) operations per entry, a few ulps at n <= 4, and
// the covariance recursion of a stable filter contracts old errors instead of amplifying them:
// the measured worst relative deviation over 200 steps is ~1e-15 (a few ulps). 1e-12 relative to
// the entry's matrix magnitude leaves three decades of margin and still catches any algebraic
// difference, which would show at 1e-3 or more.
constexpr double kPathTol = 1e-12;

using testing::KfRegistry;

std::unique_ptr<Scenario> RandomStable(const KalmanSize& size) {
  return MakeScenario("random-stable", {{"state_dim", std::to_string(size.n)},
                                        {"obs_dim", std::to_string(size.p)},
                                        {"input_dim", std::to_string(size.m)}});
}

std::string Label(const KalmanSize& size) {
  return "n=" + std::to_string(size.n) + " p=" + std::to_string(size.p) +
         " m=" + std::to_string(size.m);
}

// max |a - b| / max(1, max |b|).
double RelativeDeviation(const Mat& a, const Mat& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

double BeliefDeviation(const Belief& a, const Belief& b) {
  return std::max({RelativeDeviation(a.set.center(), b.set.center()),
                   RelativeDeviation(a.set.shape(), b.set.shape()),
                   RelativeDeviation(a.mean, b.mean),
                   RelativeDeviation(a.covariance, b.covariance)});
}

// Steps both instances through `trajectory` (one observation in four missing) and checks the
// statuses and beliefs after every call; returns the worst belief deviation.
double CompareOn(const SystemModel& model, const Trajectory& trajectory, const std::string& form,
                 const std::string& label) {
  auto fixed = KfRegistry().Create("kf", model, {{"impl", "fixed"}, {"update", form}});
  auto dynamic = KfRegistry().Create("kf", model, {{"impl", "dynamic"}, {"update", form}});
  double worst = BeliefDeviation(fixed->belief(), dynamic->belief());
  for (int t = 0; t < trajectory.steps(); ++t) {
    const bool missing = t % 4 == 2;
    const StepStatus a =
        missing ? fixed->UpdateMissing() : fixed->Update(trajectory.observations.col(t));
    const StepStatus b =
        missing ? dynamic->UpdateMissing() : dynamic->Update(trajectory.observations.col(t));
    EXPECT_EQ(a, b) << label << " " << form << " update at t=" << t;
    worst = std::max(worst, BeliefDeviation(fixed->belief(), dynamic->belief()));
    EXPECT_EQ(fixed->Predict(trajectory.inputs.col(t)), dynamic->Predict(trajectory.inputs.col(t)));
    worst = std::max(worst, BeliefDeviation(fixed->belief(), dynamic->belief()));
  }
  return worst;
}

TEST(KalmanFixedSizeTest, EveryFixedSizeMatchesTheDynamicPath) {
  const auto noise = MakeNoiseGenerator("uniform", {});
  ASSERT_FALSE(KalmanFixedSizes().empty());
  for (const KalmanSize& size : KalmanFixedSizes()) {
    const auto scenario = RandomStable(size);
    Rng rng = MakeRng(7, {});
    const Trajectory traj = Simulate(*scenario, *noise, {.steps = 200}, rng);
    for (const char* form : {"joseph", "standard"}) {
      EXPECT_LT(CompareOn(scenario->model(), traj, form, Label(size)), kPathTol)
          << Label(size) << " " << form;
    }
  }
}

TEST(KalmanFixedSizeTest, SingularInnovationCovarianceIsDegenerateOnBothPaths) {
  const auto noise = MakeNoiseGenerator("uniform", {});
  for (const KalmanSize& size : KalmanFixedSizes()) {
    // No noise and a point initial set: S = C Sigma C^T + R = 0 at every step.
    SystemModel model = RandomStable(size)->model();
    model.linear.process_noise = NoiseBound::MakeBox(Vec::Zero(size.n));
    model.linear.observation_noise = NoiseBound::MakeBox(Vec::Zero(size.p));
    model.linear.initial_set = Ellipsoid(size.n);
    const auto scenario = RandomStable(size);
    Rng rng = MakeRng(3, {});
    const Trajectory traj = Simulate(*scenario, *noise, {.steps = 20}, rng);
    auto fixed = KfRegistry().Create("kf", model, {{"impl", "fixed"}});
    EXPECT_EQ(fixed->Update(traj.observations.col(0)), StepStatus::kDegenerate) << Label(size);
    EXPECT_EQ(fixed->belief().set.center(), model.linear.initial_set.center()) << Label(size);
    EXPECT_LT(CompareOn(model, traj, "joseph", Label(size)), kPathTol) << Label(size);
  }
}

TEST(KalmanFixedSizeTest, ImplParameter) {
  const auto in_list = RandomStable(KalmanFixedSizes().front());
  EXPECT_NO_THROW(KfRegistry().Create("kf", in_list->model(), {{"impl", "fixed"}}));
  // n = 3 has no fixed-size instance: `fixed` is refused with the sizes named, `auto` falls back.
  const auto off_list = RandomStable({3, 1, 1});
  try {
    KfRegistry().Create("kf", off_list->model(), {{"impl", "fixed"}});
    ADD_FAILURE() << "impl=fixed accepted for n = 3";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no fixed-size instance for n = 3, p = 1, m = 1"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(KfRegistry().Create("kf", off_list->model(), {{"impl", "auto"}}));
}

TEST(KalmanFixedSizeTest, NoHeapAllocationPerStepOnEitherPath) {
  const auto noise = MakeNoiseGenerator("uniform", {});
  for (const KalmanSize& size : KalmanFixedSizes()) {
    const auto scenario = RandomStable(size);
    Rng rng = MakeRng(1, {});
    const Trajectory traj = Simulate(*scenario, *noise, {.steps = 50}, rng);
    for (const char* impl : {"fixed", "dynamic"}) {
      auto kf = KfRegistry().Create("kf", scenario->model(), {{"impl", impl}});
      EXPECT_TRUE(kf->allocation_free());
      const std::int64_t allocations =
          testing::AllocationsWhileStepping(*kf, scenario->model().initial_set(), traj);
      EXPECT_EQ(allocations, 0) << Label(size) << " impl=" << impl;
    }
  }
}

}  // namespace
}  // namespace bb
