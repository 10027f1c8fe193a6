// Wall-clock timing on the steady clock, for summaries, progress and benchmarks: the one helper
// every module uses instead of spelling std::chrono out.
#pragma once

#include <chrono>
#include <ctime>
#include <string>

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

// The current UTC time as ISO 8601, e.g. "2026-12-22T07:05:00Z" (the date stamp of results files).
inline std::string UtcNowIso8601() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

}  // namespace posebench::core
