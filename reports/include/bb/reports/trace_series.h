// The belief size over time of `beliefbench report`: for each group of cells that share a
// scenario (task), noise and policy, one band per estimator over its recorded trials (the `step`
// table): the median and the quartiles of the trace at each step t.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bb/reports/results_reader.h"

namespace bb {

struct TraceBand {
  std::string estimator;
  std::int64_t trials = 0;  // recorded trials the band is over
  std::vector<std::int64_t> t;
  std::vector<double> median;
  std::vector<double> q25;
  std::vector<double> q75;
};

struct TraceGroup {
  std::string scenario;
  std::string noise;
  std::string policy;            // "" open loop
  std::vector<TraceBand> bands;  // in cell order
};

// The p-quantile (0 <= p <= 1) of `values`, linearly interpolated between order statistics
// (Hyndman and Fan's type 7, R's default); NaN for no values. Sorts `values`.
double Quantile(std::vector<double>& values, double p);

// The groups of `results` in cell order, each with the bands of its cells that recorded steps
// with a finite trace; groups without any are left out. A band keeps at most `max_points` steps,
// evenly spaced (the last one included), so a 1000-step task does not bloat the page.
std::vector<TraceGroup> TraceGroups(const ResultsDatabase& results, std::size_t max_points);

}  // namespace bb
