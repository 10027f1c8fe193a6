// Levelled logging to stderr, one line per message, thread-safe. `posebench --quiet` sets the level
// to kWarning (progress bars are silent below kInfo); `--verbose` sets kDebug.
#pragma once

#include <string_view>

#include "core/strings.h"

namespace posebench::core {

enum class LogLevel { kError = 0, kWarning = 1, kInfo = 2, kDebug = 3 };

void SetLogLevel(LogLevel level);
LogLevel GetLogLevel();
inline bool LogEnabled(LogLevel level) {
  return static_cast<int>(level) <= static_cast<int>(GetLogLevel());
}

// Writes "posebench: <level>: <message>\n" ("posebench: <message>" for info) if the level is
// enabled.
void Log(LogLevel level, std::string_view message);

template <typename... Args>
void LogError(const Args&... args) {
  if (LogEnabled(LogLevel::kError)) Log(LogLevel::kError, StrCat(args...));
}
template <typename... Args>
void LogWarning(const Args&... args) {
  if (LogEnabled(LogLevel::kWarning)) Log(LogLevel::kWarning, StrCat(args...));
}
template <typename... Args>
void LogInfo(const Args&... args) {
  if (LogEnabled(LogLevel::kInfo)) Log(LogLevel::kInfo, StrCat(args...));
}
template <typename... Args>
void LogDebug(const Args&... args) {
  if (LogEnabled(LogLevel::kDebug)) Log(LogLevel::kDebug, StrCat(args...));
}

}  // namespace posebench::core
