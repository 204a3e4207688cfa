#include "bb/verify/step_record.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "bb/core/containment.h"

namespace bb {

bool IsDiverged(const Belief& belief) {
  return !belief.set.center().allFinite() || !belief.set.shape().allFinite();
}

StepRecord MakeRecord(const Belief& belief, const VecRef& truth, StepStatus status,
                      std::int64_t nanoseconds, int t) {
  ContainmentChecker checker(belief.set.dim());
  return MakeRecord(belief, truth, status, nanoseconds, t, checker);
}

StepRecord MakeRecord(const Belief& belief, const VecRef& truth, StepStatus status,
                      std::int64_t nanoseconds, int t, ContainmentChecker& checker) {
  if (truth.size() != belief.set.dim()) {
    throw std::invalid_argument(fmt::format("MakeRecord: truth has {} entries, the belief {}",
                                            truth.size(), belief.set.dim()));
  }
  // The check finds a belief that is not finite itself (unresolved, NaN distance, after one pass
  // over it): only then is it worth asking whether the belief diverged.
  const ContainmentCheck check = checker.Check(belief.set, truth);
  if (std::isnan(check.distance) && IsDiverged(belief)) {
    return MakeRecord(belief, status, nanoseconds, t);  // contains nothing, no distance
  }
  StepRecord record;
  record.t = t;
  record.status = status;
  record.trace = belief.set.Trace();
  record.nanoseconds = nanoseconds;
  record.distance = check.distance;
  record.contained = check.verdict == Containment::kContained;
  record.unresolved = check.verdict == Containment::kUnresolved;
  record.squared_error = (belief.set.center() - truth).squaredNorm();
  return record;
}

StepRecord MakeRecord(const Belief& belief, StepStatus status, std::int64_t nanoseconds, int t) {
  StepRecord record;
  record.t = t;
  record.status = status;
  record.trace = belief.set.Trace();
  record.distance = std::numeric_limits<double>::quiet_NaN();
  record.contained = true;
  record.squared_error = std::numeric_limits<double>::quiet_NaN();
  record.nanoseconds = nanoseconds;
  // The one place every recorded step goes through: a belief that is not finite is diverged,
  // whatever status the estimator gave it, and contains nothing (its trace is not reported).
  if (IsDiverged(belief)) {
    record.status = StepStatus::kDiverged;
    record.contained = false;
    record.trace = std::numeric_limits<double>::quiet_NaN();
  }
  return record;
}

}  // namespace bb
