// What the results database keeps below a cell: one row of figures per trial (episode), and, for
// the trials a suite asks for (`record_steps`), one row per step. The runner fills them on its
// workers from the same records that feed the cell's summary.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "bb/core/records.h"

namespace bb {

// One trial (closed loop: one episode) of one cell, with the definitions of CellSummary applied
// to that trial's steps alone.
struct TrialFigures {
  std::int64_t trial = 0;  // 0-based
  std::int64_t steps = 0;
  // Containment; false for a closed-loop cell without an estimator (the figures are then unused).
  bool has_containment = true;
  std::int64_t misses = 0;
  std::int64_t inconsistent_steps = 0;
  std::int64_t unresolved_steps = 0;
  std::int64_t diverged_steps = 0;
  double max_distance = 0;
  double mean_trace = std::numeric_limits<double>::quiet_NaN();
  double rmse = std::numeric_limits<double>::quiet_NaN();
  double ns_mean = std::numeric_limits<double>::quiet_NaN();  // estimator wall time per step
  // Closed loop only.
  double total_return = 0;
  double cost = 0;
  std::int64_t violation_steps = 0;
  std::int64_t shield_interventions = 0;
};

// One step of a recorded trial. NaN stands for "none" (the database stores NULL): no estimator
// in the closed loop, no truth, or an undefined distance.
struct StepFigures {
  std::int64_t trial = 0;
  int t = 0;
  double trace = std::numeric_limits<double>::quiet_NaN();
  double distance = std::numeric_limits<double>::quiet_NaN();
  int contained = -1;  // 1 contained, 0 missed, -1 undecided (unresolved or diverged) or none
  double error_norm = std::numeric_limits<double>::quiet_NaN();  // |centre - truth|
  double ns = std::numeric_limits<double>::quiet_NaN();          // the estimator's wall time
  // Closed loop only: the transition's reward and cost.
  double reward = std::numeric_limits<double>::quiet_NaN();
  double cost = std::numeric_limits<double>::quiet_NaN();
};

// A cell's rows below its summary, in trial order (and t order within a trial).
struct CellRecords {
  int state_dim = 0;  // the scenario's (task's) dimensions; 0 when unknown (it failed to build)
  int obs_dim = 0;
  std::vector<TrialFigures> trials;
  std::vector<StepFigures> steps;  // only the recorded trials'
};

// Frees the step rows' memory once they are stored (clear() alone keeps the capacity).
inline void ReleaseStepRows(CellRecords& records) {
  std::vector<StepFigures>().swap(records.steps);
}

// The step row of `record` in trial `trial` (reward and cost left for the closed loop to fill).
inline StepFigures MakeStepFigures(const StepRecord& record, std::int64_t trial) {
  StepFigures row;
  row.trial = trial;
  row.t = record.t;
  row.trace = record.trace;
  row.distance = record.distance;
  const bool undecided = record.unresolved || record.status == StepStatus::kDiverged;
  row.contained = undecided ? -1 : (record.contained ? 1 : 0);
  row.error_norm = std::sqrt(record.squared_error);
  row.ns = static_cast<double>(record.nanoseconds);
  return row;
}

}  // namespace bb
