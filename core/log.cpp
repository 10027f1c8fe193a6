#include "core/log.h"

#include <atomic>
#include <cstdio>
#include <mutex>
#include <string>

namespace posebench::core {
namespace {

std::atomic<LogLevel> g_level{LogLevel::kInfo};
std::mutex g_log_mutex;

const char* Prefix(LogLevel level) {
  switch (level) {
    case LogLevel::kError:
      return "posebench: error: ";
    case LogLevel::kWarning:
      return "posebench: warning: ";
    case LogLevel::kInfo:
      return "posebench: ";
    case LogLevel::kDebug:
      return "posebench: debug: ";
  }
  return "posebench: ";
}

}  // namespace

void SetLogLevel(LogLevel level) {
  g_level.store(level);
}
LogLevel GetLogLevel() {
  return g_level.load();
}

void Log(LogLevel level, std::string_view message) {
  if (!LogEnabled(level)) return;
  std::string line = Prefix(level);
  line.append(message);
  line.push_back('\n');
  std::lock_guard lock(g_log_mutex);
  std::fwrite(line.data(), 1, line.size(), stderr);
  std::fflush(stderr);
}

}  // namespace posebench::core
