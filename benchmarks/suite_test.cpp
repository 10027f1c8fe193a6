#include "benchmarks/suite.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "benchmarks/leaderboard.h"
#include "core/config.h"
#include "core/error.h"
#include "core/file.h"
#include "core/temp_dir.h"

namespace posebench::benchmarks {
namespace {

using ::testing::HasSubstr;

TEST(ApplyConfigOverrides, SetsNestedKeysKeepingTheRestAndTypedValues) {
  const std::string text = ApplyConfigOverrides(
      "kind: human_depth\nseed: 1\ncamera: {width: 320, height: 240}\n",
      {"seed=7", "camera.width=160", "output.correspondences=false"}, "suite: datasets.x");
  const core::ConfigNode node = core::ParseYamlConfig(text, "overridden");
  EXPECT_EQ(node.Get<std::string>("kind", ""), "human_depth");
  EXPECT_EQ(node.Get<int>("seed", 0), 7);
  EXPECT_EQ(node.Get<int>("camera.width", 0), 160);
  EXPECT_EQ(node.Get<int>("camera.height", 0), 240);
  EXPECT_FALSE(node.Get<bool>("output.correspondences", true));
}

TEST(ApplyConfigOverrides, RefusesEntriesWithoutAValueOrThroughAScalar) {
  try {
    ApplyConfigOverrides("seed: 1\n", {"seed"}, "suite.yaml: datasets.x");
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("suite.yaml: datasets.x.set"));
  }
  EXPECT_THROW(ApplyConfigOverrides("seed: 1\n", {"seed.x=2"}, "s"), core::Error);
}

TEST(Leaderboard, ListsEveryEntryWithItsIntervalAndPlotsCurves) {
  SuiteResults results;
  results.suite = "t";
  results.commit = "abc";
  ResultEntry a{"human_joints",     "m1", "d", {{"mAP@0.10", {0.5, 0.25, 0.75}}},
                {{"train_s", 2.0}}, {}};
  a.curves["worst_joint"] = {"D (m)", "fraction", {0.0, 0.1}, {0.0, 1.0}, {}};
  ResultEntry b{"human_joints", "m2", "d", {{"mAP@0.10", {0.125, 0.0, 0.25}}}, {}, {}};
  results.entries = {a, b};
  const std::string md = LeaderboardMarkdown(results);
  EXPECT_THAT(md, HasSubstr("| m1 | d | 0.500 [0.250, 0.750] |"));
  EXPECT_THAT(md, HasSubstr("| m2 | d | 0.125 [0.000, 0.250] |"));
  const std::string svg = CurveSvg(results, "worst_joint", "title");
  EXPECT_THAT(svg, HasSubstr("<polyline"));
  EXPECT_TRUE(CurveSvg(results, "no_such_curve", "x").empty());
  EXPECT_THAT(LeaderboardHtml(results), HasSubstr("<svg"));
}

TEST(LoadSuite, RunsNameATaskOfTheirMethodAndItsMetrics) {
  core::ScopedTempDir temp("posebench-suite-test");
  core::WriteFileAtomically(temp.path() / "d.yaml", "kind: human_depth\n");
  const auto suite_with = [&](const std::string& run) {
    const std::filesystem::path path = temp.path() / "s.yaml";
    core::WriteFileAtomically(
        path, "name: s\ndatasets:\n  d: {config: d.yaml}\nruns:\n  - " + run + "\n");
    return path;
  };
  const Suite ok = LoadSuite(
      suite_with("{method: shotton_parts, task: human_correspondences, train: d, test: d, metrics: "
                 "[corr_acc@0.15]}"));
  EXPECT_EQ(ok.runs[0].task, "human_correspondences");
  EXPECT_EQ(LoadSuite(suite_with("{method: mean_pose, train: d, test: d}")).runs[0].task,
            "human_joints");
  try {
    LoadSuite(suite_with("{method: mean_pose, task: human_parts, train: d, test: d}"));
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("task"));
    EXPECT_THAT(e.what(), HasSubstr("human_parts"));
  }
  // A metric of another task is refused.
  EXPECT_THROW(LoadSuite(suite_with("{method: shotton_parts, task: human_parts, train: d, test: "
                                    "d, metrics: [mAP@0.10]}")),
               core::Error);
}

}  // namespace
}  // namespace posebench::benchmarks
