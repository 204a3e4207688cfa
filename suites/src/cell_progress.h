// The state of one cell while a runner merges its work items block by block, shared by the
// open-loop (trials) and closed-loop (episodes) runners.
#pragma once

#include <fmt/format.h>

#include <cstddef>
#include <string>

#include "bb/core/belief.h"
#include "bb/core/trial_records.h"

namespace bb::suites_internal {

// A cell's statistics so far (an accumulator with Merge), the guarantee its estimator declares
// and the level of its belief, its per-trial (and recorded per-step) rows, and the error of the
// lowest failing item. The same shape holds one item's outcome before it is merged.
template <typename Stats>
struct CellProgress {
  Stats stats;
  Guarantee guarantee = Guarantee::kGuaranteed;
  double level = 1.0;
  CellRecords records;
  std::string error;  // empty: ran
};

// Merges item `index` (a trial or an episode, in order) into `cell`: item 0 sets the guarantee and
// level; the first failing item stops the cell, its error reported as "<kind> <index>: ...".
template <typename Stats>
void MergeItem(CellProgress<Stats>& cell, const CellProgress<Stats>& item, std::size_t index,
               const char* kind) {
  if (index == 0) {
    cell.guarantee = item.guarantee;
    cell.level = item.level;
  }
  if (cell.records.state_dim == 0) {
    cell.records.state_dim = item.records.state_dim;
    cell.records.obs_dim = item.records.obs_dim;
  }
  if (!cell.error.empty()) return;  // the lowest failing item is the one reported
  if (!item.error.empty()) {
    cell.error = fmt::format("{} {}: {}", kind, index, item.error);
    // A failed cell's rows mean nothing (the store keeps none): free them.
    cell.records.trials = {};
    cell.records.steps = {};
    return;
  }
  cell.stats.Merge(item.stats);
  cell.records.trials.insert(cell.records.trials.end(), item.records.trials.begin(),
                             item.records.trials.end());
  cell.records.steps.insert(cell.records.steps.end(), item.records.steps.begin(),
                            item.records.steps.end());
}

}  // namespace bb::suites_internal
