// sm-ellipsoid's two instances of one filter (estimators/src/set_membership/sm_ellipsoid.cc): the
// fixed-size one that `impl=auto` picks for linear dynamics with n in {2, 3, 4, 6} and the
// dynamic-size one (`impl=dynamic`) must give the same sets and statuses for both criteria, both
// bound kinds, missing and inconsistent observations; neither may allocate per step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "bb/core/error.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/registry.h"
#include "bb/estimators/set_membership/sm_ellipsoid.h"
#include "registry_of.h"
#include "set_membership_fixed_size_support.h"
#include "step_allocations.h"

namespace bb {
namespace {

// Both instances run the same template code; only Eigen's product kernels differ (unrolled
// fixed-size loops against the dynamic gemv and coefficient-based paths), so sums are taken in
// another order, a few ulps per step at n <= 6. With the min-trace criterion and box bounds every
// step is a closed form and the recursion of a stable model does not amplify those (measured worst
// over 200 steps: 2e-15); 1e-10 relative to the matrix's magnitude still catches any algebraic
// difference, which would show at 1e-3 or more.
constexpr double kPathTol = 1e-10;
// The min-determinant prediction is a fixed-point iteration that stops once no weight changes by
// more than 1e-10 (relative): from inputs a few ulps apart the two instances may stop one
// iteration apart, with weights up to ~1e-10 apart, and the recursion carries that forward (the
// worst measured over 200 steps: 2.7e-7, at n = 6). 1e-5 still catches an algebraic difference.
constexpr double kDeterminantPathTol = 1e-5;
// With ellipsoidal observation bounds the update minimises over lambda numerically (a grid, then
// safeguarded Newton, intersection.h), another iteration with its own stopping rule: in a build
// with FMA the two instances' inputs differ in the last bits and may stop it at iterates ~1e-10
// apart (measured worst: 5e-10, native build). 1e-7 keeps a factor 200.
constexpr double kIterativeUpdatePathTol = 1e-7;

const Registry& SmRegistry() { return testing::RegistryOf<&RegisterSmEllipsoid>(); }

using Case = testing::FixedSizeCase;
using testing::CompareFixedWithDynamic;
using testing::FixedSizeCases;
using testing::Label;
using testing::RandomStable;

TEST(SmEllipsoidFixedSizeTest, EveryFixedSizeMatchesTheDynamicPath) {
  double worst_trace = 0, worst_determinant = 0;
  for (const char* noise_name : {"uniform", "vertex"}) {
    const auto noise = MakeNoiseGenerator(noise_name, {});
    for (const Case& c : FixedSizeCases()) {
      const auto scenario = RandomStable(c);
      Rng rng = MakeRng(11, {});
      const Trajectory traj = Simulate(*scenario, *noise, {.steps = 200}, rng);
      for (const char* criterion : {"trace", "determinant"}) {
        const bool trace = std::string(criterion) == "trace";
        const double deviation =
            CompareFixedWithDynamic(SmRegistry(), "sm-ellipsoid", {{"criterion", criterion}},
                                    scenario->model(), traj, Label(c) + " " + criterion);
        const double tol = !trace                         ? kDeterminantPathTol
                           : c.noise_shape == "ellipsoid" ? kIterativeUpdatePathTol
                                                          : kPathTol;
        EXPECT_LT(deviation, tol) << Label(c) << " " << criterion << " " << noise_name;
        double& worst = trace ? worst_trace : worst_determinant;
        worst = std::max(worst, deviation);
      }
    }
  }
  std::printf("[ paths ] worst relative deviation fixed vs dynamic: trace %.1e, determinant %.1e\n",
              worst_trace, worst_determinant);
}

TEST(SmEllipsoidFixedSizeTest, ImplParameter) {
  const auto fixed_size = RandomStable({4, 2, 1, "box"});
  EXPECT_NO_THROW(SmRegistry().Create("sm-ellipsoid", fixed_size->model(), {{"impl", "fixed"}}));
  // n = 5 has no fixed-size instance: `fixed` is refused with the size named, `auto` falls back.
  const auto off_list = RandomStable({5, 1, 1, "box"});
  try {
    SmRegistry().Create("sm-ellipsoid", off_list->model(), {{"impl", "fixed"}});
    ADD_FAILURE() << "impl=fixed accepted for n = 5";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no fixed-size instance for n = 5"), std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(SmRegistry().Create("sm-ellipsoid", off_list->model(), {{"impl", "auto"}}));
  // Nonlinear dynamics always take the dynamic path (pendulum: n = 2).
  const auto pendulum = MakeScenario("pendulum", {});
  try {
    SmRegistry().Create("sm-ellipsoid", pendulum->model(), {{"impl", "fixed"}});
    ADD_FAILURE() << "impl=fixed accepted for nonlinear dynamics";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nonlinear dynamics"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(SmRegistry().Create("sm-ellipsoid", pendulum->model(), {}));
}

TEST(SmEllipsoidFixedSizeTest, NoHeapAllocationPerStepOnEitherPath) {
  const auto noise = MakeNoiseGenerator("vertex", {});
  for (const Case& c : {Case{4, 2, 2, "box"}, Case{2, 1, 1, "ellipsoid"}}) {
    const auto scenario = RandomStable(c);
    Rng rng = MakeRng(1, {});
    const Trajectory traj = Simulate(*scenario, *noise, {.steps = 60}, rng);
    for (const char* impl : {"fixed", "dynamic"}) {
      for (const char* criterion : {"trace", "determinant"}) {
        auto sm = SmRegistry().Create("sm-ellipsoid", scenario->model(),
                                      {{"impl", impl}, {"criterion", criterion}});
        EXPECT_TRUE(sm->allocation_free());
        const std::int64_t allocations =
            testing::AllocationsWhileStepping(*sm, scenario->model().initial_set(), traj);
        EXPECT_EQ(allocations, 0) << Label(c) << " impl=" << impl << " " << criterion;
      }
    }
  }
}

}  // namespace
}  // namespace bb
