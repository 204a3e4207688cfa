// results.json: the suite settings, the host, the version and every cell with all its fields.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "bb/reports/report.h"

namespace bb {

// Format name and version written into every results.json ("format", "format_version").
inline constexpr const char* kResultsFormat = "beliefbench-results";
inline constexpr int kResultsFormatVersion = 3;

// The document, keys in this order (see docs/file-formats.md):
//   {"format", "format_version", "beliefbench_version",
//    "suite": {name, file, description, kind ("open-loop" or "closed-loop"), seed, trials, steps},
//    "run": {threads, ranks, started_at, wall_seconds},
//    "host": {hostname, os, cpus, compiler, instruction_set},
//    "cells": [{scenario, scenario_type, scenario_params{}, noise, noise_params{},
//               missing_probability, estimator, estimator_type, estimator_params{}, guarantee,
//               level, error, trials, total_steps, misses, containment_rate, ci_low, ci_high,
//               max_distance, mean_trace, max_trace, rmse, inconsistent_steps, degenerate_steps,
//               solver_failed_steps, diverged_steps, unresolved_steps, ns_median, ns_p99,
//               guarantee_held, first_miss: {trial, t, distance, reason} or null}, ...],
//    "closed_loop_cells": [{task, task_type, task_params{}, noise, noise_params{}, estimator,
//               estimator_type, estimator_params{}, policy, policy_type, policy_params{}, shield,
//               shield_params{} or null, error, episodes, total_steps, return_mean, return_std,
//               return_ci_low, return_ci_high, cost_mean, violation_episodes, violation_steps,
//               shield_interventions, shield_infeasible_steps, environment_ns, estimator_ns,
//               policy_ns, containment: {guarantee, level, misses, containment_rate, ci_low,
//               ci_high, max_distance, mean_trace, max_trace, rmse, inconsistent_steps,
//               degenerate_steps, solver_failed_steps, diverged_steps, unresolved_steps,
//               ns_median, ns_p99, guarantee_held, first_miss} or null}, ...]}
// An open-loop suite has only "cells", a closed-loop suite only "closed_loop_cells" (the other
// array is empty). For a closed-loop suite, "trials" counts episodes and "steps" is 0 (each
// task runs to its own horizon); first_miss.trial is then the episode.
// total_steps is the total over the cell's trials (the suite's "steps" is per trial).
// Parameters are typed (double and int as numbers, bool as true/false, choice as a string).
// Doubles are written round-trip exact; JSON has no infinity or NaN, so those are the strings
// "inf", "-inf" and "nan". "error" is null for a cell that ran; for a failed cell it is the message
// and the statistics fields are null.
nlohmann::ordered_json ResultsJson(const Report& report);

// Parameters as one JSON object, typed as in results.json (also the results database's columns).
nlohmann::ordered_json ReportParamsJson(const std::vector<ReportParam>& params);

// ResultsJson(report) indented by two spaces, with a final newline.
std::string FormatResultsJson(const Report& report);

}  // namespace bb
