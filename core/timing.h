// Wall-clock timing on the steady clock, for summaries, progress and benchmarks: the one helper
// every module uses instead of spelling std::chrono out.
#pragma once

#include <chrono>

namespace posebench::core {

using SteadyClock = std::chrono::steady_clock;

// Seconds from `start` to `end`.
inline double Seconds(SteadyClock::time_point start, SteadyClock::time_point end) {
  return std::chrono::duration<double>(end - start).count();
}

// Seconds elapsed since `start`.
inline double SecondsSince(SteadyClock::time_point start) {
  return Seconds(start, SteadyClock::now());
}

}  // namespace posebench::core
