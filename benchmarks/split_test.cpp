#include "benchmarks/split.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "benchmarks/leaderboard.h"
#include "benchmarks/results.h"
#include "benchmarks/suite.h"
#include "core/error.h"
#include "core/file.h"
#include "core/temp_dir.h"

namespace posebench::benchmarks {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

PoseMaterial Material(std::vector<int> shapes, double begin, double end,
                      std::vector<std::string> clips = {"bvh_01_01", "bvh_01_03"}) {
  PoseMaterial m;
  m.kind = "human_depth";
  m.shapes = std::move(shapes);
  m.clips = std::move(clips);
  m.frame_begin = begin;
  m.frame_end = end;
  m.distance_min_m = 1.5;
  m.distance_max_m = 4.0;
  return m;
}

TEST(ReadPoseMaterial, TakesTheGeneratorDefaultsForAbsentKeys) {
  const PoseMaterial m = ReadPoseMaterial(
      "kind: human_depth\nbody: {shapes: [1, 2]}\npose: {frame_range: [0.5, 1]}\n", "x");
  EXPECT_EQ(m.shapes, (std::vector<int>{1, 2}));
  EXPECT_EQ(m.clips.size(), 3u);  // Every mocap clip.
  EXPECT_EQ(m.frame_begin, 0.5);
  EXPECT_EQ(m.frame_end, 1.0);
  EXPECT_EQ(m.procedural_fraction, 0.0);
  EXPECT_EQ(ReadPoseMaterial("kind: human_depth\n", "x").shapes.size(), 15u);
  EXPECT_THROW(ReadPoseMaterial("kind: object_rgbd\n", "x"), core::Error);
}

TEST(ReadPoseMaterial, ReadsTheMotionKeysOfSkeletonPairs) {
  const PoseMaterial m = ReadPoseMaterial(
      "kind: skeleton_pairs\nbody: {shapes: [3]}\n"
      "motion: {clips: [bvh_01_03], frame_range: [0.75, 1]}\ncamera: {max_yaw_deg: 90}\n",
      "x");
  EXPECT_EQ(m.shapes, (std::vector<int>{3}));
  EXPECT_EQ(m.clips, (std::vector<std::string>{"bvh_01_03"}));
  EXPECT_EQ(m.frame_begin, 0.75);
  EXPECT_EQ(m.yaw_min_deg, -90.0);
  EXPECT_EQ(m.distance_min_m, 2.0);  // The generator's default.
  EXPECT_FALSE(CheckSplit(ReadPoseMaterial("kind: skeleton_pairs\nbody: {shapes: [1]}\n", "a"),
                          m)
                   .disjoint);  // [0, 1] of every clip overlaps [0.75, 1] of bvh_01_03.
}

TEST(CheckSplit, AcceptsDisjointShapesAndTouchingFrameRanges) {
  const SplitCheck ok = CheckSplit(Material({0, 1, 2}, 0.0, 0.8), Material({3, 4}, 0.8, 1.0));
  EXPECT_TRUE(ok.disjoint) << ok.problem;
  EXPECT_TRUE(ok.shared_shapes.empty());
  EXPECT_THAT(ok.camera_overlap, HasSubstr("distance identical [1.5, 4] m"));
  // Disjoint clips may share a frame range.
  EXPECT_TRUE(CheckSplit(Material({0}, 0.0, 1.0, {"bvh_01_01"}),
                         Material({1}, 0.0, 1.0, {"bvh_boxing_toes"}))
                  .disjoint);
}

TEST(CheckSplit, RefusesSharedShapesOverlappingRangesAndProceduralTestPoses) {
  const SplitCheck shapes = CheckSplit(Material({0, 1, 2}, 0.0, 0.8), Material({2, 1}, 0.8, 1.0));
  EXPECT_FALSE(shapes.disjoint);
  EXPECT_EQ(shapes.shared_shapes, (std::vector<int>{1, 2}));
  EXPECT_THAT(shapes.problem, HasSubstr("body.shapes share 1, 2"));
  const SplitCheck frames = CheckSplit(Material({0}, 0.0, 0.8), Material({1}, 0.7, 1.0));
  EXPECT_FALSE(frames.disjoint);
  EXPECT_EQ(frames.overlapping_clips, (std::vector<std::string>{"bvh_01_01", "bvh_01_03"}));
  EXPECT_THAT(frames.problem, HasSubstr("pose.frame_range"));
  PoseMaterial procedural = Material({1}, 0.8, 1.0);
  procedural.procedural_fraction = 0.5;
  EXPECT_FALSE(CheckSplit(Material({0}, 0.0, 0.8), procedural).disjoint);
  PoseMaterial train_procedural = Material({0}, 0.0, 0.8);
  train_procedural.procedural_fraction = 0.5;
  EXPECT_TRUE(CheckSplit(train_procedural, Material({1}, 0.8, 1.0)).disjoint);
}

// A suite with two datasets of one config, the test set declared test_of the training set.
fs::path WriteSplitSuite(const fs::path& dir, const std::string& train_set,
                         const std::string& test_set) {
  core::WriteFileAtomically(dir / "d.yaml", "kind: human_depth\n");
  const fs::path path = dir / "s.yaml";
  core::WriteFileAtomically(path, "name: s\ndatasets:\n  tr: {config: d.yaml, set: " + train_set +
                                      "}\n  te: {config: d.yaml, test_of: tr, set: " + test_set +
                                      "}\nruns:\n  - {method: mean_pose, train: tr, test: te}\n");
  return path;
}

std::string LoadError(const fs::path& path) {
  try {
    LoadSuite(path);
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput);
    return e.what();
  }
  ADD_FAILURE() << "loaded";
  return "";
}

TEST(LoadSuite, RefusesATestOfSplitThatSharesAShapeOrFramesNamingTheKey) {
  core::ScopedTempDir temp("posebench-split-test");
  const fs::path ok =
      WriteSplitSuite(temp.path(), R"(["body.shapes=[0, 1]", "pose.frame_range=[0, 0.8]"])",
                      R"(["body.shapes=[2]", "pose.frame_range=[0.8, 1]"])");
  EXPECT_EQ(LoadSuite(ok).datasets[1].test_of, "tr");

  const std::string shared = LoadError(
      WriteSplitSuite(temp.path(), R"(["body.shapes=[0, 1]", "pose.frame_range=[0, 0.8]"])",
                      R"(["body.shapes=[1, 2]", "pose.frame_range=[0.8, 1]"])"));
  EXPECT_THAT(shared, HasSubstr("s.yaml"));
  EXPECT_THAT(shared, HasSubstr("datasets.te.test_of"));
  EXPECT_THAT(shared, HasSubstr("body.shapes share 1"));

  const std::string frames = LoadError(
      WriteSplitSuite(temp.path(), R"(["body.shapes=[0, 1]", "pose.frame_range=[0, 0.8]"])",
                      R"(["body.shapes=[2]", "pose.frame_range=[0.5, 1]"])"));
  EXPECT_THAT(frames, HasSubstr("datasets.te.test_of"));
  EXPECT_THAT(frames, HasSubstr("pose.frame_range [0.5, 1]"));

  // The defaults (every shape, every frame) are not a split.
  EXPECT_THAT(LoadError(WriteSplitSuite(temp.path(), "[]", "[]")), HasSubstr("not disjoint"));
}

TEST(LoadSuite, RefusesARunThatTrainsADeclaredTestSetOnAnotherDataset) {
  core::ScopedTempDir temp("posebench-split-test");
  core::WriteFileAtomically(temp.path() / "d.yaml", "kind: human_depth\n");
  const fs::path path = temp.path() / "s.yaml";
  core::WriteFileAtomically(path, R"(name: s
datasets:
  tr: {config: d.yaml, set: ["body.shapes=[0]", "pose.clips=[bvh_01_01]"]}
  other: {config: d.yaml}
  te: {config: d.yaml, test_of: tr, set: ["body.shapes=[1]", "pose.clips=[bvh_boxing_toes]"]}
runs:
  - {method: mean_pose, train: other, test: te}
)");
  EXPECT_THAT(LoadError(path), HasSubstr("runs"));
  core::WriteFileAtomically(path, R"(name: s
datasets:
  tr: {config: d.yaml}
  te: {config: d.yaml, test_of: nope}
runs:
  - {method: mean_pose, train: tr, test: te}
)");
  EXPECT_THAT(LoadError(path), HasSubstr("datasets.te.test_of"));
}

TEST(CommittedSuites, EveryRunTestsOnADeclaredDisjointTestSetOfItsTrainingSet) {
  for (const char* name : {"smoke", "quick", "full"}) {
    const Suite suite = LoadSuite(FindSuiteFile(name));  // Checks each test_of split.
    for (const SuiteRun& run : suite.runs) {
      for (const SuiteDataset& d : suite.datasets) {
        if (d.name == run.test) {
          EXPECT_EQ(d.test_of, run.train) << name << " " << run.test;
        }
      }
    }
  }
}

TEST(SplitRecord, LivesBesideTheDatasetAndNamesTheTrainingFolderRelatively) {
  core::ScopedTempDir temp("posebench-split-test");
  const fs::path test_dir = temp.path() / "cache" / "te-1";
  EXPECT_EQ(SplitRecordPath(test_dir), temp.path() / "cache" / "te-1.split.json");
  EXPECT_EQ(SplitRecordPath(test_dir.string() + "/"), SplitRecordPath(test_dir));
  EXPECT_FALSE(ReadSplitRecord(test_dir).has_value());
  fs::create_directories(test_dir);
  const PoseMaterial tr = Material({0}, 0.0, 0.8), te = Material({1}, 0.8, 1.0);
  WriteSplitRecord(test_dir, SplitJson({"tr", temp.path() / "cache" / "tr-2", "h2"},
                                       {"te", test_dir, "h1"}, tr, te, CheckSplit(tr, te)));
  const auto record = ReadSplitRecord(test_dir);
  ASSERT_TRUE(record.has_value());
  EXPECT_EQ((*record)["train"]["dir"], "tr-2");
  EXPECT_EQ((*record)["disjoint"], true);
  EXPECT_EQ(SplitTrainDir(test_dir, *record), temp.path() / "cache" / "tr-2");
  core::WriteFileAtomically(SplitRecordPath(test_dir), "{\"format\": \"other\"}");
  EXPECT_THROW(ReadSplitRecord(test_dir), core::Error);
}

TEST(LeakageJson, HasThePercentilesTheContractNamesAndALine) {
  const metrics::LeakageSummary s =
      metrics::SummariseLeakage(std::vector<double>{0.005, 0.1, 0.2}, 10);
  const core::Json json = LeakageJson(s, "tr");
  for (const char* key : {"p5", "p50", "p95"})
    EXPECT_TRUE(json["nearest_train_pose_m"][key].is_number()) << key;
  EXPECT_NEAR(json["nearest_train_pose_m"]["p50"].get<double>(), 0.1, 1e-12);
  EXPECT_EQ(json["flagged"], true);
  EXPECT_THAT(LeakageLine(json), HasSubstr("0.100"));
  EXPECT_THAT(LeakageLine(json), HasSubstr("FLAGGED"));
  EXPECT_EQ(LeakageLine(nullptr), "no training set recorded");
}

TEST(SuiteResults, EntriesKeepSplitLeakageAndParamsThroughJson) {
  SuiteResults results;
  results.suite = "t";
  results.commit = "c";
  ResultEntry e;
  e.task = "human_joints";
  e.method = "m";
  e.dataset = "te";
  e.split = {{"train", "tr"}, {"test", "te"}, {"disjoint", true}};
  e.leakage = LeakageJson(metrics::SummariseLeakage(std::vector<double>{0.1}, 1), "tr");
  e.params = {{"max_depth", 12}};
  results.entries.push_back(e);
  const SuiteResults back = SuiteResultsFromJson(SuiteResultsToJson(results), "x");
  EXPECT_EQ(back.entries[0].split, e.split);
  EXPECT_EQ(back.entries[0].leakage, e.leakage);
  EXPECT_EQ(back.entries[0].params, e.params);
  // Entries written before these members read as null.
  ResultEntry plain = e;
  plain.split = plain.leakage = plain.params = nullptr;
  results.entries = {plain};
  const core::Json json = SuiteResultsToJson(results);
  EXPECT_FALSE(json["entries"][0].contains("split"));
  EXPECT_TRUE(SuiteResultsFromJson(json, "x").entries[0].split.is_null());
}

TEST(Leaderboard, PrintsTheLeakageLinePerRunAndMarksFlaggedRuns) {
  SuiteResults results;
  results.suite = "t";
  ResultEntry clean;
  clean.task = "human_joints";
  clean.method = "far";
  clean.dataset = "te";
  clean.metrics["msJE"] = {1.0, 0.5, 1.5};
  clean.split = {{"train", "tr"}, {"test", "te"}, {"disjoint", true}, {"declared", true}};
  clean.leakage = LeakageJson(metrics::SummariseLeakage(std::vector<double>{0.2}, 1), "tr");
  ResultEntry leaky = clean;
  leaky.method = "near";
  leaky.leakage = LeakageJson(metrics::SummariseLeakage(std::vector<double>{0.001}, 1), "tr");
  results.entries = {clean, leaky};
  const std::string md = LeaderboardMarkdown(results);
  EXPECT_THAT(md, HasSubstr("## Protocol"));
  EXPECT_THAT(md, HasSubstr("| near (LEAKAGE) | te |"));
  EXPECT_THAT(md, HasSubstr("| far | te |"));
  EXPECT_THAT(md, HasSubstr("far human_joints: trained on tr, tested on te: disjoint split "
                            "(declared test_of); nearest training pose p5/p50/p95 "
                            "0.200/0.200/0.200 m; 0.0% within 1 cm"));
  EXPECT_THAT(LeaderboardHtml(results), HasSubstr("near (LEAKAGE)"));
}

}  // namespace
}  // namespace posebench::benchmarks
