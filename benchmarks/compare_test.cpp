#include "benchmarks/compare.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/temp_dir.h"

namespace posebench::benchmarks {
namespace {

using ::testing::HasSubstr;

SuiteResults Base() {
  SuiteResults r;
  r.suite = "smoke";
  r.commit = "abc";
  ResultEntry e{"human_joints", "shotton_parts", "human_depth_quick", {}, {{"train_s", 3.0}}, {}};
  e.metrics["mAP@0.10"] = {0.60, 0.55, 0.65};
  e.metrics["msJE"] = {1.50, 1.40, 1.60};
  e.metrics["custom_score"] = {2.0, 2.0, 2.0};
  r.entries.push_back(e);
  return r;
}

TEST(DirectionOf, KnowsTheProjectsMetricNames) {
  EXPECT_EQ(DirectionOf("worst_joint_acc@0.10"), MetricDirection::kHigherIsBetter);
  EXPECT_EQ(DirectionOf("joint_acc@0.10"), MetricDirection::kHigherIsBetter);
  EXPECT_EQ(DirectionOf("mAP@0.10"), MetricDirection::kHigherIsBetter);
  EXPECT_EQ(DirectionOf("f_measure"), MetricDirection::kHigherIsBetter);
  EXPECT_EQ(DirectionOf("msJE"), MetricDirection::kLowerIsBetter);
  EXPECT_EQ(DirectionOf("median_joint_error_m"), MetricDirection::kLowerIsBetter);
  EXPECT_EQ(DirectionOf("custom_score"), MetricDirection::kUnknown);
}

TEST(CompareResults, IdenticalResultsHaveNoRegression) {
  const CompareSummary s = CompareResults(Base(), Base());
  EXPECT_EQ(s.regressions, 0);
  EXPECT_EQ(s.rows.size(), 3u);
  for (const auto& row : s.rows) EXPECT_EQ(row.verdict, Verdict::kSame);
}

TEST(CompareResults, WorseMetricsRegressAndBetterOnesDoNot) {
  SuiteResults current = Base();
  current.entries[0].metrics["mAP@0.10"].value = 0.58;  // Worse.
  current.entries[0].metrics["msJE"].value = 1.45;      // Better (lower).
  const CompareSummary s = CompareResults(Base(), current);
  EXPECT_EQ(s.regressions, 1);
  EXPECT_EQ(s.improvements, 1);
  EXPECT_THAT(s.markdown, HasSubstr("| mAP@0.10 | 0.6 | 0.58 | -0.02 | **WORSE** |"));
  // Within the base's confidence interval it is not a regression when CIs are used.
  CompareOptions with_ci;
  with_ci.use_confidence_intervals = true;
  EXPECT_EQ(CompareResults(Base(), current, with_ci).regressions, 0);
  current.entries[0].metrics["mAP@0.10"].value = 0.50;
  EXPECT_EQ(CompareResults(Base(), current, with_ci).regressions, 1);
  CompareOptions tolerant;
  tolerant.absolute_tolerance = 0.2;
  EXPECT_EQ(CompareResults(Base(), current, tolerant).regressions, 0);
}

TEST(CompareResults, CiOverlapRegressesOnlyWhenTheIntervalsAreDisjointOnTheWorseSide) {
  CompareOptions overlap;
  overlap.ci_overlap = true;
  SuiteResults current = Base();  // Base mAP 0.60 [0.55, 0.65], msJE 1.50 [1.40, 1.60].
  current.entries[0].metrics["mAP@0.10"] = {0.50, 0.45, 0.56};  // Overlaps at [0.55, 0.56].
  EXPECT_EQ(CompareResults(Base(), current, overlap).regressions, 0);
  EXPECT_EQ(CompareResults(Base(), current).regressions, 1);
  current.entries[0].metrics["mAP@0.10"] = {0.50, 0.45, 0.549};  // Wholly below.
  const CompareSummary below = CompareResults(Base(), current, overlap);
  EXPECT_EQ(below.regressions, 1);
  EXPECT_THAT(below.markdown, HasSubstr("wholly on the worse side"));
  current.entries[0].metrics["mAP@0.10"] = {0.75, 0.70, 0.80};  // Wholly above: better.
  current.entries[0].metrics["msJE"] = {1.70, 1.61, 1.80};      // Wholly above: worse.
  const CompareSummary msje = CompareResults(Base(), current, overlap);
  EXPECT_EQ(msje.regressions, 1);
  EXPECT_EQ(msje.improvements, 1);
  current.entries[0].metrics["msJE"] = {1.30, 1.20, 1.39};  // Wholly below: better.
  EXPECT_EQ(CompareResults(Base(), current, overlap).regressions, 0);
  // Unknown direction: disjoint either way regresses; a missing interval is the point value.
  current = Base();
  current.entries[0].metrics["custom_score"] = {1.9, std::nan(""), std::nan("")};
  EXPECT_EQ(CompareResults(Base(), current, overlap).regressions, 1);
  current.entries[0].metrics["custom_score"] = {1.9, 1.8, 2.0};
  EXPECT_EQ(CompareResults(Base(), current, overlap).regressions, 0);
  // The tolerance still applies, and a missing metric still regresses.
  current = Base();
  current.entries[0].metrics["mAP@0.10"] = {0.50, 0.49, 0.51};
  overlap.absolute_tolerance = 0.2;
  EXPECT_EQ(CompareResults(Base(), current, overlap).regressions, 0);
  current.entries[0].metrics.erase("msJE");
  EXPECT_EQ(CompareResults(Base(), current, overlap).regressions, 1);
}

TEST(CompareResults, ChangedUnknownAndMissingMetricsRegressNewOnesDoNot) {
  SuiteResults current = Base();
  current.entries[0].metrics["custom_score"].value = 2.5;
  EXPECT_EQ(CompareResults(Base(), current).regressions, 1);
  current = Base();
  current.entries[0].metrics.erase("msJE");
  current.entries[0].metrics["new_acc"] = {0.1, 0.1, 0.1};
  const CompareSummary s = CompareResults(Base(), current);
  EXPECT_EQ(s.regressions, 1);
  EXPECT_THAT(s.markdown, HasSubstr("**MISSING**"));
  EXPECT_THAT(s.markdown, HasSubstr("| new_acc | — | 0.1 | — | new |"));
  current = Base();
  current.entries.clear();
  EXPECT_EQ(CompareResults(Base(), current).regressions, 3);
}

TEST(SuiteResults, JsonRoundTripAndBadFiles) {
  core::ScopedTempDir dir;
  SuiteResults base = Base();
  base.entries[0].metrics["nan_metric"] = {std::nan(""), std::nan(""), std::nan("")};
  WriteSuiteResults(dir / "r.json", base);
  const SuiteResults read = ReadSuiteResults(dir / "r.json");
  EXPECT_EQ(read.suite, "smoke");
  ASSERT_EQ(read.entries.size(), 1u);
  EXPECT_DOUBLE_EQ(read.entries[0].metrics.at("mAP@0.10").ci_high, 0.65);
  EXPECT_TRUE(std::isnan(read.entries[0].metrics.at("nan_metric").value));
  EXPECT_DOUBLE_EQ(read.entries[0].timings_s.at("train_s"), 3.0);
  EXPECT_EQ(CompareResults(base, read).regressions, 0);

  core::Json broken = SuiteResultsToJson(Base());
  broken["entries"][0].erase("method");
  try {
    SuiteResultsFromJson(broken, "new.json");
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("new.json: entries[0]: missing key 'method'"));
  }
}

}  // namespace
}  // namespace posebench::benchmarks
