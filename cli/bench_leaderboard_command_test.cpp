// `posebench bench leaderboard DIR` through the real binary: a committed suite's pages rewritten
// from its results.json are the committed ones, and a folder without results is refused.
#include <filesystem>

#include <gtest/gtest.h>

#include "cli/cli_testing.h"
#include "core/file.h"
#include "core/temp_dir.h"

namespace posebench::cli {
namespace {

namespace fs = std::filesystem;
using testing::Quote;
using testing::RunPosebenchCommand;

TEST(BenchLeaderboardCommand, RewritesTheCommittedQuickLeaderboardsByteForByte) {
  core::ScopedTempDir temp("posebench-bench-leaderboard-test");
  const fs::path quick = fs::path(POSEBENCH_SOURCE_DIR) / "results/quick";
  fs::copy_file(quick / "results.json", temp.path() / "results.json");
  const auto result = RunPosebenchCommand("--quiet bench leaderboard " + Quote(temp.path()));
  ASSERT_EQ(result.exit_code, 0) << result.error;
  for (const char* page : {"leaderboard.md", "leaderboard.html"})
    EXPECT_EQ(core::ReadFileToString(temp.path() / page), core::ReadFileToString(quick / page))
        << page;

  core::ScopedTempDir empty("posebench-bench-leaderboard-test");
  EXPECT_EQ(RunPosebenchCommand("--quiet bench leaderboard " + Quote(empty.path())).exit_code, 2);
}

}  // namespace
}  // namespace posebench::cli
