// Counting allocations: both operator new and the C allocation functions are interposed, because
// Eigen takes matrix storage from std::malloc (Eigen::internal::aligned_malloc), not from operator
// new; counting operator new alone would let every Eigen temporary through unnoticed.
//
// glibc exports its allocator as __libc_malloc & co., so the interposed functions count and
// forward. Under AddressSanitizer the sanitizer owns malloc, so there only operator new is counted
// (the Release test run is the one that checks the contract fully).
#include "bb/conformance/alloc_counter.h"

#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace {
thread_local std::int64_t g_allocations = 0;
}  // namespace

namespace bb::conformance {
std::int64_t AllocationCount() { return g_allocations; }
}  // namespace bb::conformance

#if defined(__SANITIZE_ADDRESS__)
#define BB_COUNT_MALLOC 0
#else
#define BB_COUNT_MALLOC 1
#endif

#if BB_COUNT_MALLOC
extern "C" {
// glibc's real allocators, which the counting replacements forward to (reserved names by design).
// NOLINTBEGIN(bugprone-reserved-identifier)
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* ptr, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
// NOLINTEND(bugprone-reserved-identifier)

void* malloc(std::size_t size) {
  ++g_allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  ++g_allocations;
  return __libc_calloc(count, size);
}
void* realloc(void* ptr, std::size_t size) {
  ++g_allocations;
  return __libc_realloc(ptr, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  ++g_allocations;
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  ++g_allocations;
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  ++g_allocations;
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}  // extern "C"
#endif

namespace {

// operator new goes through the C allocator; with malloc interposed, that already counts once.
void* CountedAlloc(std::size_t size) {
#if !BB_COUNT_MALLOC
  ++g_allocations;
#endif
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

void* CountedAlignedAlloc(std::size_t size, std::align_val_t align) {
#if !BB_COUNT_MALLOC
  ++g_allocations;
#endif
  const auto alignment = static_cast<std::size_t>(align);
  // aligned_alloc wants a size that is a multiple of the alignment.
  const std::size_t rounded = (size + alignment - 1) / alignment * alignment;
  if (void* p = std::aligned_alloc(alignment, rounded == 0 ? alignment : rounded)) return p;
  throw std::bad_alloc();
}

}  // namespace

void* operator new(std::size_t size) { return CountedAlloc(size); }
void* operator new[](std::size_t size) { return CountedAlloc(size); }
void* operator new(std::size_t size, std::align_val_t align) {
  return CountedAlignedAlloc(size, align);
}
void* operator new[](std::size_t size, std::align_val_t align) {
  return CountedAlignedAlloc(size, align);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
