#include "bb/suites/data_file_text.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "bb/reports/csv.h"
#include "bb/reports/number_format.h"

namespace bb {

std::string DataFileText(const Trajectory& trajectory) {
  const int steps = trajectory.steps();
  const auto m = trajectory.inputs.rows();
  const auto p = trajectory.observations.rows();
  const auto n = trajectory.states.rows();
  const bool truth = trajectory.has_truth();
  if (trajectory.inputs.cols() != steps || trajectory.observations.cols() != steps ||
      (truth && trajectory.states.cols() != steps) ||
      trajectory.times.size() != static_cast<std::size_t>(steps)) {
    throw std::invalid_argument("DataFileText: inconsistent trajectory sizes");
  }
  std::vector<std::string> row = {"t"};
  for (Eigen::Index j = 0; j < m; ++j) row.push_back(fmt::format("u{}", j));
  for (Eigen::Index j = 0; j < p; ++j) row.push_back(fmt::format("y{}", j));
  if (truth) {
    for (Eigen::Index j = 0; j < n; ++j) row.push_back(fmt::format("x{}", j));
  }
  std::string text = CsvLine(row);
  const auto number = [](double value) {
    if (!std::isfinite(value)) {
      throw std::invalid_argument("DataFileText: a non-finite value (the data format has none)");
    }
    return FormatNumber(value);
  };
  for (int t = 0; t < steps; ++t) {
    row.clear();
    row.push_back(number(trajectory.times[static_cast<std::size_t>(t)]));
    for (Eigen::Index j = 0; j < m; ++j) row.push_back(number(trajectory.inputs(j, t)));
    const bool observed = trajectory.observed[static_cast<std::size_t>(t)] != 0;
    for (Eigen::Index j = 0; j < p; ++j) {
      row.push_back(observed ? number(trajectory.observations(j, t)) : std::string());
    }
    if (truth) {
      for (Eigen::Index j = 0; j < n; ++j) row.push_back(number(trajectory.states(j, t)));
    }
    text += CsvLine(row);
  }
  return text;
}

}  // namespace bb
