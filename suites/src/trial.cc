#include "bb/suites/trial.h"

#include <fmt/format.h>

#include <chrono>
#include <stdexcept>

#include "bb/core/containment.h"
#include "bb/estimators/step_loop.h"
#include "bb/verify/step_record.h"

namespace bb {
namespace {

using Clock = std::chrono::steady_clock;

std::int64_t Nanoseconds(Clock::time_point start, Clock::time_point end) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(end - start).count();
}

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
  StepStatus predict_status = StepStatus::kOk;
  std::int64_t predict_ns = 0;
  Clock::time_point start = Clock::now();
  StepThrough(estimator, trajectory, [&](StepPhase phase, int t, StepStatus status) {
    const std::int64_t call_ns = Nanoseconds(start, Clock::now());
    if (phase == StepPhase::kPredict) {
      predict_status = status;
      predict_ns = call_ns;
    } else {
      const StepStatus worst = Worst(predict_status, status);
      const std::int64_t ns = predict_ns + call_ns;
      const StepRecord record =
          trajectory.has_truth()
              ? MakeRecord(estimator.belief(), trajectory.states.col(t), worst, ns, t, checker)
              : MakeRecord(estimator.belief(), worst, ns, t);
      if (observer) observer(record, estimator);
    }
    start = Clock::now();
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
