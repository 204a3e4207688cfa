#include "bb/core/step_clock.h"

#include <thread>

#if defined(__x86_64__)
#include <cpuid.h>
#endif

namespace bb {
namespace {

// CPUID 0x80000007, EDX bit 8: the time-stamp counter runs at a constant rate in every power and
// idle state (the "invariant TSC"), so its ticks measure wall time.
bool HasInvariantCounter() {
#if defined(__x86_64__)
  unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
  // GCC's <cpuid.h> returns the highest leaf as unsigned, clang's as int.
  const unsigned highest_leaf = __get_cpuid_max(0x80000000u, nullptr);
  if (highest_leaf < 0x80000007u) return false;
  __cpuid(0x80000007u, eax, ebx, ecx, edx);
  return (edx & (1u << 8)) != 0;
#else
  return false;
#endif
}

using Steady = std::chrono::steady_clock;

// A steady_clock reading and the counter's, taken as close together as the clock allows: of a
// few pairs, the one whose two steady_clock readings around the counter's are nearest.
struct Pair {
  Steady::time_point steady;
  std::uint64_t ticks;
};

Pair ReadPair() {
  Pair best{};
  Steady::duration best_gap = Steady::duration::max();
  for (int i = 0; i < 5; ++i) {
    const Steady::time_point before = Steady::now();
    const std::uint64_t ticks = StepClock::Now();
    const Steady::time_point after = Steady::now();
    if (after - before < best_gap) {
      best_gap = after - before;
      best = {before + (after - before) / 2, ticks};
    }
  }
  return best;
}

}  // namespace

const bool StepClock::uses_counter_ = HasInvariantCounter();

double StepClock::NanosecondsPerTick() {
  if (!uses_counter_) return 1.0;
  // ~2 ms between two pairs: their readings' error (tens of ns) is then ~1e-5 of the span.
  static const double period = [] {
    const Pair first = ReadPair();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    const Pair second = ReadPair();
    const double ns =
        std::chrono::duration<double, std::nano>(second.steady - first.steady).count();
    const auto ticks = static_cast<double>(second.ticks - first.ticks);
    return ticks > 0 ? ns / ticks : 1.0;
  }();
  return period;
}

}  // namespace bb
