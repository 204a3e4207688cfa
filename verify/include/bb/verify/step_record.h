// Taking the per-step record of a belief against the truth.
#pragma once

#include <cstdint>

#include "bb/core/belief.h"
#include "bb/core/containment.h"
#include "bb/core/linalg.h"
#include "bb/core/records.h"
#include "bb/core/step_status.h"

namespace bb {

// True when the belief's centre or shape has a non-finite entry.
bool IsDiverged(const Belief& belief);

// The record of step t: the belief's trace, the truth's normalised distance
// (x - c)^T P^+ (x - c) (Ellipsoid::NormalizedDistance; +infinity off a degenerate set's range),
// the containment verdict (CheckContainment, containment.h: contained, or unresolved, or neither
// for a miss), the squared error |c - x|^2 of the centre, the step's status and its wall time.
// A belief that is not finite gets status kDiverged (whatever `status` says), contained = false
// and NaN trace, distance and squared error. Throws std::invalid_argument when the truth's
// dimension differs from the belief's.
StepRecord MakeRecord(const Belief& belief, const VecRef& truth, StepStatus status,
                      std::int64_t nanoseconds, int t);
// The same record with the containment check on `checker`'s workspace: allocation-free for a
// belief of the checker's dimension (core/containment.h). For the loops that take a record per
// step (the trial loop, the closed-loop runner).
StepRecord MakeRecord(const Belief& belief, const VecRef& truth, StepStatus status,
                      std::int64_t nanoseconds, int t, ContainmentChecker& checker);

// The record of step t when the truth is unknown (logged data without ground truth): distance and
// squared error are NaN and the step counts as contained, unless the belief diverged (as above).
StepRecord MakeRecord(const Belief& belief, StepStatus status, std::int64_t nanoseconds, int t);

}  // namespace bb
