// report.md of `beliefbench report`: the experiment's metadata, the containment table, the
// closed-loop table and, for a second results database, the comparison table, in Markdown.
#pragma once

#include <string>
#include <vector>

#include "bb/reports/results_reader.h"

namespace bb {

// `results` as given to the command: the first is described, each further one compared with it.
std::string BuildReportMarkdown(const std::vector<ResultsDatabase>& results,
                                const std::string& generator);

}  // namespace bb
