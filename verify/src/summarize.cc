#include "bb/verify/summarize.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "bb/verify/clopper_pearson.h"

namespace bb {
namespace {

// Keeps the first location: `first` if set, else `other` with its trial index offset.
void KeepFirst(std::optional<MissLocation>& first, const std::optional<MissLocation>& other,
               std::int64_t trial_offset) {
  if (first || !other) return;
  first = other;
  first->trial += trial_offset;
}

// The earlier (lower trial, then lower t) of the set locations among `candidates`.
std::optional<MissLocation> Earliest(
    std::initializer_list<const std::optional<MissLocation>*> candidates) {
  std::optional<MissLocation> best;
  for (const std::optional<MissLocation>* c : candidates) {
    if (!*c) continue;
    if (!best || (*c)->trial < best->trial || ((*c)->trial == best->trial && (*c)->t < best->t)) {
      best = **c;
    }
  }
  return best;
}

}  // namespace

void CellAccumulator::AddTrial(std::span<const StepRecord> records) {
  CellAccumulator trial;
  for (const StepRecord& r : records) trial.AddStep(r);
  if (records.empty()) trial.trials_ = 1;
  Merge(trial);
}

void CellAccumulator::ReserveSteps(std::int64_t steps) {
  nanoseconds_.Reserve(static_cast<std::size_t>(std::max<std::int64_t>(steps, 0)));
}

void CellAccumulator::AddStep(const StepRecord& r) {
  if (trials_ > 1 || (trials_ == 1 && steps_ == 0)) {
    throw std::logic_error("CellAccumulator::AddStep: the accumulator holds other trials");
  }
  trials_ = 1;
  auto note = [&](std::optional<MissLocation>& first, const char* reason) {
    if (!first) first = MissLocation{0, r.t, r.distance, reason};
  };
  ++steps_;
  const bool diverged = r.status == StepStatus::kDiverged;
  if (!r.contained) ++not_contained_;
  if (diverged) {
    ++diverged_;
    note(first_.diverged, "diverged");
  } else if (r.unresolved) {
    ++unresolved_;
    note(first_.unresolved, "unresolved");
  } else if (!r.contained) {
    ++misses_;
    note(first_.miss, "miss");
  }
  if (r.status == StepStatus::kInconsistent) {
    ++inconsistent_;
    note(first_.inconsistent, "inconsistent");
  }
  if (r.status == StepStatus::kDegenerate) ++degenerate_;
  if (r.status == StepStatus::kSolverFailed) ++solver_failed_;
  if (!std::isnan(r.distance)) max_distance_ = std::max(max_distance_, r.distance);
  if (!diverged) {
    ++finite_steps_;
    trace_sum_ += r.trace;
    max_trace_ = std::max(max_trace_, r.trace);
    if (!std::isnan(r.squared_error)) {
      ++truth_steps_;
      squared_error_sum_ += r.squared_error;
    }
  }
  nanoseconds_.Add(r.nanoseconds);
  nanoseconds_sum_ += r.nanoseconds;
}

void CellAccumulator::Merge(const CellAccumulator& other) {
  KeepFirst(first_.miss, other.first_.miss, trials_);
  KeepFirst(first_.inconsistent, other.first_.inconsistent, trials_);
  KeepFirst(first_.unresolved, other.first_.unresolved, trials_);
  KeepFirst(first_.diverged, other.first_.diverged, trials_);
  trials_ += other.trials_;
  steps_ += other.steps_;
  misses_ += other.misses_;
  not_contained_ += other.not_contained_;
  truth_steps_ += other.truth_steps_;
  finite_steps_ += other.finite_steps_;
  inconsistent_ += other.inconsistent_;
  degenerate_ += other.degenerate_;
  solver_failed_ += other.solver_failed_;
  diverged_ += other.diverged_;
  unresolved_ += other.unresolved_;
  max_distance_ = std::max(max_distance_, other.max_distance_);
  trace_sum_ += other.trace_sum_;
  max_trace_ = std::max(max_trace_, other.max_trace_);
  squared_error_sum_ += other.squared_error_sum_;
  nanoseconds_.Merge(other.nanoseconds_);
  nanoseconds_sum_ += other.nanoseconds_sum_;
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
  const std::int64_t contained = steps_ - not_contained_;
  s.containment_rate =
      steps_ == 0 ? 1.0 : static_cast<double>(contained) / static_cast<double>(steps_);
  const ProportionInterval ci = ClopperPearson(contained, steps_, kContainmentConfidence);
  s.ci_low = ci.low;
  s.ci_high = ci.high;
  s.max_distance = max_distance_;
  s.mean_trace = finite_steps_ == 0 ? kNaN : trace_sum_ / static_cast<double>(finite_steps_);
  s.max_trace = finite_steps_ == 0 ? kNaN : max_trace_;
  s.rmse =
      truth_steps_ == 0 ? kNaN : std::sqrt(squared_error_sum_ / static_cast<double>(truth_steps_));
  s.inconsistent_steps = inconsistent_;
  s.degenerate_steps = degenerate_;
  s.solver_failed_steps = solver_failed_;
  s.diverged_steps = diverged_;
  s.unresolved_steps = unresolved_;
  s.ns_median = nanoseconds_.Quantile(0.5);
  s.ns_p99 = nanoseconds_.Quantile(0.99);
  const bool guaranteed = labels.guarantee == Guarantee::kGuaranteed;
  s.guarantee_held = guaranteed
                         ? misses_ == 0 && inconsistent_ == 0 && unresolved_ == 0 && diverged_ == 0
                         : labels.level <= s.ci_high;
  if (first_.miss) {
    s.first_miss = first_.miss;
  } else if (guaranteed) {
    s.first_miss = Earliest({&first_.inconsistent, &first_.unresolved, &first_.diverged});
  } else {
    s.first_miss = Earliest({&first_.unresolved, &first_.diverged});
  }
  return s;
}

TrialFigures CellAccumulator::AsTrial(std::int64_t trial) const {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  TrialFigures f;
  f.trial = trial;
  f.steps = steps_;
  f.misses = misses_;
  f.inconsistent_steps = inconsistent_;
  f.unresolved_steps = unresolved_;
  f.diverged_steps = diverged_;
  f.max_distance = max_distance_;
  f.mean_trace = finite_steps_ == 0 ? kNaN : trace_sum_ / static_cast<double>(finite_steps_);
  f.rmse =
      truth_steps_ == 0 ? kNaN : std::sqrt(squared_error_sum_ / static_cast<double>(truth_steps_));
  f.ns_mean =
      steps_ == 0 ? kNaN : static_cast<double>(nanoseconds_sum_) / static_cast<double>(steps_);
  return f;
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
