// Taking the per-step record of a belief against the truth.
#pragma once

#include <cstdint>

#include "bb/core/belief.h"
#include "bb/core/linalg.h"
#include "bb/core/records.h"
#include "bb/core/step_status.h"

namespace bb {

// The record of step t: the belief's trace, the truth's normalised distance
// (x - c)^T P^+ (x - c) (Ellipsoid::NormalizedDistance; +infinity off a degenerate set's range),
// contained = distance <= 1 + kContainmentTol (a NaN distance counts as a miss), the squared error
// |c - x|^2 of the centre, the step's status and its wall time. Throws std::invalid_argument when
// the truth's dimension differs from the belief's.
StepRecord MakeRecord(const Belief& belief, const VecRef& truth, StepStatus status,
                      std::int64_t nanoseconds, int t);

// The record of step t when the truth is unknown (logged data without ground truth): distance and
// squared error are NaN and the step counts as contained.
StepRecord MakeRecord(const Belief& belief, StepStatus status, std::int64_t nanoseconds, int t);

}  // namespace bb
