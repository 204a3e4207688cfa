// Reading back what a run stored in results.sqlite (results_store.h), to resume an interrupted
// run: its experiment row and the summaries of the cells it finished, as the doubles that were
// written (a REAL is an IEEE double; NULL reads back as NaN).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "bb/core/records.h"

namespace bb {

struct StoredExperiment {
  std::int64_t id = 0;
  std::string kind;  // "open_loop" or "closed_loop"
  std::string suite_text;
  std::string version;
  std::string git_commit;
  std::string instruction_set;  // bb::InstructionSet() of the build that wrote it
  std::string status;
  std::int64_t resumed_count = 0;
};

// One stored cell. Its labels (scenario, noise, estimator, policy) are those of its cell row.
struct StoredCell {
  int index = 0;      // cell_index
  std::string error;  // empty: the cell ran
  // The cell_summary row, if any (a cell that ran; for a closed-loop cell, with an estimator).
  std::optional<CellSummary> summary;
  // The closed_loop_summary row, if any; its `containment` is *summary when that is present.
  std::optional<ClosedLoopCellSummary> closed_loop;
};

struct StoredRun {
  StoredExperiment experiment;
  std::vector<StoredCell> cells;  // by cell_index
};

// Reads the last experiment row of `path` and its cells. InputError naming the file when it is
// not a results database, holds another schema version, or has no experiment row. Read-only.
StoredRun ReadStoredRun(const std::filesystem::path& path);

}  // namespace bb
