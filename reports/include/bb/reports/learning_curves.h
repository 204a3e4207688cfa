// The learning curves of the trained policies in a closed-loop run, for `beliefbench report`: a
// cell whose policy is a policy file (type `file`, parameter `path`) has the curve `train` wrote
// beside it, `<policy>.curve.csv` (docs/file-formats.md, "Learning curve").
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "bb/reports/results_reader.h"

namespace bb {

struct LearningCurve {
  std::string task;            // the first cell's task label that uses the policy
  std::string policy;          // the policy's label in the suite
  std::string estimator;       // the estimator it acts on
  std::filesystem::path path;  // the curve file
  std::vector<double> steps;
  std::vector<double> mean_return;  // training episodes; NaN before the first ends
  std::vector<double> eval_return;  // NaN where the update was not evaluated
};

// The curve file of a policy file: `policy.json` -> `policy.curve.csv`.
std::filesystem::path CurvePathOf(const std::filesystem::path& policy);

// One curve per policy file of `results` (in cell order, each file once) whose curve file can be
// read, a relative path taken from the working folder as the run took it; a policy without a
// readable curve (none written, moved, not a curve) is left out. At most `max_points` rows per
// curve, evenly spaced, the last kept.
std::vector<LearningCurve> ReadLearningCurves(const ResultsDatabase& results,
                                              std::size_t max_points);

}  // namespace bb
