// Finishing a suite's entries (scenario or task entries) in table order while their work items
// are merged block by block, shared by the open-loop and closed-loop runners.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace bb::suites_internal {

// Entry i finishes once every entry before it has and all of its own items are merged, or at
// once in its turn when it was resumed from a results database (it has no items to run). So
// cells reach RunOptions' callbacks in table order however the items were spread.
class InOrderFinisher {
 public:
  InOrderFinisher(std::vector<bool> resumed, std::size_t items_per_entry)
      : resumed_(std::move(resumed)),
        merged_(resumed_.size(), 0),
        items_per_entry_(items_per_entry) {}

  void Merged(std::size_t entry) { ++merged_[entry]; }

  // Calls finish(entry) for every entry that is now ready, in order.
  template <typename Finish>
  void FinishReady(Finish&& finish) {
    while (next_ < merged_.size() && (resumed_[next_] || merged_[next_] == items_per_entry_)) {
      finish(next_++);
    }
  }

 private:
  std::vector<bool> resumed_;
  std::vector<std::size_t> merged_;  // items merged, by entry
  std::size_t items_per_entry_;
  std::size_t next_ = 0;  // the first entry not finished yet
};

}  // namespace bb::suites_internal
