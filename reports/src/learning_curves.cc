#include "bb/reports/learning_curves.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

namespace bb {
namespace {

std::vector<std::string> SplitCommas(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

// A number of the curve; NaN for an empty field or anything that is not one.
double Number(const std::string& text) {
  if (text.empty()) return std::numeric_limits<double>::quiet_NaN();
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() ? value : std::numeric_limits<double>::quiet_NaN();
}

// Reads `curve.path`; false when it cannot be read or lacks the columns.
bool ReadCurve(LearningCurve& curve, std::size_t max_points) {
  std::ifstream in(curve.path);
  std::string line;
  if (!in || !std::getline(in, line)) return false;
  const std::vector<std::string> header = SplitCommas(line);
  const auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<int>(i);
    }
    return -1;
  };
  const int steps = column("steps");
  const int mean_return = column("mean_return");
  const int eval_return = column("eval_return");
  if (steps < 0 || mean_return < 0 || eval_return < 0) return false;
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    if (!line.empty()) rows.push_back(SplitCommas(line));
  }
  const std::size_t stride = max_points < 2 || rows.size() <= max_points
                                 ? 1
                                 : (rows.size() + max_points - 2) / (max_points - 1);
  const auto at = [](const std::vector<std::string>& row, int i) {
    return static_cast<std::size_t>(i) < row.size() ? Number(row[static_cast<std::size_t>(i)])
                                                    : std::numeric_limits<double>::quiet_NaN();
  };
  for (std::size_t i = 0; i < rows.size(); ++i) {
    // An evaluated update is always kept: evaluations are few, and they are the curve's points.
    const bool evaluated = !std::isnan(at(rows[i], eval_return));
    if (i % stride != 0 && i + 1 != rows.size() && !evaluated) continue;
    curve.steps.push_back(at(rows[i], steps));
    curve.mean_return.push_back(at(rows[i], mean_return));
    curve.eval_return.push_back(at(rows[i], eval_return));
  }
  return !curve.steps.empty();
}

}  // namespace

std::filesystem::path CurvePathOf(const std::filesystem::path& policy) {
  std::filesystem::path curve = policy;
  curve.replace_extension(".curve.csv");
  return curve;
}

std::vector<LearningCurve> ReadLearningCurves(const ResultsDatabase& results,
                                              std::size_t max_points) {
  std::vector<LearningCurve> curves;
  std::set<std::string> seen;
  for (const CellRecord& cell : results.cells) {
    if (!cell.closed_loop || cell.policy_type != "file" || cell.policy_params.empty()) continue;
    const nlohmann::json params = nlohmann::json::parse(cell.policy_params, nullptr, false);
    if (!params.is_object() || !params.contains("path") || !params["path"].is_string()) continue;
    const std::string policy_path = params["path"].get<std::string>();
    if (!seen.insert(policy_path).second) continue;
    LearningCurve curve;
    curve.task = cell.scenario;
    curve.policy = cell.policy;
    curve.estimator = cell.estimator;
    curve.path = CurvePathOf(policy_path);
    if (ReadCurve(curve, max_points)) curves.push_back(std::move(curve));
  }
  return curves;
}

}  // namespace bb
