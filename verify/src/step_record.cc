#include "bb/verify/step_record.h"

#include <fmt/format.h>

#include <limits>
#include <stdexcept>

#include "bb/core/ellipsoid.h"

namespace bb {

StepRecord MakeRecord(const Belief& belief, const VecRef& truth, StepStatus status,
                      std::int64_t nanoseconds, int t) {
  if (truth.size() != belief.set.dim()) {
    throw std::invalid_argument(fmt::format("MakeRecord: truth has {} entries, the belief {}",
                                            truth.size(), belief.set.dim()));
  }
  StepRecord record = MakeRecord(belief, status, nanoseconds, t);
  record.distance = belief.set.NormalizedDistance(truth);
  // Written as "distance <= bound" so that a NaN distance (broken numerics) is a miss, never a
  // silent success.
  record.contained = record.distance <= 1.0 + kContainmentTol;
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
  return record;
}

}  // namespace bb
