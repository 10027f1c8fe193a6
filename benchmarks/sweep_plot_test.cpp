// Parameter sweeps in the leaderboards (benchmarks/internal/sweep_plot.h): which entries form a
// sweep, the plot and table they give, and the committed leaderboards without one unchanged.
#include "benchmarks/internal/sweep_plot.h"

#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "benchmarks/leaderboard.h"
#include "core/file.h"

namespace posebench::benchmarks {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

ResultEntry Entry(const std::string& method, double lambda, int clusters, double msje) {
  ResultEntry e{"toy_correction", method, "d", {{"msJE", {msje, msje - 0.1, msje + 0.1}}}, {}, {}};
  e.params = {{"clusters", clusters}, {"lambda", lambda}, {"name", "x"}};
  return e;
}

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(FindSweeps, EntriesDifferingInOneNumericKeyFormASweepPerKeyWithOneLinePerMethod) {
  SuiteResults results;
  for (const double lambda : {100.0, 0.01, 1.0, 0.1, 10.0})
    results.entries.push_back(Entry("a", lambda, 16, 1.5 + lambda / 100.0));
  for (const double lambda : {0.01, 1.0, 100.0})
    results.entries.push_back(Entry("b", lambda, 8, 2));
  const auto sweeps = internal::FindSweeps(results);
  ASSERT_EQ(sweeps.size(), 1u);
  EXPECT_EQ(sweeps[0].key, "lambda");
  EXPECT_EQ(sweeps[0].task, "toy_correction");
  ASSERT_EQ(sweeps[0].series.size(), 2u);
  EXPECT_EQ(sweeps[0].series[0].label, "a");
  EXPECT_EQ(sweeps[0].series[0].x, (std::vector<double>{0.01, 0.1, 1.0, 10.0, 100.0}));
  EXPECT_EQ(sweeps[0].series[0].entries[0], &results.entries[1]);
  EXPECT_EQ(sweeps[0].series[1].label, "b");
  EXPECT_EQ(internal::SweepMetrics(sweeps[0]), std::vector<std::string>{"msJE"});

  const std::string svg = internal::SweepSvg(sweeps[0], "msJE");
  EXPECT_THAT(svg, HasSubstr("<title>msJE against lambda</title>"));
  EXPECT_THAT(svg, HasSubstr("lambda (log scale)"));
  EXPECT_EQ(Count(svg, "<circle"), 8u);
  EXPECT_EQ(Count(svg, "<polyline"), 2u);
  EXPECT_EQ(Count(svg, "<path"), 8u);  // Error bars.
  EXPECT_THAT(svg, HasSubstr("a, lambda 0.01: 1.500 [1.400, 1.600]"));
  for (const char* tick : {">0.01<", ">0.1<", ">1<", ">10<", ">100<"})
    EXPECT_THAT(svg, HasSubstr(tick));

  const std::string html = LeaderboardHtml(results);
  EXPECT_THAT(html, HasSubstr("<h2>Parameter sweeps</h2>"));
  EXPECT_THAT(html, HasSubstr(svg));
  const std::string md = LeaderboardMarkdown(results);
  EXPECT_THAT(md, HasSubstr("### lambda: toy_correction on d"));
  EXPECT_THAT(md, HasSubstr("| a | 0.01 | 1.500 [1.400, 1.600] |"));
  EXPECT_THAT(md, HasSubstr("| b | 100 | 2.000 [1.900, 2.100] |"));
}

TEST(FindSweeps, ALinearRangeGetsALinearAxis) {
  SuiteResults results;
  for (const int k : {4, 8, 16, 32}) results.entries.push_back(Entry("a", 1.0, k, 1.6));
  const auto sweeps = internal::FindSweeps(results);
  ASSERT_EQ(sweeps.size(), 1u);
  EXPECT_EQ(sweeps[0].key, "clusters");
  const std::string svg = internal::SweepSvg(sweeps[0], "msJE");
  EXPECT_THAT(svg, Not(HasSubstr("log scale")));
  EXPECT_EQ(Count(svg, "<circle"), 4u);
}

TEST(FindSweeps, EntriesDifferingInTwoKeysOrTooFewOrAcrossMethodsOrDatasetsMakeNone) {
  SuiteResults results;
  // Every pair differs in both lambda and clusters.
  results.entries = {Entry("a", 0.01, 4, 1), Entry("a", 1.0, 8, 1), Entry("a", 100.0, 16, 1)};
  EXPECT_TRUE(internal::FindSweeps(results).empty());
  EXPECT_THAT(LeaderboardHtml(results), Not(HasSubstr("Parameter sweeps")));
  EXPECT_THAT(LeaderboardMarkdown(results), Not(HasSubstr("Parameter sweeps")));
  // Two points only, and the same point twice.
  results.entries = {Entry("a", 0.01, 4, 1), Entry("a", 1.0, 4, 1), Entry("a", 1.0, 4, 2)};
  EXPECT_TRUE(internal::FindSweeps(results).empty());
  // Three values, but of different methods, or on different test sets.
  results.entries = {Entry("a", 0.01, 4, 1), Entry("b", 1.0, 4, 1), Entry("a", 100.0, 4, 1)};
  EXPECT_TRUE(internal::FindSweeps(results).empty());
  results.entries = {Entry("a", 0.01, 4, 1), Entry("a", 1.0, 4, 1), Entry("a", 100.0, 4, 1)};
  results.entries[1].dataset = "other";
  EXPECT_TRUE(internal::FindSweeps(results).empty());
  // A string parameter differing is not a sweep either.
  results.entries = {Entry("a", 1, 4, 1), Entry("a", 1, 4, 1), Entry("a", 1, 4, 1)};
  results.entries[1].params["name"] = "y";
  results.entries[2].params["name"] = "z";
  EXPECT_TRUE(internal::FindSweeps(results).empty());
}

TEST(FindSweeps, TwoSweepsOfOneMethodAreToldApartByTheirFixedParameters) {
  SuiteResults results;
  for (const int k : {8, 16})
    for (const double lambda : {0.1, 1.0, 10.0})
      results.entries.push_back(Entry("a", lambda, k, 1));
  const auto sweeps = internal::FindSweeps(results);
  ASSERT_EQ(sweeps.size(), 1u);
  ASSERT_EQ(sweeps[0].series.size(), 2u);
  EXPECT_EQ(sweeps[0].series[0].label, "a (clusters=8)");
  EXPECT_EQ(sweeps[0].series[1].label, "a (clusters=16)");
}

// Leaderboards are a function of results.json: regenerating a committed suite without a sweep
// gives its committed pages byte for byte.
TEST(FindSweeps, CommittedLeaderboardsWithoutSweepsAreUnchanged) {
  int checked = 0;
  for (const auto& dir : fs::directory_iterator(fs::path(POSEBENCH_SOURCE_DIR) / "results")) {
    if (!fs::is_regular_file(dir.path() / "results.json")) continue;
    const SuiteResults results = ReadSuiteResults(dir.path() / "results.json");
    if (!internal::FindSweeps(results).empty()) continue;
    EXPECT_EQ(core::ReadFileToString(dir.path() / "leaderboard.md"), LeaderboardMarkdown(results))
        << dir.path();
    EXPECT_EQ(core::ReadFileToString(dir.path() / "leaderboard.html"), LeaderboardHtml(results))
        << dir.path();
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

}  // namespace
}  // namespace posebench::benchmarks
