// The state of one cell while a runner merges its work items block by block, shared by the
// open-loop (trials) and closed-loop (episodes) runners.
#pragma once

#include <fmt/format.h>

#include <cstddef>
#include <string>

#include "bb/core/belief.h"

namespace bb::suites_internal {

// A cell's statistics so far (an accumulator with Merge), the guarantee its estimator declares
// and the level of its belief, and the error of the lowest failing item. The same shape holds
// one item's outcome before it is merged.
template <typename Stats>
struct CellProgress {
  Stats stats;
  Guarantee guarantee = Guarantee::kGuaranteed;
  double level = 1.0;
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
  if (!cell.error.empty()) return;  // the lowest failing item is the one reported
  if (!item.error.empty()) {
    cell.error = fmt::format("{} {}: {}", kind, index, item.error);
    return;
  }
  cell.stats.Merge(item.stats);
}

}  // namespace bb::suites_internal
