#include "benchmarks/results_index.h"

#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/file.h"
#include "core/temp_dir.h"

namespace posebench::benchmarks {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

ResultEntry Entry(const std::string& task, const std::string& method, const std::string& metric,
                  metrics::Estimate estimate, bool disjoint) {
  ResultEntry e;
  e.task = task;
  e.method = method;
  e.dataset = "test_set";
  e.metrics[metric] = estimate;
  e.split = {{"train", "train_set"}, {"test", "test_set"}, {"disjoint", disjoint}};
  return e;
}

// A suite with two methods on human_joints: shotton_parts is better by mAP@0.10 (higher is better)
// and by msJE (lower is better).
SuiteResults Suite(const std::string& name, const std::string& date) {
  SuiteResults r;
  r.suite = name;
  r.commit = "0123456789abcdef0123456789abcdef01234567";
  r.date = date;
  r.machine = {{"cpu", "Test CPU"}, {"threads", 2}};
  r.entries.push_back(Entry("human_joints", "mean_pose", "mAP@0.10", {0.013, 0.006, 0.030}, true));
  r.entries.push_back(
      Entry("human_joints", "shotton_parts", "mAP@0.10", {0.288, 0.260, 0.333}, true));
  r.entries.back().metrics["msJE"] = {6.6, 6.2, 7.1};
  r.entries.front().metrics["msJE"] = {7.3, 7.0, 7.6};
  return r;
}

void Write(const fs::path& dir, const SuiteResults& results) {
  fs::create_directories(dir / results.suite);
  WriteSuiteResults(dir / results.suite / "results.json", results);
}

TEST(ResultsIndex, ListsSuitesNewestFirstThenUndatedByName) {
  core::ScopedTempDir temp("posebench-index-test");
  Write(temp.path(), Suite("old", "2026-01-02T03:04:05Z"));
  Write(temp.path(), Suite("new", "2026-12-22T07:05:00Z"));
  Write(temp.path(), Suite("zeta_undated", ""));
  Write(temp.path(), Suite("alpha_undated", ""));
  fs::create_directories(temp.path() / "no_results_here");
  fs::create_directories(temp.path() / ".staging");  // refresh-results.sh's staging folder.
  core::WriteFileAtomically(temp.path() / ".staging" / "results.json", "{}");

  const std::vector<IndexedSuite> suites = ReadResultsIndex(temp.path());
  ASSERT_EQ(suites.size(), 4u);
  EXPECT_EQ(suites[0].folder, "new");
  EXPECT_EQ(suites[1].folder, "old");
  EXPECT_EQ(suites[2].folder, "alpha_undated");
  EXPECT_EQ(suites[3].folder, "zeta_undated");

  const std::string md = ResultsIndexMarkdown(temp.path());
  const size_t n = md.find("[new]"), o = md.find("[old]"), a = md.find("[alpha_undated]"),
               z = md.find("[zeta_undated]");
  ASSERT_NE(z, std::string::npos) << md;
  EXPECT_LT(n, o);
  EXPECT_LT(o, a);
  EXPECT_LT(a, z);
  EXPECT_THAT(md, Not(HasSubstr("no_results_here")));
  EXPECT_THAT(md, Not(HasSubstr("staging")));
}

TEST(ResultsIndex, ShowsADashForAMissingDate) {
  core::ScopedTempDir temp("posebench-index-test");
  Write(temp.path(), Suite("undated", ""));
  const std::string md = ResultsIndexMarkdown(temp.path());
  EXPECT_THAT(md, HasSubstr("[undated](undated/leaderboard.md) | — | `0123456789ab` |")) << md;
  EXPECT_THAT(ResultsIndexHtml(temp.path()), HasSubstr("<span class=\"nowrap\">—</span>"));
}

TEST(ResultsIndex, RowsLinkTheLeaderboardsAndNameTheBestMethodPerTask) {
  core::ScopedTempDir temp("posebench-index-test");
  SuiteResults results = Suite("quick", "2026-12-22T07:05:00Z");
  results.entries.push_back(
      Entry("human_parts", "shotton_parts", "part_acc", {0.219, 0.200, 0.240}, false));
  Write(temp.path(), results);
  const std::string md = ResultsIndexMarkdown(temp.path());
  EXPECT_THAT(md, HasSubstr("[quick](quick/leaderboard.md)"));
  EXPECT_THAT(md, HasSubstr("| Test CPU, 2 threads | 3 | mean_pose, shotton_parts |"));
  // mAP@0.10 comes before msJE by name; shotton_parts has the higher value.
  EXPECT_THAT(md, HasSubstr("human_joints: shotton_parts, mAP@0.10 ↑ 0.288 [0.260, 0.333]<br>"
                            "human_parts: shotton_parts, part_acc ↑ 0.219 [0.200, 0.240] |"))
      << md;
  EXPECT_THAT(md, HasSubstr("| 2 disjoint, 1 NOT disjoint |"));
  const std::string html = ResultsIndexHtml(temp.path());
  EXPECT_THAT(html, HasSubstr("<a href=\"quick/leaderboard.html\">quick</a>"));
  EXPECT_THAT(html, Not(HasSubstr("<script")));
  EXPECT_THAT(html, HasSubstr("<td class=\"nowrap\">human_joints</td><td>shotton_parts</td>"
                              "<td class=\"nowrap\">mAP@0.10 ↑ 0.288 [0.260, 0.333]</td>"));
  EXPECT_THAT(html, HasSubstr("rowspan=\"2\""));  // The suite's cells span its two tasks.
}

TEST(ResultsIndex, TheLowerIsBetterMetricPicksTheSmallestValue) {
  core::ScopedTempDir temp("posebench-index-test");
  SuiteResults results = Suite("errors", "");
  for (ResultEntry& e : results.entries) e.metrics.erase("mAP@0.10");
  results.entries[1].metrics["msJE"] = {8.0, 7.5, 8.5};  // mean_pose is now better.
  for (ResultEntry& e : results.entries) e.split = nullptr;
  Write(temp.path(), results);
  const std::string md = ResultsIndexMarkdown(temp.path());
  EXPECT_THAT(md, HasSubstr("human_joints: mean_pose, msJE ↓ 7.300 [7.000, 7.600]")) << md;
  EXPECT_THAT(md, HasSubstr("| no split recorded |"));
}

TEST(ResultsIndex, TheBestOfAChainedRunNamesTheRunItReads) {
  core::ScopedTempDir temp("posebench-index-test");
  SuiteResults results = Suite("chained", "");
  results.entries.push_back(
      Entry("human_joints", "identity", "mAP@0.10", {0.300, 0.270, 0.340}, true));
  results.entries.back().run = "corrected";
  results.entries.back().inputs = {{"estimates", {{"run", "parts"}}}};
  Write(temp.path(), results);
  EXPECT_THAT(ResultsIndexMarkdown(temp.path()),
              HasSubstr("human_joints: identity ← parts, mAP@0.10 ↑ 0.300 [0.270, 0.340]"));
}

TEST(ResultsIndex, AMalformedResultsFileIsABadInputErrorNamingIt) {
  core::ScopedTempDir temp("posebench-index-test");
  Write(temp.path(), Suite("good", ""));
  fs::create_directories(temp.path() / "broken");
  const fs::path broken = temp.path() / "broken" / "results.json";
  core::WriteFileAtomically(broken, R"({"suite": "broken", "commit": "abc"})");
  try {
    ResultsIndexMarkdown(temp.path());
    FAIL() << "expected an error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput);
    EXPECT_THAT(e.what(), HasSubstr(broken.string()));
  }
  core::WriteFileAtomically(broken, "{not json");
  EXPECT_THROW(WriteResultsIndex(temp.path()), core::Error);
  EXPECT_FALSE(fs::exists(temp.path() / "index.md"));
}

TEST(ResultsIndex, AFileIsNotAFolder) {
  core::ScopedTempDir temp("posebench-index-test");
  core::WriteFileAtomically(temp.path() / "file", "x");
  try {
    ReadResultsIndex(temp.path() / "file");
    FAIL() << "expected an error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput);
    EXPECT_THAT(e.what(), HasSubstr("not a folder"));
  }
}

TEST(ResultsIndex, WritesBothPagesAndTheirContentsAreDeterministic) {
  core::ScopedTempDir temp("posebench-index-test");
  Write(temp.path(), Suite("quick", "2026-12-22T07:05:00Z"));
  const ResultsIndexSummary summary = WriteResultsIndex(temp.path());
  EXPECT_EQ(summary.suites, 1u);
  EXPECT_EQ(core::ReadFileToString(summary.markdown_path), ResultsIndexMarkdown(temp.path()));
  EXPECT_EQ(core::ReadFileToString(summary.html_path), ResultsIndexHtml(temp.path()));
  // The index files themselves are not suites.
  EXPECT_EQ(WriteResultsIndex(temp.path()).suites, 1u);
}

// The committed index must follow the committed results: scripts/refresh-results.sh regenerates
// it; after changing results/ by hand, run `posebench bench --index results`.
TEST(ResultsIndex, TheCommittedIndexMatchesTheCommittedResults) {
  const fs::path results = fs::path(POSEBENCH_SOURCE_DIR) / "results";
  EXPECT_EQ(core::ReadFileToString(results / "index.md"), ResultsIndexMarkdown(results))
      << "regenerate with: posebench bench --index results";
  EXPECT_EQ(core::ReadFileToString(results / "index.html"), ResultsIndexHtml(results))
      << "regenerate with: posebench bench --index results";
}

}  // namespace
}  // namespace posebench::benchmarks
