// sbm's two instances of one filter (estimators/src/set_membership/sbm_estimator.h): the
// fixed-size one that `impl=auto` picks for linear dynamics with n in {2, 3, 4, 6} and the
// dynamic-size one (`impl=dynamic`) must give the same sets and statuses with the optimal gain
// and eta, the optimal gain at a fixed eta and a fixed gain, both bound kinds, missing and
// inconsistent observations; neither may allocate per step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bb/core/error.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/registry.h"
#include "bb/estimators/set_membership/sbm.h"
#include "gaussian_test_support.h"
#include "registry_of.h"
#include "sbm_test_support.h"
#include "set_membership_fixed_size_support.h"
#include "step_allocations.h"

namespace bb {
namespace {

using Case = testing::FixedSizeCase;
using testing::CompareFixedWithDynamic;
using testing::FixedSizeCases;
using testing::GainText;
using testing::Label;
using testing::RandomStable;

// Both instances run the same template code; only Eigen's product kernels differ (unrolled
// fixed-size loops against the dynamic gemv and coefficient-based paths), so sums are taken in
// another order, a few ulps per step. With a fixed eta every step is a closed form but for the
// Jacobi sweeps of the optimal gain, which converge far below their stopping tolerance (measured
// worst over 200 steps: 2e-12 with the optimal gain at eta = 0.4, 2e-15 with a fixed gain); 1e-10
// relative to the matrix's magnitude still catches any algebraic difference, which would show at
// 1e-3 or more.
constexpr double kPathTol = 1e-10;
// The per-step optimal eta is Brent's minimisation over logit(eta) to 30 bits (~1e-9 relative):
// from inputs a few ulps apart the two instances may stop at iterates that far apart, which moves
// the gain, hence the centre, by as much (the trace is stationary there and moves by its square).
// Measured worst over 200 steps: 2.3e-8 (n = 2, p = 2, ellipsoidal bounds); 1e-6 keeps a factor 40.
constexpr double kOptimalEtaPathTol = 1e-6;

const Registry& SbmRegistry() { return testing::RegistryOf<&RegisterSbm>(); }

// The gain modes compared: the per-step optimal gain and eta, the optimal gain at a fixed eta,
// and a fixed gain (half of C's pseudo-inverse: I - K C keeps a stable A stable).
std::vector<std::pair<std::string, RawParams>> GainModes(const SystemModel& model) {
  const Mat& c = model.linear.C;
  const Mat k = 0.5 * c.transpose() * (c * c.transpose()).inverse();
  return {{"optimal", {}},
          {"eta=0.4", {{"eta", "0.4"}}},
          {"fixed gain", {{"gain", "fixed"}, {"gain_matrix", GainText(k)}}}};
}

TEST(SbmFixedSizeTest, EveryFixedSizeMatchesTheDynamicPath) {
  double worst_optimal = 0, worst_fixed_eta = 0;
  for (const char* noise_name : {"uniform", "vertex"}) {
    const auto noise = MakeNoiseGenerator(noise_name, {});
    for (const Case& c : FixedSizeCases()) {
      const auto scenario = RandomStable(c);
      Rng rng = MakeRng(11, {});
      const Trajectory traj = Simulate(*scenario, *noise, {.steps = 200}, rng);
      for (const auto& [mode, params] : GainModes(scenario->model())) {
        const std::string label = Label(c) + " " + mode + " " + noise_name;
        const double deviation =
            CompareFixedWithDynamic(SbmRegistry(), "sbm", params, scenario->model(), traj, label);
        const bool optimal_eta = mode == "optimal";
        EXPECT_LT(deviation, optimal_eta ? kOptimalEtaPathTol : kPathTol) << label;
        double& worst = optimal_eta ? worst_optimal : worst_fixed_eta;
        worst = std::max(worst, deviation);
      }
    }
  }
  std::printf(
      "[ paths ] worst relative deviation fixed vs dynamic: optimal eta %.1e, fixed eta %.1e\n",
      worst_optimal, worst_fixed_eta);
}

// A nonlinear h with linear dynamics takes the fixed-size instance (the linearisation works on
// dynamic sizes, the rest as on a linear model): here C routed through the SmoothMap path.
TEST(SbmFixedSizeTest, NonlinearObservationOnTheFixedSizeInstance) {
  const auto noise = MakeNoiseGenerator("vertex", {});
  for (const Case& c : {Case{4, 2, 1, "box"}, Case{3, 1, 1, "ellipsoid"}}) {
    const auto scenario = RandomStable(c);
    SystemModel model = scenario->model();
    model.observation =
        std::make_shared<testing::LinearSmoothMap>(model.linear.C, Mat(model.obs_dim(), 0));
    Rng rng = MakeRng(5, {});
    const Trajectory traj = Simulate(*scenario, *noise, {.steps = 100}, rng);
    for (const auto& [mode, params] : GainModes(scenario->model())) {
      const std::string label = Label(c) + " nonlinear h " + mode;
      const double deviation =
          CompareFixedWithDynamic(SbmRegistry(), "sbm", params, model, traj, label);
      EXPECT_LT(deviation, mode == "optimal" ? kOptimalEtaPathTol : kPathTol) << label;
    }
  }
}

TEST(SbmFixedSizeTest, ImplParameter) {
  const auto fixed_size = RandomStable({4, 2, 1, "box"});
  EXPECT_NO_THROW(SbmRegistry().Create("sbm", fixed_size->model(), {{"impl", "fixed"}}));
  // n = 5 has no fixed-size instance: `fixed` is refused with the parameter and the size named,
  // `auto` falls back.
  const auto off_list = RandomStable({5, 1, 1, "box"});
  try {
    SbmRegistry().Create("sbm", off_list->model(), {{"impl", "fixed"}});
    ADD_FAILURE() << "impl=fixed accepted for n = 5";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("estimator sbm: impl"), std::string::npos) << message;
    EXPECT_NE(message.find("no fixed-size instance for n = 5"), std::string::npos) << message;
  }
  EXPECT_NO_THROW(SbmRegistry().Create("sbm", off_list->model(), {{"impl", "auto"}}));
  // Nonlinear dynamics always take the dynamic path (pendulum: n = 2).
  const auto pendulum = MakeScenario("pendulum", {});
  try {
    SbmRegistry().Create("sbm", pendulum->model(), {{"impl", "fixed"}});
    ADD_FAILURE() << "impl=fixed accepted for nonlinear dynamics";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("estimator sbm: impl"), std::string::npos) << message;
    EXPECT_NE(message.find("nonlinear dynamics"), std::string::npos) << message;
  }
  EXPECT_NO_THROW(SbmRegistry().Create("sbm", pendulum->model(), {}));
}

TEST(SbmFixedSizeTest, NoHeapAllocationPerStepOnEitherPath) {
  const auto noise = MakeNoiseGenerator("vertex", {});
  for (const Case& c : {Case{4, 2, 2, "box"}, Case{2, 1, 1, "ellipsoid"}, Case{6, 3, 1, "box"}}) {
    const auto scenario = RandomStable(c);
    Rng rng = MakeRng(1, {});
    const Trajectory traj = Simulate(*scenario, *noise, {.steps = 60}, rng);
    for (const char* impl : {"fixed", "dynamic"}) {
      for (auto [mode, params] : GainModes(scenario->model())) {
        params["impl"] = impl;
        auto sbm = SbmRegistry().Create("sbm", scenario->model(), params);
        EXPECT_TRUE(sbm->allocation_free());
        const std::int64_t allocations =
            testing::AllocationsWhileStepping(*sbm, scenario->model().initial_set(), traj);
        EXPECT_EQ(allocations, 0) << Label(c) << " impl=" << impl << " " << mode;
      }
    }
  }
}

}  // namespace
}  // namespace bb
