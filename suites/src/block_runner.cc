#include "block_runner.h"

namespace bb::suites_internal {

std::vector<std::size_t> SlotsOfRank(std::size_t count, int rank, int ranks) {
  std::vector<std::size_t> slots;
  for (auto slot = static_cast<std::size_t>(rank); slot < count;
       slot += static_cast<std::size_t>(ranks)) {
    slots.push_back(slot);
  }
  return slots;
}

void AgreeOnBlockEnd(WorkGroup& group, BlockEnd end, const std::exception_ptr& own) {
  const int worst = group.MaxOverRanks(static_cast<int>(end));
  if (own) std::rethrow_exception(own);
  if (worst == static_cast<int>(BlockEnd::kInterrupted)) throw Interrupted();
  if (worst == static_cast<int>(BlockEnd::kFailed)) {
    throw std::runtime_error(
        "another MPI rank failed while running its work items (its error "
        "is printed above)");
  }
}

}  // namespace bb::suites_internal
