// results.json: the suite settings, the host, the version and every cell with all its fields.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "bb/reports/report.h"

namespace bb {

// Format name and version written into every results.json ("format", "format_version").
inline constexpr const char* kResultsFormat = "beliefbench-results";
inline constexpr int kResultsFormatVersion = 2;

// The document, keys in this order (see docs/file-formats.md):
//   {"format", "format_version", "beliefbench_version",
//    "suite": {name, file, description, seed, trials, steps},
//    "run": {threads, started_at, wall_seconds},
//    "host": {hostname, os, cpus, compiler},
//    "cells": [{scenario, scenario_type, scenario_params{}, noise, noise_params{},
//               missing_probability, estimator, estimator_type, estimator_params{}, guarantee,
//               level, error, trials, total_steps, misses, containment_rate, ci_low, ci_high,
//               max_distance, mean_trace, max_trace, rmse, inconsistent_steps, degenerate_steps,
//               solver_failed_steps, diverged_steps, unresolved_steps, ns_median, ns_p99,
//               guarantee_held, first_miss: {trial, t, distance, reason} or null}, ...]}
// total_steps is the total over the cell's trials (the suite's "steps" is per trial).
// Parameters are typed (double and int as numbers, bool as true/false, choice as a string).
// Doubles are written round-trip exact; JSON has no infinity or NaN, so those are the strings
// "inf", "-inf" and "nan". "error" is null for a cell that ran; for a failed cell it is the message
// and the statistics fields are null.
nlohmann::ordered_json ResultsJson(const Report& report);

// ResultsJson(report) indented by two spaces, with a final newline.
std::string FormatResultsJson(const Report& report);

}  // namespace bb
