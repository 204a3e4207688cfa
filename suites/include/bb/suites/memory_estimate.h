// What a run will need in memory, estimated before it starts, and what the machine can give it,
// so that a problem that cannot fit is refused up front instead of ending in std::bad_alloc.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "bb/estimators/registry.h"
#include "bb/suites/suite.h"
#include "bb/verify/summarize.h"

namespace bb {

struct MemoryEstimate {
  std::uint64_t bytes = 0;  // the total
  // The largest part, for the message: "per thread: trajectory 1.2 GB, ...".
  std::string breakdown;
};

// An upper-side estimate of the peak memory of RunSuite(suite) on `threads` workers (the block
// scheme of runner.h): per worker, the largest scenario's trajectory ((n + p + m + 1) x steps
// doubles), a fresh instance of every estimator (a generous allowance of kWorkspaceMatrices
// (n + p) x (n + p) doubles each, plus 4 n doubles per particle for a `particles` parameter), and
// every scenario model its cache holds; plus the accumulators of one block and of every cell
// (kAccumulatorBytes each: bounded, whatever the number of trials and steps; the records stream
// into them); plus kBaseBytes for the program itself. Builds each scenario once to learn n, p, m.
MemoryEstimate EstimateRunMemory(const Suite& suite, int threads, const Registry& registry);

// The most one CellAccumulator holds: its fields and a full timing histogram (verify/summarize.h,
// timing_histogram.h), independent of the number of trials and steps it has seen.
inline constexpr std::uint64_t kAccumulatorBytes =
    sizeof(CellAccumulator) + TimingHistogram::kMaxBuckets * sizeof(std::pair<int, std::int64_t>);
inline constexpr std::uint64_t kWorkspaceMatrices = 24;
inline constexpr std::uint64_t kBaseBytes = 64ull << 20;

// The memory this process may still allocate: the smallest of the system's MemAvailable
// (/proc/meminfo), what is left of the address-space limit (RLIMIT_AS, `ulimit -v`) and what is
// left of the cgroup's memory.max. nullopt when none of them can be read.
std::optional<std::uint64_t> AvailableMemory();

// "512 MB", "12.1 GB" (powers of 1024, three significant digits).
std::string FormatBytes(std::uint64_t bytes);

}  // namespace bb
