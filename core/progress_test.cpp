#include "core/progress.h"

#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/log.h"
#include "core/thread_pool.h"

namespace posebench::core {
namespace {

using ::testing::HasSubstr;

TEST(Progress, PlainModePrintsCountRateAndEta) {
  std::vector<std::string> lines;
  ProgressOptions options;
  options.mode = ProgressMode::kPlain;
  options.plain_interval_s = 0.0;  // Every Advance prints.
  options.sink = [&](std::string_view text) { lines.emplace_back(text); };
  {
    Progress progress("frames", 4, options);
    progress.Advance();
    progress.Advance(3);
  }
  ASSERT_GE(lines.size(), 2u);
  EXPECT_THAT(lines.front(), HasSubstr("posebench: frames: 1/4 (25%)"));
  EXPECT_THAT(lines.front(), HasSubstr("/s"));
  EXPECT_THAT(lines.front(), HasSubstr("ETA"));
  EXPECT_THAT(lines.back(), HasSubstr("4/4 (100%)"));
  EXPECT_THAT(lines.back(), HasSubstr("done in"));
  for (const auto& line : lines) EXPECT_EQ(line.back(), '\n');
}

TEST(Progress, BarModeRedrawsOneLine) {
  std::string output;
  ProgressOptions options;
  options.mode = ProgressMode::kBar;
  options.bar_interval_s = 0.0;
  options.sink = [&](std::string_view text) { output += text; };
  Progress progress("render", 10, options);
  progress.Advance(5);
  progress.Finish();
  EXPECT_EQ(output.front(), '\r');
  EXPECT_THAT(output, HasSubstr("5/10 50%"));
  EXPECT_THAT(output, HasSubstr("[###############---------------]"));
  EXPECT_EQ(output.back(), '\n');
}

TEST(Progress, QuietLogLevelSilencesAutoMode) {
  SetLogLevel(LogLevel::kWarning);
  std::string output;
  ProgressOptions options;
  options.sink = [&](std::string_view text) { output += text; };
  {
    Progress progress("quiet", 3, options);
    EXPECT_EQ(progress.mode(), ProgressMode::kSilent);
    progress.Advance(3);
  }
  SetLogLevel(LogLevel::kInfo);
  EXPECT_TRUE(output.empty());
}

TEST(Progress, CountsAdvancesFromManyThreads) {
  ProgressOptions options;
  options.mode = ProgressMode::kSilent;
  Progress progress("threads", 1000, options);
  ThreadPool pool(2);
  pool.ParallelForChunks(0, 1000, 1, [&](int64_t, int64_t, int64_t) { progress.Advance(); });
  EXPECT_EQ(progress.done(), 1000);
}

TEST(Progress, FormatsDurations) {
  EXPECT_EQ(Progress::FormatDuration(7.2), "0:07");
  EXPECT_EQ(Progress::FormatDuration(723), "12:03");
  EXPECT_EQ(Progress::FormatDuration(3723), "1:02:03");
  EXPECT_EQ(Progress::FormatDuration(-1), "?");
}

}  // namespace
}  // namespace posebench::core
