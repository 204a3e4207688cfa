// Monte Carlo aggregation: from the step records of one cell's trials to its CellSummary.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "bb/core/belief.h"
#include "bb/core/records.h"

namespace bb {

// What identifies a cell in the reports, and the guarantee its estimator claims.
struct CellLabels {
  std::string scenario;   // suite label of the scenario entry
  std::string noise;      // noise generator name
  std::string estimator;  // suite label of the estimator entry
  Guarantee guarantee = Guarantee::kGuaranteed;
  double level = 1.0;  // coverage level of a confidence set; 1 for guaranteed sets
};

// Confidence of the containment-rate interval in every summary.
inline constexpr double kContainmentConfidence = 0.95;

// Accumulates one cell's records trial by trial. Each trial's sums are formed first and then added
// to the totals, so AddTrial(t0), AddTrial(t1), ... and Merge()-ing accumulators that each hold one
// of those trials, in the same order, give bit-identical results: a runner can reduce every trial
// to an accumulator on its worker (keeping 8 bytes per step, the timing, instead of the records)
// and merge them in trial order, whatever thread ran which trial.
class CellAccumulator {
 public:
  // Adds one trial's records (in step order).
  void AddTrial(std::span<const StepRecord> records);
  // Adds everything `other` accumulated (its trials after this one's).
  void Merge(const CellAccumulator& other);
  std::int64_t trials() const { return trials_; }
  std::int64_t steps() const { return steps_; }

  // The summary over every trial added so far:
  //  - steps, misses (records with contained = false), containment_rate = 1 - misses / steps
  //    (1 with no steps) and its Clopper-Pearson interval at kContainmentConfidence;
  //  - max_distance: the largest normalised distance (NaN distances, i.e. unknown truth, are
  //    skipped; +infinity when a truth fell off a degenerate set's range);
  //  - mean_trace and max_trace over all steps;
  //  - rmse = sqrt(mean |c - x|^2) over the steps with a known truth (NaN when there are none);
  //  - counts of inconsistent, degenerate and solver-failed steps;
  //  - ns_median and ns_p99 of the per-step wall time (Quantile(), NaN without steps);
  //  - guarantee_held: a guaranteed estimator held its guarantee when it had no miss; a
  //    confidence set at level p when p <= ci_high (the observed rate is not significantly below
  //    p at the 95 % level).
  CellSummary Finish(const CellLabels& labels) const;

 private:
  std::int64_t trials_ = 0;
  std::int64_t steps_ = 0;
  std::int64_t misses_ = 0;
  std::int64_t truth_steps_ = 0;
  std::int64_t inconsistent_ = 0;
  std::int64_t degenerate_ = 0;
  std::int64_t solver_failed_ = 0;
  double max_distance_ = 0;
  double trace_sum_ = 0;
  double max_trace_ = 0;
  double squared_error_sum_ = 0;
  std::vector<std::int64_t> nanoseconds_;
};

// The summary of one cell whose records, all trials in a fixed order, are `records`; `trials` is
// the number of trials they came from. Same definitions as CellAccumulator::Finish().
CellSummary Summarize(const CellLabels& labels, std::int64_t trials,
                      std::span<const StepRecord> records);

}  // namespace bb
