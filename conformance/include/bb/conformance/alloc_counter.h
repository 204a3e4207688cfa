// Counts heap allocations on the current thread, for the "no allocation per step" contract of
// bb::Estimator (checked by the conformance suite, estimator_conformance.h).
//
// The implementation (src/alloc_counter.cc, target bb::alloc_counter, linked by bb::conformance)
// replaces malloc & co. and operator new/delete for the whole executable: Eigen takes matrix
// storage from malloc, so counting operator new alone would miss every Eigen temporary. Under
// AddressSanitizer the sanitizer owns malloc and only operator new is counted (the Release run is
// the one that checks the contract fully). The replacements live in the same object file as
// AllocationCount(), so any executable that calls it (through AllocationScope) links them; one
// that never calls it keeps the system allocator.
#pragma once

#include <cstdint>

namespace bb::conformance {

// Number of heap allocations (malloc, calloc, realloc, memalign, aligned_alloc, posix_memalign,
// operator new) on this thread since the program started.
std::int64_t AllocationCount();

// Allocations made on this thread during the scope's lifetime.
class AllocationScope {
 public:
  AllocationScope() : start_(AllocationCount()) {}
  std::int64_t count() const { return AllocationCount() - start_; }

 private:
  std::int64_t start_;
};

}  // namespace bb::conformance
