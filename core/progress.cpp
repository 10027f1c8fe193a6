#include "core/progress.h"

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include <unistd.h>

#include "core/log.h"

namespace posebench::core {

Progress::Progress(std::string label, int64_t total, ProgressOptions options)
    : label_(std::move(label)),
      total_(total),
      options_(std::move(options)),
      mode_(options_.mode),
      start_(SteadyClock::now()) {
  if (mode_ == ProgressMode::kAuto) {
    if (!LogEnabled(LogLevel::kInfo)) {
      mode_ = ProgressMode::kSilent;
    } else {
      mode_ = ::isatty(STDERR_FILENO) ? ProgressMode::kBar : ProgressMode::kPlain;
    }
  }
  if (!options_.sink) {
    options_.sink = [](std::string_view text) {
      std::fwrite(text.data(), 1, text.size(), stderr);
      std::fflush(stderr);
    };
  }
  next_render_s_ = mode_ == ProgressMode::kPlain ? options_.plain_interval_s : 0.0;
}

Progress::~Progress() {
  try {
    Finish();
  } catch (...) {
    // A failing sink must not terminate the program from a destructor.
  }
}

double Progress::ElapsedSeconds() const {
  return SecondsSince(start_);
}

void Progress::Advance(int64_t count) {
  done_.fetch_add(count, std::memory_order_relaxed);
  if (mode_ == ProgressMode::kSilent) return;
  const double now = ElapsedSeconds();
  if (now < next_render_s_.load(std::memory_order_relaxed)) return;
  std::unique_lock lock(render_mutex_, std::try_to_lock);
  if (!lock.owns_lock() || finished_) return;
  const double interval =
      mode_ == ProgressMode::kBar ? options_.bar_interval_s : options_.plain_interval_s;
  next_render_s_.store(now + interval, std::memory_order_relaxed);
  Render(/*final_line=*/false);
}

void Progress::Finish() {
  std::lock_guard lock(render_mutex_);
  if (finished_) return;
  finished_ = true;
  if (mode_ != ProgressMode::kSilent) Render(/*final_line=*/true);
}

std::string Progress::FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const auto total = static_cast<int64_t>(std::llround(seconds));
  const int64_t h = total / 3600;
  const int64_t m = (total / 60) % 60;
  const int64_t s = total % 60;
  std::ostringstream out;
  if (h > 0)
    out << h << ':' << std::setw(2) << std::setfill('0') << m;
  else
    out << m;
  out << ':' << std::setw(2) << std::setfill('0') << s;
  return out.str();
}

void Progress::Render(bool final_line) {
  const int64_t done = this->done();
  const double elapsed = ElapsedSeconds();
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  std::ostringstream counts;
  counts << done;
  if (total_ > 0) counts << '/' << total_;
  std::ostringstream rate_text;
  rate_text << std::fixed << std::setprecision(rate < 10 ? 2 : 1) << rate << "/s";
  const bool known = total_ > 0;
  const double percent =
      known ? 100.0 * static_cast<double>(done) / static_cast<double>(total_) : 0.0;
  const double eta = known && rate > 0 ? static_cast<double>(total_ - done) / rate : -1.0;

  std::ostringstream line;
  if (mode_ == ProgressMode::kBar) {
    constexpr int kBarWidth = 30;
    line << '\r' << label_ << ' ';
    if (known) {
      const int filled = static_cast<int>(std::clamp(percent, 0.0, 100.0) * kBarWidth / 100.0);
      line << '[' << std::string(static_cast<size_t>(filled), '#')
           << std::string(static_cast<size_t>(kBarWidth - filled), '-') << "] ";
    }
    line << counts.str();
    if (known) line << ' ' << std::fixed << std::setprecision(0) << percent << '%';
    line << "  " << rate_text.str();
    if (final_line)
      line << "  done in " << FormatDuration(elapsed) << "\x1b[K\n";
    else if (eta >= 0)
      line << "  ETA " << FormatDuration(eta) << "\x1b[K";
  } else {
    line << "posebench: " << label_ << ": " << counts.str();
    if (known) line << " (" << std::fixed << std::setprecision(0) << percent << "%)";
    line << ", " << rate_text.str();
    if (final_line)
      line << ", done in " << FormatDuration(elapsed);
    else if (eta >= 0)
      line << ", ETA " << FormatDuration(eta);
    line << '\n';
  }
  options_.sink(line.str());
}

}  // namespace posebench::core
