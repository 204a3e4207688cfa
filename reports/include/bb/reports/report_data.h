// The data of `beliefbench report`'s page, as the JSON its script reads (docs/report.md): every
// results database given (the first is the one the page describes, the others are compared with
// it), the estimators' colours, the belief-size bands and the comparisons.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bb/reports/results_reader.h"

namespace bb {

// One colour per estimator label over all of `results`, assigned in the sorted order of the
// labels from a fixed palette (distinguishable, readable on white), so a label keeps its colour in
// every chart of a report and in any report over the same labels.
std::map<std::string, std::string> EstimatorColours(const std::vector<ResultsDatabase>& results);

// The page's data. `generator` names the program ("beliefbench 0.1.0").
nlohmann::json ReportPageData(const std::vector<ResultsDatabase>& results,
                              const std::string& generator);

}  // namespace bb
