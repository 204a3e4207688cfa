// summary.csv: one row per cell (scenario entry x estimator entry).
#pragma once

#include <string>
#include <vector>

#include "bb/reports/report.h"

namespace bb {

// The header of summary.csv, in order (see docs/file-formats.md):
//   scenario, scenario_type, scenario_params, noise, noise_params, missing_probability,
//   estimator, estimator_type, estimator_params, guarantee, level, trials, total_steps, misses,
//   containment_rate, ci_low, ci_high, max_distance, mean_trace, max_trace, rmse,
//   inconsistent_steps, degenerate_steps, solver_failed_steps, diverged_steps, unresolved_steps,
//   ns_median, ns_p99, guarantee_held, error
// total_steps is the total over the cell's trials (the suite's "steps" is per trial).
// *_params are "name=value" pairs joined by ";" (canonical values, defaults included). Numbers are
// round-trip exact (FormatNumber: "inf"/"nan" for the non-finite), guarantee_held is true/false,
// error is empty for a cell that ran; for a cell that failed the statistics columns are empty.
const std::vector<std::string>& SummaryCsvColumns();

// The header of a closed-loop suite's summary.csv (see docs/file-formats.md):
//   task, task_type, task_params, noise, noise_params, estimator, estimator_type,
//   estimator_params, policy, policy_type, policy_params, shield, shield_params, guarantee, level,
//   episodes, total_steps, return_mean, return_std, return_ci_low, return_ci_high, cost_mean,
//   violation_episodes, violation_steps, shield_interventions, shield_infeasible_steps,
//   environment_ns, estimator_ns, policy_ns (mean per step), misses, containment_rate, ci_low,
//   ci_high, max_distance, mean_trace, rmse, inconsistent_steps, unresolved_steps,
//   diverged_steps, guarantee_held, error
// The guarantee and containment columns are empty for the raw-observation baseline (estimator
// type none); shield is true/false.
const std::vector<std::string>& ClosedLoopSummaryCsvColumns();

// The whole file: the header line, then one line per cell in report order (the closed-loop
// columns for a closed-loop report).
std::string FormatSummaryCsv(const Report& report);

}  // namespace bb
