// Support for the fixed-size against dynamic-size tests of the set-membership filters
// (sm_ellipsoid_fixed_size_test.cc, sbm_fixed_size_test.cc): the random-stable cases, and one run
// of both instances of a filter on the same data with the worst deviation between their sets.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "bb/core/linalg.h"
#include "bb/core/system_model.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/registry.h"

namespace bb::testing {

// A random-stable model: n states, p outputs, m inputs, box or ellipsoidal bounds.
struct FixedSizeCase {
  int n = 0;
  int p = 0;
  int m = 0;
  std::string noise_shape;
};

inline std::string Label(const FixedSizeCase& c) {
  return "n=" + std::to_string(c.n) + " p=" + std::to_string(c.p) + " m=" + std::to_string(c.m) +
         " " + c.noise_shape;
}

inline std::unique_ptr<Scenario> RandomStable(const FixedSizeCase& c) {
  return MakeScenario("random-stable", {{"state_dim", std::to_string(c.n)},
                                        {"obs_dim", std::to_string(c.p)},
                                        {"input_dim", std::to_string(c.m)},
                                        {"noise_shape", c.noise_shape}});
}

// Every case with n in {2, 3, 4, 6} (the fixed sizes), p in {1, 2, 3} up to n, both bound kinds.
inline std::vector<FixedSizeCase> FixedSizeCases() {
  std::vector<FixedSizeCase> cases;
  for (int n : {2, 3, 4, 6}) {
    for (int p : {1, 2, 3}) {
      if (p > n) continue;
      for (const char* shape : {"box", "ellipsoid"}) cases.push_back({n, p, n == 4 ? 2 : 1, shape});
    }
  }
  return cases;
}

// Relative to the magnitude of b; infinite when either is not finite (no NaN to hide in a max).
inline double RelativeDeviation(const Mat& a, const Mat& b) {
  if (!a.allFinite() || !b.allFinite()) return std::numeric_limits<double>::infinity();
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

// Steps the `impl=fixed` and `impl=dynamic` instances of `estimator` (with `params` besides impl)
// through `trajectory` (one observation in five missing, one in eleven pushed far outside its
// bound) and checks the statuses after every call; returns the worst deviation of the sets.
inline double CompareFixedWithDynamic(const Registry& registry, const std::string& estimator,
                                      const RawParams& params, const SystemModel& model,
                                      const Trajectory& trajectory, const std::string& label) {
  RawParams fixed_params = params, dynamic_params = params;
  fixed_params["impl"] = "fixed";
  dynamic_params["impl"] = "dynamic";
  auto fixed = registry.Create(estimator, model, fixed_params);
  auto dynamic = registry.Create(estimator, model, dynamic_params);
  double worst = 0;
  int inconsistent = 0;
  for (int t = 0; t < trajectory.steps(); ++t) {
    Vec y = trajectory.observations.col(t);
    if (t % 11 == 6) y(0) += 1e3;
    const bool missing = t % 5 == 2;
    const StepStatus a = missing ? fixed->UpdateMissing() : fixed->Update(y);
    const StepStatus b = missing ? dynamic->UpdateMissing() : dynamic->Update(y);
    EXPECT_EQ(a, b) << label << " update at t=" << t;
    inconsistent += a == StepStatus::kInconsistent ? 1 : 0;
    const Ellipsoid& ef = fixed->belief().set;
    const Ellipsoid& ed = dynamic->belief().set;
    worst = std::max({worst, RelativeDeviation(ef.center(), ed.center()),
                      RelativeDeviation(ef.shape(), ed.shape())});
    EXPECT_EQ(fixed->Predict(trajectory.inputs.col(t)), dynamic->Predict(trajectory.inputs.col(t)))
        << label << " predict at t=" << t;
    worst = std::max({worst, RelativeDeviation(ef.center(), ed.center()),
                      RelativeDeviation(ef.shape(), ed.shape())});
  }
  EXPECT_GT(inconsistent, 0) << label << ": the pushed observations must be inconsistent";
  return worst;
}

}  // namespace bb::testing
