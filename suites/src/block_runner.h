// Runs the work items of one block on this process's threads, or spread over the ranks of an MPI
// job with every outcome gathered on rank 0. Shared by the open-loop and closed-loop runners.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <stdexcept>
#include <vector>

#include "bb/suites/interrupted.h"
#include "bb/suites/parallel_for.h"
#include "bb/suites/work_group.h"
#include "cell_progress.h"
#include "outcome_archive.h"

namespace bb::suites_internal {

// The slots of a block of `count` that rank `rank` of `ranks` runs: every ranks-th from `rank`,
// so that the ranks share the block's items evenly whatever its size.
std::vector<std::size_t> SlotsOfRank(std::size_t count, int rank, int ranks);

// What a rank's run of its slots ended with, agreed on by every rank at the block's end.
enum class BlockEnd { kDone = 0, kInterrupted = 1, kFailed = 2 };

// Agrees on how the block ended across the group: throws `own` if this rank failed, Interrupted
// if any rank was stopped, std::runtime_error if another rank failed (its own error is printed
// there). Collective.
void AgreeOnBlockEnd(WorkGroup& group, BlockEnd end, const std::exception_ptr& own);

// A run's count of finished items and its progress callback (RunOptions::on_progress), which
// RunBlock updates as items finish.
struct BlockProgress {
  std::atomic<std::int64_t>& done;
  std::int64_t items;  // in the whole run
  const std::function<void(std::int64_t done, std::int64_t total)>& on_progress;
};

// Calls run_item(slot, worker) for every slot in [0, count). Without a group (or a group of one
// rank) the slots run on `threads` workers here, as the single-process runner always did. In a
// group each rank runs its SlotsOfRank on its threads, and the outcomes of each slot (the
// `width` entries outcomes[slot * width ..]) are sent to rank 0, which then holds the whole
// block's outcomes exactly as if it had run them itself; on the other ranks `outcomes` holds
// only their own slots. A stop (Interrupted) on any rank stops every rank at the block's end.
// `progress` counts each item as it finishes here, and on rank 0 the other ranks' items of the
// block once they have arrived.
template <typename Stats>
void RunBlock(WorkGroup* group, std::size_t count, int threads, std::size_t width,
              std::vector<CellProgress<Stats>>& outcomes,
              const std::function<void(std::size_t slot, int worker)>& run_item,
              const BlockProgress& progress) {
  const std::int64_t done_before = progress.done.load();
  const auto run_slot = [&](std::size_t slot, int worker) {
    run_item(slot, worker);
    const std::int64_t finished = progress.done.fetch_add(1) + 1;
    if (progress.on_progress) progress.on_progress(finished, progress.items);
  };
  if (group == nullptr || group->size() == 1) {
    ParallelFor(count, threads, run_slot);
    return;
  }
  const std::vector<std::size_t> mine = SlotsOfRank(count, group->rank(), group->size());
  BlockEnd end = BlockEnd::kDone;
  std::exception_ptr error;
  try {
    ParallelFor(mine.size(), threads,
                [&](std::size_t i, int worker) { run_slot(mine[i], worker); });
  } catch (const Interrupted&) {
    end = BlockEnd::kInterrupted;
  } catch (...) {
    end = BlockEnd::kFailed;
    error = std::current_exception();
  }
  AgreeOnBlockEnd(*group, end, error);
  const std::vector<std::string> parts = group->GatherToRoot(EncodeOutcomes(outcomes, mine, width));
  if (!group->is_root()) return;
  for (int rank = 1; rank < group->size(); ++rank) {
    DecodeOutcomes(parts[static_cast<std::size_t>(rank)], SlotsOfRank(count, rank, group->size()),
                   width, outcomes);
  }
  progress.done.store(done_before + static_cast<std::int64_t>(count));
  if (progress.on_progress) progress.on_progress(progress.done.load(), progress.items);
}

}  // namespace bb::suites_internal
