// The heap allocations of an estimator's steps, for the no-allocation tests of every estimator's
// fixed-size and dynamic-size instances.
#pragma once

#include <cstdint>

#include "bb/core/ellipsoid.h"
#include "bb/core/trajectory.h"
#include "bb/estimators/estimator.h"
#include "support/alloc_counter.h"

namespace bb::testing {

// Reset(initial), then for every t an Update (UpdateMissing at t % 5 == 3, so that path is
// covered too) and a Predict; the operator new and malloc calls they made (alloc_counter.h).
inline std::int64_t AllocationsWhileStepping(Estimator& estimator, const Ellipsoid& initial,
                                             const Trajectory& trajectory) {
  AllocationScope scope;
  estimator.Reset(initial);
  for (int t = 0; t < trajectory.steps(); ++t) {
    if (t % 5 == 3) {
      estimator.UpdateMissing();
    } else {
      estimator.Update(trajectory.observations.col(t));
    }
    estimator.Predict(trajectory.inputs.col(t));
  }
  return scope.count();
}

}  // namespace bb::testing
