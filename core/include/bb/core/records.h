// Typed records of what a run did, and the per-cell summary computed from them. Everything the
// reports show is derived from these (nothing is recomputed or re-measured in reports/).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bb/core/belief.h"
#include "bb/core/step_status.h"

namespace bb {

// One step t of one trial, after the update with y_t.
struct StepRecord {
  int t = 0;
  StepStatus status = StepStatus::kOk;  // worst of the predict into t and the update at t
  double trace = 0;                     // tr P of the belief set
  double distance = 0;                  // normalised distance of the truth (NaN without truth)
  bool contained = true;                // distance <= 1 + kContainmentTol (true without truth)
  double squared_error = 0;             // |center - x|^2 (NaN without truth)
  std::int64_t nanoseconds = 0;         // wall time of predict + update for this step
};

// A cell: one scenario x noise x estimator, over all its trials.
struct CellSummary {
  std::string scenario;   // suite label of the scenario entry
  std::string noise;      // noise generator name
  std::string estimator;  // suite label of the estimator entry
  Guarantee guarantee = Guarantee::kGuaranteed;
  double level = 1.0;

  std::int64_t trials = 0;
  std::int64_t steps = 0;
  std::int64_t misses = 0;  // steps whose set did not contain the truth
  double containment_rate = 1.0;
  double ci_low = 0.0;  // Clopper-Pearson 95 % interval of the containment rate
  double ci_high = 1.0;
  double max_distance = 0;
  double mean_trace = 0;
  double max_trace = 0;
  double rmse = 0;  // sqrt(mean |center - x|^2) over all steps
  std::int64_t inconsistent_steps = 0;
  std::int64_t degenerate_steps = 0;
  std::int64_t solver_failed_steps = 0;
  double ns_median = 0;
  double ns_p99 = 0;
  // Guaranteed: no miss. Confidence at level p: p is not above the interval's upper end.
  bool guarantee_held = true;
};

}  // namespace bb
