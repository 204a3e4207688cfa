#include "bb/reports/trace_series.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <tuple>

namespace bb {

double Quantile(std::vector<double>& values, double p) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double h = static_cast<double>(values.size() - 1) * p;
  const auto lower = static_cast<std::size_t>(std::floor(h));
  const std::size_t upper = std::min(lower + 1, values.size() - 1);
  return values[lower] + (h - static_cast<double>(lower)) * (values[upper] - values[lower]);
}

namespace {

TraceBand BandOf(const CellRecord& cell, std::size_t max_points) {
  TraceBand band;
  band.estimator = cell.estimator;
  std::map<std::int64_t, std::vector<double>> by_t;
  std::set<std::int64_t> trials;
  for (const RecordedStep& step : cell.steps) {
    if (!std::isfinite(step.trace)) continue;
    by_t[step.t].push_back(step.trace);
    trials.insert(step.trial);
  }
  band.trials = static_cast<std::int64_t>(trials.size());
  const std::size_t count = by_t.size();
  const std::size_t stride =
      max_points == 0 || count <= max_points ? 1 : (count + max_points - 2) / (max_points - 1);
  std::size_t i = 0;
  for (auto& [t, values] : by_t) {
    const bool last = i + 1 == count;
    if (i % stride == 0 || last) {
      band.t.push_back(t);
      band.q25.push_back(Quantile(values, 0.25));
      band.median.push_back(Quantile(values, 0.5));
      band.q75.push_back(Quantile(values, 0.75));
    }
    ++i;
  }
  return band;
}

}  // namespace

std::vector<TraceGroup> TraceGroups(const ResultsDatabase& results, std::size_t max_points) {
  std::vector<TraceGroup> groups;
  std::map<std::tuple<std::string, std::string, std::string>, std::size_t> index;
  for (const CellRecord& cell : results.cells) {
    TraceBand band = BandOf(cell, max_points);
    if (band.t.empty()) continue;
    const auto key = std::make_tuple(cell.scenario, cell.noise, cell.policy);
    auto at = index.find(key);
    if (at == index.end()) {
      at = index.emplace(key, groups.size()).first;
      groups.push_back({cell.scenario, cell.noise, cell.policy, {}});
    }
    groups[at->second].bands.push_back(std::move(band));
  }
  return groups;
}

}  // namespace bb
