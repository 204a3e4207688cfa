// `falsify --results DIR`: the search written into a result folder, as DIR/results.sqlite (an
// experiment row of kind falsify and its `falsification` row) and DIR/counterexample.csv.
#pragma once

#include <string>
#include <vector>

#include "bb/core/params.h"
#include "bb/reports/result_folder.h"
#include "bb/suites/falsification.h"

namespace bb::cli {

// The entries such a folder may hold.
const std::vector<ResultFolder::Entry>& FalsifyResultEntries();

// What was searched: the command line, the names and parameters as given, and the options.
struct FalsifySearch {
  std::vector<std::string> command;  // the arguments after `beliefbench falsify`
  std::string scenario;
  RawParams scenario_params;
  std::string estimator;
  RawParams estimator_params;
  FalsificationOptions options;
  std::string started_at;  // UTC ISO 8601
};

// Writes both files into the folder's staging area and commits it.
void WriteFalsifyResults(ResultFolder& folder, const FalsifySearch& search,
                         const FalsificationResult& result);

}  // namespace bb::cli
