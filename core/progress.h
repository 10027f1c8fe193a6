// Progress of long work: on a terminal, a bar with count, rate and ETA redrawn in place; when
// stderr is not a terminal (CI logs, files), a plain line every few seconds; nothing when the log
// level is below kInfo (`--quiet`). Advance() is thread-safe and cheap enough to call per item.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>

#include "core/timing.h"

namespace posebench::core {

enum class ProgressMode {
  kAuto,    // kBar on a terminal, kPlain otherwise, kSilent below log level kInfo.
  kBar,     // Redraws one line with '\r'.
  kPlain,   // Prints a full line every plain_interval_s.
  kSilent,  // Prints nothing.
};

struct ProgressOptions {
  ProgressMode mode = ProgressMode::kAuto;
  double plain_interval_s = 5.0;  // Seconds between plain lines.
  double bar_interval_s = 0.1;    // Seconds between redraws of the bar.
  // Receives the text to print; defaults to writing to stderr.
  std::function<void(std::string_view)> sink;
};

class Progress {
 public:
  // total <= 0 means unknown: the count and rate are shown, no percentage or ETA.
  Progress(std::string label, int64_t total, ProgressOptions options = {});
  // Calls Finish() if it was not called.
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void Advance(int64_t count = 1);
  // Prints the final line (count, elapsed time, mean rate). Idempotent.
  void Finish();

  int64_t done() const { return done_.load(std::memory_order_relaxed); }
  ProgressMode mode() const { return mode_; }

  // "0:07", "12:03", "1:02:03".
  static std::string FormatDuration(double seconds);

 private:
  void Render(bool final_line);
  double ElapsedSeconds() const;

  std::string label_;
  int64_t total_;
  ProgressOptions options_;
  ProgressMode mode_;
  SteadyClock::time_point start_;
  std::atomic<int64_t> done_{0};
  std::atomic<double> next_render_s_{0.0};
  std::mutex render_mutex_;
  bool finished_ = false;
};

}  // namespace posebench::core
