// Task human_orientation on a tiny human_depth dataset: hand-made prediction files with known
// accuracies, a file without clusters, the bad inputs that must be refused in one line, the
// registry's entries, and a stereo method's own predictions scored end to end.
#include "benchmarks/orientation_task.h"

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "benchmarks/suite.h"
#include "core/config.h"
#include "core/error.h"
#include "core/file.h"
#include "core/json.h"
#include "core/strings.h"
#include "core/temp_dir.h"
#include "methods/method.h"
#include "methods/stereo_orientation.h"
#include "scenes/generators.h"
#include "scenes/human_dataset.h"

namespace posebench::benchmarks {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using Frames = std::map<int64_t, methods::OrientationPrediction>;

// The capsule body at 64x48, as the other task tests use: seconds under the sanitizers.
constexpr const char* kHumanConfig = R"(kind: human_depth
seed: 21
frames: 6
body: {model: capsule, kernel_points: 64, shapes: [3, 7, 12]}
pose: {clips: [bvh_01_01], perturbations_per_pose: 0, min_mean_joint_distance_m: 0.3}
camera: {width: 64, height: 48, distance_min_m: 2.0, distance_max_m: 3.0}
output: {correspondences: false}
)";

// As benchmarks/skeleton_tasks_test.cpp's.
constexpr const char* kPairsConfig = R"(kind: skeleton_pairs
seed: 5
frames: 12
camera: {width: 64, height: 48}
motion: {clips: [bvh_01_01, bvh_01_03, bvh_boxing_toes], frame_stride: 20, sequence_frames: 3}
body: {shapes: [0, 7, 14]}
output: {write_depth: false}
)";

// The capsule body at 160x120 seen by a small stereo rig, as methods/stereo_grid_test.cpp's.
constexpr const char* kStereoConfig = R"(kind: human_stereo
seed: 5
frames: 8
body: {model: capsule, kernel_points: 64}
pose: {clips: [bvh_01_01], perturbations_per_pose: 0, min_mean_joint_distance_m: 0.3}
camera: {width: 160, height: 120, distance_min_m: 2.0, distance_max_m: 3.0}
crop: {probability: 0.0}
clutter: {max_boxes: 0}
stereo: {baseline_m: 0.2, num_disparities: 32}
)";

std::string BadInputMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return {};
}

void Generate(const char* yaml, const fs::path& out) {
  auto loaded = scenes::LoadGeneratorFromText(yaml, out.filename().string() + ".yaml");
  scenes::GenerateOptions options;
  options.frames = loaded.frames;
  options.progress.mode = core::ProgressMode::kSilent;
  scenes::GenerateDataset(*loaded.generator, out, options);
}

class OrientationTask : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    temp_ = new core::ScopedTempDir("posebench-orientation-task");
    Generate(kHumanConfig, Dir() / "human");
    const scenes::HumanDataset data = scenes::HumanDataset::Open(Dir() / "human");
    const methods::PoseAngles angles = methods::ReadPoseAngles(data, data.frames());
    methods::OrientationClusterOptions options;
    options.num_clusters = 2;
    options.restarts = 3;
    clusters_ = new methods::OrientationClusters(
        methods::ClusterOrientations(angles.features, angles.yaw_deg, options));
    truth_clusters_ = new std::vector<int>(methods::DatasetClusters(*clusters_, data));
    truth_directions_ = new std::vector<int>();
    for (const double yaw : angles.yaw_deg)
      truth_directions_->push_back(methods::DirectionFromYaw(yaw));
  }
  static void TearDownTestSuite() {
    delete truth_directions_;
    delete truth_clusters_;
    delete clusters_;
    delete temp_;
  }
  static fs::path Dir() { return temp_->path(); }
  static fs::path Human() { return Dir() / "human"; }

  // Every frame right: its true cluster (whose direction need not be the frame's) and direction.
  static Frames Truth() {
    Frames frames;
    for (size_t f = 0; f < truth_clusters_->size(); ++f)
      frames[static_cast<int64_t>(f)] = {(*truth_clusters_)[f], (*truth_directions_)[f],
                                         std::vector<double>(2, 0.5)};
    return frames;
  }
  static fs::path Write(const std::string& name, const Frames& frames, bool with_clusters = true) {
    methods::WriteOrientationPredictions(Dir() / name, frames, with_clusters ? clusters_ : nullptr);
    return Dir() / name;
  }
  static TaskEvaluation Evaluate(const fs::path& predictions, const fs::path& dataset = Human()) {
    EvalOptions options;
    options.bootstrap.num_resamples = 50;
    return EvaluateTask("human_orientation", dataset, predictions, options);
  }

  static core::ScopedTempDir* temp_;
  static methods::OrientationClusters* clusters_;
  static std::vector<int>* truth_clusters_;
  static std::vector<int>* truth_directions_;
};
core::ScopedTempDir* OrientationTask::temp_ = nullptr;
methods::OrientationClusters* OrientationTask::clusters_ = nullptr;
std::vector<int>* OrientationTask::truth_clusters_ = nullptr;
std::vector<int>* OrientationTask::truth_directions_ = nullptr;

TEST_F(OrientationTask, IsInTheRegistryRankedByOrientationAccuracy) {
  EXPECT_THAT(Tasks(), ::testing::Contains("human_orientation"));
  EXPECT_EQ(TaskHeadlineMetric("human_orientation"), "orientation_acc");
  EXPECT_THAT(TaskMetricNames("human_orientation"),
              ::testing::ElementsAre("orientation_acc", "direction8_acc"));
  for (const char* method : {"stereo_grid", "stereo_depthcmp"}) {
    EXPECT_TRUE(methods::FindMethod(method).HasTask("human_orientation")) << method;
    EXPECT_EQ(methods::FindMethod(method).task(), "human_joints") << method;
  }
}

TEST_F(OrientationTask, TheTruthScoresOneOnBothMetrics) {
  const TaskEvaluation e = Evaluate(Write("truth.jsonl", Truth()));
  EXPECT_EQ(e.task, "human_orientation");
  EXPECT_EQ(e.frames, 6);
  EXPECT_EQ(e.missing_frames, 0);
  std::vector<std::string> names;
  for (const auto& [name, estimate] : e.metrics) names.push_back(name);
  EXPECT_THAT(names, ::testing::UnorderedElementsAreArray(TaskMetricNames("human_orientation")));
  for (const char* metric : {"orientation_acc", "direction8_acc"}) {
    EXPECT_EQ(e.metrics.at(metric).value, 1.0) << metric;
    EXPECT_EQ(e.metrics.at(metric).ci_low, 1.0) << metric;
    EXPECT_EQ(e.metrics.at(metric).ci_high, 1.0) << metric;
  }
  EXPECT_EQ(e.details.at("num_clusters"), 2);
  // The confusion over the 8 directions is diagonal and counts every frame.
  const core::Json& counts = e.details.at("direction8_confusion").at("counts_truth_by_predicted");
  int64_t total = 0;
  for (int t = 0; t < 8; ++t)
    for (int p = 0; p < 8; ++p) {
      const auto n = counts[static_cast<size_t>(t)][static_cast<size_t>(p)].get<int64_t>();
      total += n;
      if (t != p) {
        EXPECT_EQ(n, 0);
      }
    }
  EXPECT_EQ(total, 6);
  EXPECT_EQ(e.curves.at("direction8_acc").x_names.size(), 8u);
}

TEST_F(OrientationTask, HandMadePredictionsScoreTheirKnownAccuracies) {
  Frames frames = Truth();
  // Frames 0 and 1 in the other cluster (orientation 4 of 6); frame 0 also facing the opposite
  // way (direction 5 of 6), so that the two metrics are independent of each other.
  for (const int64_t f : {0, 1}) frames[f].cluster = 1 - frames[f].cluster;
  frames[0].direction = (frames[0].direction + 4) % 8;
  const TaskEvaluation e = Evaluate(Write("known.jsonl", frames));
  const metrics::Estimate& orientation = e.metrics.at("orientation_acc");
  const metrics::Estimate& direction = e.metrics.at("direction8_acc");
  EXPECT_DOUBLE_EQ(orientation.value, 4.0 / 6.0);
  EXPECT_DOUBLE_EQ(direction.value, 5.0 / 6.0);
  for (const metrics::Estimate* m : {&orientation, &direction}) {
    EXPECT_LE(m->ci_low, m->value);
    EXPECT_GE(m->ci_high, m->value);
    EXPECT_LT(m->ci_low, m->ci_high);
  }
  const int t = (*truth_directions_)[0];
  const core::Json& counts = e.details.at("direction8_confusion").at("counts_truth_by_predicted");
  EXPECT_EQ(counts[static_cast<size_t>(t)][static_cast<size_t>((t + 4) % 8)], 1);
  // The per-direction curve: the recall of each true direction (null for one with no frame).
  const Curve& curve = e.curves.at("direction8_acc");
  int64_t frames_of_t = 0;
  for (const int d : *truth_directions_) frames_of_t += d == t;
  EXPECT_DOUBLE_EQ(curve.y[static_cast<size_t>(t)],
                   static_cast<double>(frames_of_t - 1) / static_cast<double>(frames_of_t));
  // The JSON carries both metrics under the contract's keys.
  const core::Json json = TaskEvaluationToJson(e);
  EXPECT_DOUBLE_EQ(json.at("metrics").at("orientation_acc").at("value").get<double>(), 4.0 / 6.0);
  EXPECT_TRUE(json.at("metrics").at("direction8_acc").contains("ci_low"));
}

TEST_F(OrientationTask, AFileWithoutClustersGetsOnlyTheDirectionAccuracy) {
  Frames frames = Truth();
  frames[2].direction = (frames[2].direction + 1) % 8;
  const fs::path file = Write("no_clusters.jsonl", frames, false);
  const TaskEvaluation e = Evaluate(file);
  EXPECT_FALSE(e.metrics.contains("orientation_acc"));
  EXPECT_DOUBLE_EQ(e.metrics.at("direction8_acc").value, 5.0 / 6.0);
  EXPECT_THAT(e.details.at("orientation_acc").get<std::string>(),
              HasSubstr(file.string() + ": the header carries no clusters"));
  EXPECT_EQ(e.details.at("num_clusters"), 0);
}

TEST_F(OrientationTask, BadInputsAreRefusedInOneLineNamingTheFile) {
  // A dataset frame without a prediction.
  Frames missing = Truth();
  missing.erase(3);
  const fs::path missing_file = Write("missing.jsonl", missing);
  EXPECT_THAT(BadInputMessage([&] { Evaluate(missing_file); }),
              HasSubstr(missing_file.string() + ": frame 3 has no prediction"));
  // A frame the dataset does not have: its line (header on line 1, frames 0..5, then 99).
  Frames extra = Truth();
  extra[99] = extra[0];
  const fs::path extra_file = Write("extra.jsonl", extra);
  EXPECT_THAT(BadInputMessage([&] { Evaluate(extra_file); }),
              HasSubstr(extra_file.string() + ":8: frame 99 is not in the dataset"));
  // A cluster the header's 2 clusters do not have (frame 4 on line 6).
  Frames cluster = Truth();
  cluster[4].cluster = 2;
  const fs::path cluster_file = Write("cluster.jsonl", cluster);
  EXPECT_THAT(BadInputMessage([&] { Evaluate(cluster_file); }),
              HasSubstr(cluster_file.string() + ":6: frame 4: cluster 2 is not one of the 2"));
  // Probabilities that are not one per cluster.
  Frames probabilities = Truth();
  probabilities[1].cluster_probabilities = {1.0};
  const fs::path probabilities_file = Write("probabilities.jsonl", probabilities);
  EXPECT_THAT(BadInputMessage([&] { Evaluate(probabilities_file); }),
              HasSubstr(probabilities_file.string() + ":3: frame 1: 1 cluster_probabilities"));
  // An unknown direction name and a negative cluster, in hand-written lines.
  std::string text = core::ReadFileToString(Write("names.jsonl", Truth()));
  // Keys are written in name order: a line's direction8 comes before its frame.
  const size_t at = text.rfind("\"direction8\":\"", text.find("\"frame\":2}"));
  ASSERT_NE(at, std::string::npos);
  text.insert(at + 14, "up-");
  core::WriteFileAtomically(Dir() / "names.jsonl", text);
  EXPECT_THAT(BadInputMessage([&] { Evaluate(Dir() / "names.jsonl"); }),
              HasSubstr((Dir() / "names.jsonl").string() + ":4: direction8"));
  core::WriteFileAtomically(Dir() / "negative.jsonl",
                            "{\"frame\":0,\"cluster\":-1,\"direction8\":\"front\"}\n");
  EXPECT_THAT(BadInputMessage([&] { Evaluate(Dir() / "negative.jsonl"); }),
              HasSubstr((Dir() / "negative.jsonl").string() + ":1: cluster"));
  // A dataset of another kind, named.
  Generate(kPairsConfig, Dir() / "pairs");
  EXPECT_THAT(BadInputMessage([&] { Evaluate(Write("p.jsonl", Truth()), Dir() / "pairs"); }),
              HasSubstr((Dir() / "pairs").string() + ": kind 'skeleton_pairs'"));
  // No ground-truth file: the true cluster needs a method's clusters.
  EXPECT_THAT(
      BadInputMessage([&] { ExportGroundTruth("human_orientation", Human(), Dir() / "gt.jsonl"); }),
      HasSubstr("human_orientation has no ground-truth file"));
  EXPECT_FALSE(fs::exists(Dir() / "gt.jsonl"));
}

constexpr const char* kTinyStereoParams =
    "{num_clusters: 2, kmeans_restarts: 3, pixels_per_image: 40, predict_pixels: 60, "
    "stage1_trees: 2, stage1_depth: 6, stage2_trees: 1, stage2_depth: 4, candidate_features: 10, "
    "candidate_thresholds: 5, leaf_reservoir: 16}";

// stereo_grid predicts the task through the method interface (as a suite run does), and the file
// scores under it: the header's clusters are the model's.
TEST_F(OrientationTask, AStereoMethodsPredictionsScoreEndToEnd) {
  Generate(kStereoConfig, Dir() / "stereo");
  const methods::Method& method = methods::FindMethod("stereo_grid");
  const core::Json params =
      method.ResolveParams(core::ParseYamlConfig(kTinyStereoParams, "params"));
  method.Train(Dir() / "stereo", params, Dir() / "grid.model", {});
  const fs::path predictions = Dir() / "grid_orientation.jsonl";
  const methods::PredictSummary summary =
      method.Predict(Dir() / "grid.model", Dir() / "stereo", predictions, "human_orientation", {});
  EXPECT_EQ(summary.frames, 8);
  methods::OrientationClusters header;
  const Frames frames = methods::ReadOrientationPredictions(predictions, &header);
  ASSERT_EQ(header.num_clusters, 2);
  for (const auto& [frame, p] : frames) {
    // The argmax of the stage-1 histogram, and that cluster's direction.
    const auto& q = p.cluster_probabilities;
    ASSERT_EQ(q.size(), 2u);
    EXPECT_EQ(p.cluster, q[1] > q[0] ? 1 : 0) << frame;
    EXPECT_EQ(p.direction, header.direction[static_cast<size_t>(p.cluster)]) << frame;
  }
  const TaskEvaluation e = Evaluate(predictions, Dir() / "stereo");
  EXPECT_EQ(e.frames, 8);
  for (const char* metric : {"orientation_acc", "direction8_acc"}) {
    EXPECT_GE(e.metrics.at(metric).value, 0.0) << metric;
    EXPECT_LE(e.metrics.at(metric).value, 1.0) << metric;
  }
}

// A suite runs `task: human_orientation` for a stereo method, on the model its human_joints run
// trains; a method without the task is refused when the suite loads.
TEST_F(OrientationTask, SuitesRunTheTaskForTheStereoMethods) {
  core::WriteFileAtomically(Dir() / "stereo.yaml", kStereoConfig);
  const auto suite_with = [&](const std::string& runs) {
    core::WriteFileAtomically(
        Dir() / "s.yaml",
        core::StrCat("name: o\nbootstrap: {resamples: 20, seed: 3}\n",
                     "datasets:\n  d: {config: stereo.yaml, frames: 6}\n", "runs:\n", runs));
    return Dir() / "s.yaml";
  };
  const std::string grid =
      core::StrCat("{method: stereo_grid, train: d, test: d, params: ", kTinyStereoParams);
  const Suite suite = LoadSuite(suite_with(core::StrCat(
      "  - ", grid, "}\n", "  - ", grid, ", task: human_orientation, metrics: [orientation_acc, ",
      "direction8_acc]}\n")));
  ASSERT_EQ(suite.runs.size(), 2u);
  EXPECT_EQ(suite.runs[1].task, "human_orientation");
  RunSuiteOptions options;
  options.cache_dir = Dir() / "cache";
  options.out_dir = Dir() / "suite";
  const RunSuiteSummary summary = RunSuite(suite, options);
  EXPECT_EQ(summary.models_trained, 1);
  ASSERT_EQ(summary.results.entries.size(), 2u);
  const ResultEntry& entry = summary.results.entries[1];
  EXPECT_EQ(entry.task, "human_orientation");
  EXPECT_TRUE(entry.metrics.contains("orientation_acc"));
  EXPECT_TRUE(entry.metrics.contains("direction8_acc"));
  EXPECT_TRUE(entry.curves.contains("direction8_acc"));
  EXPECT_TRUE(fs::exists(Dir() / "suite" / "leaderboard.md"));
  EXPECT_THAT(BadInputMessage([&] {
                LoadSuite(
                    suite_with("  - {method: mean_pose, task: human_orientation, train: d, "
                               "test: d}\n"));
              }),
              HasSubstr("mean_pose does not predict task 'human_orientation'"));
}

}  // namespace
}  // namespace posebench::benchmarks
