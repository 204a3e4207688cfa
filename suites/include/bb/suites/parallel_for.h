// A minimal thread pool for independent work items.
#pragma once

#include <cstddef>
#include <functional>

namespace bb {

// Calls fn(item, worker) once for every item in [0, count), on min(threads, count) std::threads;
// worker in [0, threads) identifies the calling thread (for per-thread caches). Items are handed
// out in increasing order from a shared counter. If fn throws, no further items are started and
// the first exception is rethrown after every thread has joined. threads < 1 is treated as 1.
void ParallelFor(std::size_t count, int threads,
                 const std::function<void(std::size_t item, int worker)>& fn);

}  // namespace bb
