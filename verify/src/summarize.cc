#include "bb/verify/summarize.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "bb/verify/clopper_pearson.h"
#include "bb/verify/quantile.h"

namespace bb {

void CellAccumulator::AddTrial(std::span<const StepRecord> records) {
  CellAccumulator trial;
  trial.trials_ = 1;
  trial.nanoseconds_.reserve(records.size());
  for (const StepRecord& r : records) {
    ++trial.steps_;
    if (!r.contained) ++trial.misses_;
    if (r.status == StepStatus::kInconsistent) ++trial.inconsistent_;
    if (r.status == StepStatus::kDegenerate) ++trial.degenerate_;
    if (r.status == StepStatus::kSolverFailed) ++trial.solver_failed_;
    if (!std::isnan(r.distance)) trial.max_distance_ = std::max(trial.max_distance_, r.distance);
    if (!std::isnan(r.squared_error)) {
      ++trial.truth_steps_;
      trial.squared_error_sum_ += r.squared_error;
    }
    trial.trace_sum_ += r.trace;
    trial.max_trace_ = std::max(trial.max_trace_, r.trace);
    trial.nanoseconds_.push_back(r.nanoseconds);
  }
  Merge(trial);
}

void CellAccumulator::Merge(const CellAccumulator& other) {
  trials_ += other.trials_;
  steps_ += other.steps_;
  misses_ += other.misses_;
  truth_steps_ += other.truth_steps_;
  inconsistent_ += other.inconsistent_;
  degenerate_ += other.degenerate_;
  solver_failed_ += other.solver_failed_;
  max_distance_ = std::max(max_distance_, other.max_distance_);
  trace_sum_ += other.trace_sum_;
  max_trace_ = std::max(max_trace_, other.max_trace_);
  squared_error_sum_ += other.squared_error_sum_;
  nanoseconds_.insert(nanoseconds_.end(), other.nanoseconds_.begin(), other.nanoseconds_.end());
}

CellSummary CellAccumulator::Finish(const CellLabels& labels) const {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  CellSummary s;
  s.scenario = labels.scenario;
  s.noise = labels.noise;
  s.estimator = labels.estimator;
  s.guarantee = labels.guarantee;
  s.level = labels.level;
  s.trials = trials_;
  s.steps = steps_;
  s.misses = misses_;
  s.containment_rate =
      steps_ == 0 ? 1.0 : static_cast<double>(steps_ - misses_) / static_cast<double>(steps_);
  const ProportionInterval ci = ClopperPearson(steps_ - misses_, steps_, kContainmentConfidence);
  s.ci_low = ci.low;
  s.ci_high = ci.high;
  s.max_distance = max_distance_;
  s.mean_trace = steps_ == 0 ? kNaN : trace_sum_ / static_cast<double>(steps_);
  s.max_trace = max_trace_;
  s.rmse =
      truth_steps_ == 0 ? kNaN : std::sqrt(squared_error_sum_ / static_cast<double>(truth_steps_));
  s.inconsistent_steps = inconsistent_;
  s.degenerate_steps = degenerate_;
  s.solver_failed_steps = solver_failed_;
  const std::vector<double> ns = Quantiles(nanoseconds_, {0.5, 0.99});
  s.ns_median = ns[0];
  s.ns_p99 = ns[1];
  s.guarantee_held =
      labels.guarantee == Guarantee::kGuaranteed ? misses_ == 0 : labels.level <= s.ci_high;
  return s;
}

CellSummary Summarize(const CellLabels& labels, std::int64_t trials,
                      std::span<const StepRecord> records) {
  CellAccumulator acc;
  acc.AddTrial(records);
  CellSummary s = acc.Finish(labels);
  s.trials = trials;
  return s;
}

}  // namespace bb
