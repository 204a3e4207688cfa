// What two runs of a suite must agree on when only their timings may differ (an interrupted and
// resumed run against an uninterrupted one, several MPI ranks against one process): results.json
// and summary.csv without their timings, and the database's figures.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "cli/sqlite_rows.h"
#include "support/cli_harness.h"

namespace bb::testing {

// The keys of results.json that are timings (or the time a run started): all that may differ.
inline const std::set<std::string> kTimingKeys = {"ns_median",  "ns_p99",         "wall_seconds",
                                                  "started_at", "environment_ns", "estimator_ns",
                                                  "policy_ns"};

inline nlohmann::json WithoutTimings(const nlohmann::json& value) {
  if (value.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [key, item] : value.items()) {
      if (!kTimingKeys.count(key)) out[key] = WithoutTimings(item);
    }
    return out;
  }
  if (value.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& item : value) out.push_back(WithoutTimings(item));
    return out;
  }
  return value;
}

// summary.csv without its timing columns (ns_median, ns_p99; *_ns closed loop).
inline std::vector<std::vector<std::string>> CsvWithoutTimings(const std::filesystem::path& path) {
  const std::vector<std::string> lines = Lines(Slurp(path));
  const std::vector<std::string> header = CsvFields(lines.at(0));
  std::vector<std::vector<std::string>> rows;
  for (const std::string& line : lines) {
    const std::vector<std::string> fields = CsvFields(line);
    std::vector<std::string> kept;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const std::string& name = header.at(i);
      const bool timing = name.rfind("ns_", 0) == 0 ||
                          (name.size() > 3 && name.compare(name.size() - 3, 3, "_ns") == 0);
      if (!timing) kept.push_back(fields[i]);
    }
    rows.push_back(kept);
  }
  return rows;
}

// The database's figures apart from timings and row ids, by cell index.
inline std::vector<std::vector<std::vector<std::string>>> StoredFigures(
    const std::filesystem::path& db) {
  return {
      ExactRows(db,
                "SELECT cell_index, kind, scenario, scenario_type, scenario_params, noise, "
                "noise_params, missing_probability, estimator, estimator_type, estimator_params, "
                "error, state_dim, obs_dim FROM cell ORDER BY cell_index"),
      ExactRows(db,
                "SELECT c.cell_index, s.guarantee, s.level, s.trials, s.total_steps, s.misses, "
                "s.containment_rate, s.ci_low, s.ci_high, s.max_distance, s.mean_trace, "
                "s.max_trace, s.rmse, s.inconsistent_steps, s.unresolved_steps, s.diverged_steps, "
                "s.guarantee_held, s.first_miss_trial, s.first_miss_t, s.first_miss_distance "
                "FROM cell c JOIN cell_summary s ON s.cell_id = c.id ORDER BY c.cell_index"),
      ExactRows(db,
                "SELECT c.cell_index, t.trial, t.steps, t.misses, t.max_distance, t.mean_trace, "
                "t.rmse FROM trial t JOIN cell c ON c.id = t.cell_id "
                "ORDER BY c.cell_index, t.trial"),
      ExactRows(db,
                "SELECT c.cell_index, s.trial, s.t, s.trace, s.distance, s.contained, "
                "s.error_norm FROM step s JOIN cell c ON c.id = s.cell_id "
                "ORDER BY c.cell_index, s.trial, s.t"),
  };
}

}  // namespace bb::testing
