// Monte Carlo aggregation: from the step records of one cell's trials to its CellSummary.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "bb/core/belief.h"
#include "bb/core/records.h"
#include "bb/core/serialize_fields.h"
#include "bb/core/trial_records.h"
#include "bb/verify/timing_histogram.h"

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
// to an accumulator on its worker and merge them in trial order, whatever thread ran which trial.
// The memory it holds is bounded independently of the number of steps (the timings go into a
// TimingHistogram of at most TimingHistogram::kMaxBuckets buckets).
class CellAccumulator {
 public:
  // Adds one trial's records (in step order); its trial index is trials() before the call.
  void AddTrial(std::span<const StepRecord> records);
  // The streaming form of AddTrial for an accumulator of one trial: on an empty accumulator, or
  // one that so far holds only AddStep()s, adds the next record of that trial (in step order).
  // AddStep over a trial's records equals AddTrial of them, with O(1) memory per step. Throws
  // std::logic_error on an accumulator that holds other trials.
  void AddStep(const StepRecord& record);
  // Makes room for a trial of `steps` steps, so that AddStep-ing them allocates nothing (the
  // timing histogram's buckets).
  void ReserveSteps(std::int64_t steps);
  // Adds everything `other` accumulated (its trials after this one's: their indices, in the first
  // miss, are offset by this accumulator's trials()).
  void Merge(const CellAccumulator& other);
  std::int64_t trials() const { return trials_; }
  std::int64_t steps() const { return steps_; }

  // The summary over every trial added so far:
  //  - steps (in total); misses: steps whose finite set provably did not contain the truth
  //    (verdict kMissed); unresolved_steps (verdict kUnresolved) and diverged_steps (status
  //    kDiverged) are counted apart. containment_rate = contained steps / steps (1 with no
  //    steps), so unresolved and diverged steps count as not contained, and its Clopper-Pearson
  //    interval at kContainmentConfidence;
  //  - max_distance: the largest normalised distance (NaN distances, i.e. unknown truth or an
  //    undefined distance, are skipped; +infinity when a truth fell off a degenerate set's range);
  //  - mean_trace and max_trace over the steps whose belief is finite (diverged steps have no
  //    trace; NaN when there is no such step);
  //  - rmse = sqrt(mean |c - x|^2) over the steps with a known truth and a finite belief (NaN
  //    when there are none);
  //  - counts of inconsistent, degenerate, solver-failed and diverged steps;
  //  - ns_median and ns_p99 of the per-step wall time (TimingHistogram::Quantile: Quantile()'s
  //    definition within a relative 0.4 %; NaN without steps);
  //  - guarantee_held: a guaranteed estimator held its guarantee when it had no miss and no
  //    inconsistent, unresolved or diverged step (the suites simulate noise inside the declared
  //    bounds, so "the data are impossible" is a broken promise, and a step that cannot be
  //    verified or whose set is not finite is not a kept one); a confidence set at level p when
  //    p <= ci_high (the observed rate, with unresolved and diverged steps as misses, is not
  //    significantly below p at the 95 % level);
  //  - first_miss: see CellSummary.
  CellSummary Finish(const CellLabels& labels) const;

  // Everything accumulated so far as the figures of trial `trial` (meant for an accumulator of
  // one trial: the runner's per-trial rows), with Finish()'s definitions; ns_mean is the mean
  // wall time per step (NaN without steps).
  TrialFigures AsTrial(std::int64_t trial) const;

  // Every member, for Boost.Serialization (the runner sends accumulators between MPI ranks, and
  // the results must not depend on where a trial ran, so the round trip is exact). Only the
  // translation unit that instantiates it needs Boost's headers. A member added below must be
  // added here too (the two-rank test compares every figure with a single process's).
  template <typename Archive>
  void serialize(Archive& archive, unsigned /*version*/) {
    SerializeFields(archive, trials_, steps_, misses_, not_contained_, truth_steps_, finite_steps_,
                    inconsistent_, degenerate_, solver_failed_, diverged_, unresolved_,
                    max_distance_, trace_sum_, max_trace_, squared_error_sum_, nanoseconds_,
                    nanoseconds_sum_, first_.miss, first_.inconsistent, first_.unresolved,
                    first_.diverged);
  }

 private:
  // The first step of each kind that can fail a verdict, in (trial, t) order.
  struct FirstSteps {
    std::optional<MissLocation> miss, inconsistent, unresolved, diverged;
  };

  std::int64_t trials_ = 0;
  std::int64_t steps_ = 0;
  std::int64_t misses_ = 0;
  std::int64_t not_contained_ = 0;
  std::int64_t truth_steps_ = 0;
  std::int64_t finite_steps_ = 0;
  std::int64_t inconsistent_ = 0;
  std::int64_t degenerate_ = 0;
  std::int64_t solver_failed_ = 0;
  std::int64_t diverged_ = 0;
  std::int64_t unresolved_ = 0;
  double max_distance_ = 0;
  double trace_sum_ = 0;
  double max_trace_ = 0;
  double squared_error_sum_ = 0;
  TimingHistogram nanoseconds_;
  std::int64_t nanoseconds_sum_ = 0;  // exact, for AsTrial's mean
  FirstSteps first_;
};

// The summary of one cell whose records, all trials in a fixed order, are `records`; `trials` is
// the number of trials they came from. Same definitions as CellAccumulator::Finish().
CellSummary Summarize(const CellLabels& labels, std::int64_t trials,
                      std::span<const StepRecord> records);

}  // namespace bb
