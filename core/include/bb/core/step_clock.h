// The clock of the per-step wall times: the trial loop's records (suites/trial.h) and the closed
// loop's split (suites/closed_loop.h) read it two to five times a step, where
// std::chrono::steady_clock::now() costs ~25 ns a reading on the development machine, a fair share
// of a small step. On x86-64 with an invariant time-stamp counter (constant rate, not stopped in
// idle states: CPUID 0x80000007, EDX bit 8) a reading is the counter itself (rdtsc, ~10 ns), and
// differences convert to nanoseconds at its rate against steady_clock, measured once per process
// over ~2 ms at the first conversion; elsewhere a reading is steady_clock's. Either way a
// difference is steady_clock's wall time, within the rate's error (~1e-5) and the counter's lack
// of ordering: rdtsc does not wait for the instructions before it, so a boundary may move by the
// latency of what is still in flight there (tens of cycles), into the neighbouring interval.
#pragma once

#include <chrono>
#include <cstdint>

#if defined(__x86_64__)
#include <x86intrin.h>
#endif

namespace bb {

class StepClock {
 public:
  using Reading = std::uint64_t;

  // The current reading (counter ticks, or steady_clock nanoseconds).
  static Reading Now() {
#if defined(__x86_64__)
    if (uses_counter_) {
      // The compiler may not move memory accesses across the reading; the processor still may.
      asm volatile("" ::: "memory");
      const Reading ticks = __rdtsc();
      asm volatile("" ::: "memory");
      return ticks;
    }
#endif
    return static_cast<Reading>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                    std::chrono::steady_clock::now().time_since_epoch())
                                    .count());
  }

  // The wall time from `start` to `end` in nanoseconds (negative if end precedes start).
  static std::int64_t Nanoseconds(Reading start, Reading end) {
    const auto difference = static_cast<std::int64_t>(end - start);
    if (!uses_counter_) return difference;
    return static_cast<std::int64_t>(static_cast<double>(difference) * NanosecondsPerTick());
  }

  // Whether readings are the time-stamp counter's.
  static bool uses_counter() { return uses_counter_; }
  // The counter's period in nanoseconds, measured at the first call (1 without the counter).
  static double NanosecondsPerTick();

 private:
  static const bool uses_counter_;
};

}  // namespace bb
