// `run --resume`: what an interrupted run of the same suite left in its results database, turned
// into the cells the runner need not run again (RunOptions::resumed_cells).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <vector>

#include "bb/suites/runner.h"
#include "bb/suites/suite.h"

namespace bb::cli {

struct ResumePlan {
  std::int64_t experiment = 0;  // the experiment row to continue
  // The cells of the scenario (task) entries whose cells are all stored and ran, by table index;
  // their `records` are empty (their rows are in the database already).
  std::map<std::size_t, CellResult> cells;
  std::map<std::size_t, ClosedLoopCellResult> closed_loop_cells;
  // Stored cells of the other entries, which run again from scratch: their rows are deleted first.
  std::vector<int> stale;
  std::int64_t items_done = 0;  // the work items of the resumed entries (scenario x trial)
};

// Reads `database` (results_store_reader.h) and checks that it is an interrupted run of `suite`:
// InputError naming the file when it is not a results database of this schema version, when its
// suite text differs from the suite file's now (`suite_text`), or when another beliefbench
// version or commit, or a build for another instruction set, wrote it (mixing their figures in one
// table would be wrong).
ResumePlan PlanResume(const Suite& suite, const std::string& suite_text,
                      const std::filesystem::path& database);

}  // namespace bb::cli
