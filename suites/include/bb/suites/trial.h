// The trial loop: one estimator over one trajectory, recorded step by step against the truth.
#pragma once

#include <functional>
#include <vector>

#include "bb/core/ellipsoid.h"
#include "bb/core/records.h"
#include "bb/core/trajectory.h"
#include "bb/estimators/estimator.h"

namespace bb {

// Called after the record of each step is taken, with the estimator holding the belief for x_t
// given y_0..y_t (for writing per-step output). Not timed.
using StepObserver = std::function<void(const StepRecord& record, const Estimator& estimator)>;

// Reset(initial_set); then for t = 0..T-1: Update(y_t) (UpdateMissing() where !observed[t]),
// the record of the belief against x_t (verify's MakeRecord, which takes the containment verdict
// and marks a belief that is not finite kDiverged; no truth when the trajectory has none), then
// Predict(u_t) unless t is the last step. A record's status is the worst of the predict into t and
// the update at t (kDiverged overriding both), and its nanoseconds are their wall time
// (core/step_clock.h: steady_clock's, read one time before the predict and one after the update),
// so record t describes exactly the work that produced the belief for x_t.
// Throws std::invalid_argument when the trajectory's sizes do not match the estimator.
// ForEachStep hands each record to `observer` and keeps none (memory independent of the number of
// steps); RunTrial also returns them all.
void ForEachStep(Estimator& estimator, const Trajectory& trajectory, const Ellipsoid& initial_set,
                 const StepObserver& observer);
std::vector<StepRecord> RunTrial(Estimator& estimator, const Trajectory& trajectory,
                                 const Ellipsoid& initial_set,
                                 const StepObserver& observer = nullptr);

}  // namespace bb
