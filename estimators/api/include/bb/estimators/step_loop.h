// The filtering loop every driver shares: the trial runner, the conformance suite, the gain fit
// and the benchmarks all step an estimator through a trajectory the same way.
#pragma once

#include <cstddef>

#include "bb/core/step_status.h"
#include "bb/core/trajectory.h"
#include "bb/estimators/estimator.h"

namespace bb {

enum class StepPhase { kUpdate, kPredict };

// The update at time t: Update(y_t), or UpdateMissing() where the trajectory has no y_t.
inline StepStatus UpdateAt(Estimator& estimator, const Trajectory& trajectory, int t) {
  return trajectory.observed[static_cast<std::size_t>(t)]
             ? estimator.Update(trajectory.observations.col(t))
             : estimator.UpdateMissing();
}

// The prediction from t to t + 1 with the input u_t.
inline StepStatus PredictFrom(Estimator& estimator, const Trajectory& trajectory, int t) {
  return estimator.Predict(trajectory.inputs.col(t));
}

// For t = 0..T-1: UpdateAt(t), then visit(StepPhase::kUpdate, t, status); then, unless t is the
// last step, PredictFrom(t), then visit(StepPhase::kPredict, t, status). After the update at t
// the estimator holds the belief for x_t given y_0..y_t; after the predict, the one for x_{t+1}.
// The estimator must have been Reset; `visit` returns false to stop early. The visitor runs
// between the calls and nothing else does, so a clock read in it times exactly one call. No
// allocation beyond what the estimator and the visitor make.
template <typename Visit>
void StepThrough(Estimator& estimator, const Trajectory& trajectory, Visit&& visit) {
  const int steps = trajectory.steps();
  for (int t = 0; t < steps; ++t) {
    if (!visit(StepPhase::kUpdate, t, UpdateAt(estimator, trajectory, t))) return;
    if (t + 1 == steps) return;
    if (!visit(StepPhase::kPredict, t, PredictFrom(estimator, trajectory, t))) return;
  }
}

}  // namespace bb
