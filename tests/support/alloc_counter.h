// Counts heap allocations on the current thread, to check the "no allocation per step" contract.
// Linking bb_test_alloc interposes operator new and malloc & co. (Eigen allocates with malloc) for
// the whole test executable; under AddressSanitizer only operator new is counted.
#pragma once

#include <cstdint>

namespace bb::testing {

// Number of calls to operator new on this thread since the program started.
std::int64_t AllocationCount();

// Allocations made on this thread during the scope's lifetime.
class AllocationScope {
 public:
  AllocationScope() : start_(AllocationCount()) {}
  std::int64_t count() const { return AllocationCount() - start_; }

 private:
  std::int64_t start_;
};

}  // namespace bb::testing
