#include "bb/suites/trial.h"

#include <fmt/format.h>

#include <stdexcept>

#include "bb/core/containment.h"
#include "bb/core/step_clock.h"
#include "bb/estimators/step_loop.h"
#include "bb/verify/step_record.h"

namespace bb {
namespace {

void CheckShape(const char* what, const Mat& m, int rows, int cols) {
  if (m.rows() != rows || m.cols() != cols) {
    throw std::invalid_argument(fmt::format("RunTrial: {} is {} x {}, expected {} x {}", what,
                                            m.rows(), m.cols(), rows, cols));
  }
}

}  // namespace

void ForEachStep(Estimator& estimator, const Trajectory& trajectory, const Ellipsoid& initial_set,
                 const StepObserver& observer) {
  const int steps = trajectory.steps();
  CheckShape("inputs", trajectory.inputs, estimator.input_dim(), steps);
  CheckShape("observations", trajectory.observations, estimator.obs_dim(), steps);
  if (trajectory.has_truth()) {
    CheckShape("states", trajectory.states, estimator.state_dim(), steps);
  }

  estimator.Reset(initial_set);
  // Sized once per trial, so that taking the records allocates nothing per step.
  ContainmentChecker checker(estimator.state_dim());
  // Record t covers the predict into t and the update at t: both statuses and both durations.
  // The clock (StepClock) is read twice a step: before the predict into t (before the update at
  // 0) and after the update at t. Between the two calls only StepThrough's visit of the predict
  // runs, which keeps its status; the record and the observer lie outside the timed span.
  const bool truth = trajectory.has_truth();
  StepStatus predict_status = StepStatus::kOk;
  StepClock::Reading start = StepClock::Now();
  StepThrough(estimator, trajectory, [&](StepPhase phase, int t, StepStatus status) {
    if (phase == StepPhase::kPredict) {
      predict_status = status;
      return true;
    }
    const std::int64_t ns = StepClock::Nanoseconds(start, StepClock::Now());
    const StepStatus worst = Worst(predict_status, status);
    const StepRecord record =
        truth ? MakeRecord(estimator.belief(), trajectory.states.col(t), worst, ns, t, checker)
              : MakeRecord(estimator.belief(), worst, ns, t);
    if (observer) observer(record, estimator);
    start = StepClock::Now();
    return true;
  });
}

std::vector<StepRecord> RunTrial(Estimator& estimator, const Trajectory& trajectory,
                                 const Ellipsoid& initial_set, const StepObserver& observer) {
  std::vector<StepRecord> records;
  records.reserve(static_cast<std::size_t>(trajectory.steps()));
  ForEachStep(estimator, trajectory, initial_set,
              [&](const StepRecord& record, const Estimator& e) {
                records.push_back(record);
                if (observer) observer(record, e);
              });
  return records;
}

}  // namespace bb
