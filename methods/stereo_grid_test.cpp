#include "methods/stereo_grid.h"

#include <cmath>
#include <iostream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/file.h"
#include "core/progress.h"
#include "core/temp_dir.h"
#include "core/thread_pool.h"
#include "methods/internal/stereo_model_file.h"
#include "methods/stereo_depthcmp.h"
#include "metrics/prediction_files.h"
#include "scenes/generators.h"
#include "scenes/human_dataset.h"

namespace posebench::methods {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// The capsule body at 160x120 seen by a small stereo rig: seconds under AddressSanitizer.
constexpr std::string_view kTinyStereo = R"(kind: human_stereo
seed: 5
frames: 8
body: {model: capsule, kernel_points: 64}
pose: {clips: [bvh_01_01], perturbations_per_pose: 0, min_mean_joint_distance_m: 0.3}
camera: {width: 160, height: 120, distance_min_m: 2.0, distance_max_m: 3.0}
crop: {probability: 0.0}
clutter: {max_boxes: 0}
stereo: {baseline_m: 0.2, num_disparities: 32}
)";

constexpr std::string_view kTinyDepth = R"(kind: human_depth
seed: 1
frames: 2
body: {model: capsule, kernel_points: 64}
pose: {clips: [bvh_01_01], perturbations_per_pose: 0, min_mean_joint_distance_m: 0.3}
camera: {width: 64, height: 48, distance_min_m: 2.0, distance_max_m: 3.0}
output: {correspondences: false}
)";

constexpr std::string_view kTinyParams = R"(num_clusters: 3
kmeans_restarts: 10
pixels_per_image: 40
predict_pixels: 60
stage1_trees: 2
stage1_depth: 6
stage2_trees: 2
stage2_depth: 5
candidate_features: 10
candidate_thresholds: 5
leaf_reservoir: 16
)";

// A dataset of `yaml` with `replace` -> `by`, generated once per test binary when asked for.
fs::path Dataset(std::string_view name, std::string_view yaml, int64_t frames,
                 std::string_view replace = {}, std::string_view by = {}) {
  static const core::ScopedTempDir dir("posebench-stereo-grid-test");
  const fs::path out = dir.path() / name;
  if (!fs::exists(out)) {
    std::string text(yaml);
    if (!replace.empty()) text.replace(text.find(replace), replace.size(), by);
    const scenes::LoadedGenerator loaded = scenes::LoadGeneratorFromText(text, "tiny.yaml");
    scenes::GenerateOptions options;
    options.frames = frames;
    options.progress.mode = core::ProgressMode::kSilent;
    scenes::GenerateDataset(*loaded.generator, out, options);
  }
  return out;
}
fs::path TrainSet() {
  return Dataset("train", kTinyStereo, 8);
}
fs::path TestSet() {
  return Dataset("test", kTinyStereo, 3, "seed: 5", "seed: 6");
}

core::Json Params(const Method& method, std::string extra = {}) {
  return method.ResolveParams(core::ParseYamlConfig(std::string(kTinyParams) + extra, "params"));
}

std::string BadInputMessage(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "accepted";
  return "";
}

TEST(StereoGrid, TrainsAndPredictsTwentyJointsAndAnOrientationPerFrame) {
  const auto method = MakeStereoGridMethod();
  EXPECT_EQ(method->name(), "stereo_grid");
  EXPECT_EQ(method->task(), "human_joints");
  core::ScopedTempDir out;
  core::SetDefaultThreadCount(2);
  const TrainSummary summary = method->Train(TrainSet(), Params(*method), out / "m.model", {});
  EXPECT_EQ(summary.train_frames, 8);
  EXPECT_GT(summary.details.at("stage2_nodes").get<int64_t>(), 3);
  method->Predict(out / "m.model", TestSet(), out / "p.jsonl", "human_joints", {});
  const auto joints = metrics::ReadJointPredictions(out / "p.jsonl");
  ASSERT_EQ(joints.size(), 3u);
  const scenes::HumanDataset test = scenes::HumanDataset::Open(TestSet());
  for (const auto& [frame, p] : joints) {
    ASSERT_EQ(p.joints.rows(), 20);
    ASSERT_TRUE(p.joints.allFinite()) << frame;
    // Votes are offsets from the body's own pixels: every joint lands near the body.
    const scenes::HumanFrame truth =
        test.Read(frame, {.depth = false, .parts = false, .mask = false});
    for (int j = 0; j < 20; ++j)
      EXPECT_LT(
          (p.joints.row(j).transpose() - truth.joints_camera_m[static_cast<size_t>(j)]).norm(), 1.5)
          << frame << " " << j;
  }

  const StereoGridModel model = LoadStereoGridModel(out / "m.model");
  EXPECT_EQ(model.clusters.num_clusters, 3);
  EXPECT_EQ(model.pose.size(), 3u);
  EXPECT_EQ(model.grid_rows, 5);
  EXPECT_EQ(model.grid_cols, 3);
  // The cluster of every training frame comes back from the dataset.
  const std::vector<int> clusters =
      DatasetClusters(model.clusters, scenes::HumanDataset::Open(TrainSet()));
  std::vector<int64_t> sizes(3, 0);
  for (int c : clusters) ++sizes[static_cast<size_t>(c)];
  EXPECT_EQ(sizes, model.clusters.sizes);

  PredictStereoGridOrientation(out / "m.model", TestSet(), out / "o.jsonl");
  OrientationClusters header;
  const auto orientation = ReadOrientationPredictions(out / "o.jsonl", &header);
  ASSERT_EQ(orientation.size(), 3u);
  // The file carries the clusters, so the test frames' true clusters follow from it alone.
  EXPECT_EQ(header.centres, model.clusters.centres);
  EXPECT_EQ(DatasetClusters(header, test).size(), 3u);
  for (const auto& [frame, p] : orientation) {
    ASSERT_EQ(p.cluster_probabilities.size(), 3u);
    double sum = 0.0;
    for (double v : p.cluster_probabilities) sum += v;
    EXPECT_NEAR(sum, 1.0, 1e-4);
    EXPECT_EQ(p.direction, model.clusters.direction[static_cast<size_t>(p.cluster)]);
  }
}

TEST(StereoGrid, ModelAndPredictionsAreIdenticalForOneAndTwoThreads) {
  const auto method = MakeStereoGridMethod();
  core::ScopedTempDir out;
  for (const int threads : {1, 2}) {
    core::SetDefaultThreadCount(threads);
    const std::string t = std::to_string(threads);
    method->Train(TrainSet(), Params(*method), out / (t + ".model"), {});
    method->Predict(out / (t + ".model"), TestSet(), out / (t + ".jsonl"), "human_joints", {});
  }
  EXPECT_EQ(core::ReadFileToString(out / "1.model"), core::ReadFileToString(out / "2.model"));
  EXPECT_EQ(core::ReadFileToString(out / "1.jsonl"), core::ReadFileToString(out / "2.jsonl"));
}

TEST(StereoGrid, GridSearchTriesEveryOddSizeOnValidation) {
  const auto method = MakeStereoGridMethod();
  core::ScopedTempDir out;
  const TrainSummary summary =
      method->Train(TrainSet(), Params(*method, "grid_search_max: 5\n"), out / "m.model", {});
  EXPECT_EQ(summary.details.at("grid_selection").size(), 4u);  // 3x3, 3x5, 5x3, 5x5
  EXPECT_GT(summary.validation_frames, 0);
  const StereoGridModel model = LoadStereoGridModel(out / "m.model");
  EXPECT_EQ(model.grid_rows, summary.details.at("grid_rows").get<int>());
}

TEST(StereoGrid, BadInputsAreRefusedInOneLineNamingTheFileOrKey) {
  const auto method = MakeStereoGridMethod();
  core::ScopedTempDir out;
  const fs::path depth = Dataset("depth", kTinyDepth, 2);
  EXPECT_THAT(BadInputMessage([&] { method->Train(depth, Params(*method), out / "m.model", {}); }),
              HasSubstr("disparity.exr"));
  EXPECT_FALSE(fs::exists(out / "m.model"));
  EXPECT_THAT(BadInputMessage([&] {
                method->Train(TrainSet(), Params(*method, "num_clusters: 30\n"), out / "m.model",
                              {});
              }),
              HasSubstr("num_clusters"));
  EXPECT_THAT(BadInputMessage([&] {
                method->ResolveParams(core::ParseYamlConfig("grid_rows: 4\n", "params"));
              }),
              HasSubstr("grid_rows"));
  EXPECT_THAT(BadInputMessage([&] {
                MakeStereoDepthCmpMethod()->ResolveParams(
                    core::ParseYamlConfig("grid_search_max: 5\n", "params"));
              }),
              HasSubstr("grid_search_max"));
  // Another method's model, a bundle of another version, a damaged bundle.
  core::WriteFileAtomically(out / "other.model", "PBFOREST not ours");
  EXPECT_THAT(BadInputMessage([&] {
                method->Predict(out / "other.model", TestSet(), out / "p.jsonl", "human_joints",
                                {});
              }),
              HasSubstr("other.model"));
  internal::WriteModelBundle(out / "v9.model",
                             {{{"format", "posebench.stereo_grid"}, {"version", 9}}, {}});
  EXPECT_THAT(BadInputMessage([&] { LoadStereoGridModel(out / "v9.model"); }),
              HasSubstr("version 9"));
  internal::WriteModelBundle(out / "parts.model",
                             {{{"format", "posebench.shotton_parts"}, {"version", 1}}, {}});
  EXPECT_THAT(BadInputMessage([&] { LoadStereoGridModel(out / "parts.model"); }),
              HasSubstr("not a stereo_grid model"));
  std::string bytes = core::ReadFileToString(out / "v9.model");
  bytes[12] ^= 1;
  core::WriteFileAtomically(out / "damaged.model", bytes);
  EXPECT_THAT(BadInputMessage([&] { LoadStereoGridModel(out / "damaged.model"); }),
              HasSubstr("damaged.model"));
  // A human_depth dataset to predict on.
  method->Train(TrainSet(), Params(*method), out / "m.model", {});
  EXPECT_THAT(BadInputMessage([&] {
                method->Predict(out / "m.model", depth, out / "p.jsonl", "human_joints", {});
              }),
              HasSubstr("disparity.exr"));
}

TEST(StereoDepthCmp, TrainsAndPredictsTheSameBytesForOneAndTwoThreads) {
  const auto method = MakeStereoDepthCmpMethod();
  EXPECT_EQ(method->name(), "stereo_depthcmp");
  core::ScopedTempDir out;
  const core::Json params =
      Params(*method, "depth_candidate_features: 20\ndepth_candidate_thresholds: 5\n");
  for (const int threads : {1, 2}) {
    core::SetDefaultThreadCount(threads);
    const std::string t = std::to_string(threads);
    method->Train(TrainSet(), params, out / (t + ".model"), {});
    method->Predict(out / (t + ".model"), TestSet(), out / (t + ".jsonl"), "human_joints", {});
  }
  EXPECT_EQ(core::ReadFileToString(out / "1.model"), core::ReadFileToString(out / "2.model"));
  EXPECT_EQ(core::ReadFileToString(out / "1.jsonl"), core::ReadFileToString(out / "2.jsonl"));
  const auto joints = metrics::ReadJointPredictions(out / "1.jsonl");
  ASSERT_EQ(joints.size(), 3u);
  for (const auto& [frame, p] : joints) EXPECT_TRUE(p.joints.allFinite()) << frame;

  const StereoDepthCmpModel model = LoadStereoDepthCmpModel(out / "1.model");
  EXPECT_EQ(model.pose.size(), 3u);
  EXPECT_GT(model.max_offset_px_m, 0.0f);
  PredictStereoDepthCmpOrientation(out / "1.model", TestSet(), out / "o.jsonl");
  EXPECT_EQ(ReadOrientationPredictions(out / "o.jsonl").size(), 3u);
  // Each method refuses the other's model, naming the file.
  EXPECT_THAT(BadInputMessage([&] { LoadStereoGridModel(out / "1.model"); }),
              HasSubstr("not a stereo_grid model"));
  MakeStereoGridMethod()->Train(TrainSet(), Params(*MakeStereoGridMethod()), out / "grid.model",
                                {});
  EXPECT_THAT(BadInputMessage([&] {
                method->Predict(out / "grid.model", TestSet(), out / "p.jsonl", "human_joints", {});
              }),
              HasSubstr("grid.model: not a stereo_depthcmp model"));
}

// The small-scale grid selection and held-out accuracies docs/methods_stereo.md reports (disabled:
// a few minutes under AddressSanitizer):
//   build/ci/bin/posebench_methods_tests --gtest_also_run_disabled_tests
//     --gtest_filter='StereoGrid.DISABLED_SmallScaleGridSelection'
TEST(StereoGrid, DISABLED_SmallScaleGridSelection) {
  const fs::path train = Dataset("selection", kTinyStereo, 240, "frames: 8", "frames: 240");
  const fs::path test = Dataset("selection_test", kTinyStereo, 60, "seed: 5", "seed: 6");
  const auto method = MakeStereoGridMethod();
  core::ScopedTempDir out;
  const core::Json params = method->ResolveParams(core::ParseYamlConfig(
      "num_clusters: 10\ngrid_search_max: 7\npixels_per_image: 100\nstage1_depth: 15\n"
      "stage2_trees: 2\nstage2_depth: 10\nvalidation_fraction: 0.25\n",
      "params"));
  const TrainSummary summary = method->Train(train, params, out / "m.model", {});
  std::cout << summary.details.dump(1) << "\n";
  const StereoGridModel model = LoadStereoGridModel(out / "m.model");
  const scenes::HumanDataset data = scenes::HumanDataset::Open(test);
  const std::vector<int> truth = DatasetClusters(model.clusters, data);
  // Scores a method's held-out joint and orientation files.
  const auto score = [&](std::string_view name, const fs::path& joints_file,
                         const fs::path& orientation_file) {
    const auto orientation = ReadOrientationPredictions(orientation_file);
    const auto joints = metrics::ReadJointPredictions(joints_file);
    int cluster_ok = 0, direction_ok = 0, joints_ok = 0;
    for (const auto& [f, p] : orientation) {
      const scenes::HumanFrame frame =
          data.Read(f, {.depth = false, .parts = false, .mask = false});
      cluster_ok += p.cluster == truth[static_cast<size_t>(f)];
      direction_ok += p.direction == DirectionFromYaw(frame.torso_yaw_deg);
      for (int j = 0; j < 20; ++j)
        joints_ok +=
            (joints.at(f).joints.row(j).transpose() - frame.joints_camera_m[static_cast<size_t>(j)])
                .norm() < 0.1;
    }
    std::cout << name << " held-out frames " << orientation.size() << ": orientation_acc "
              << cluster_ok / 60.0 << ", direction8_acc " << direction_ok / 60.0
              << ", joint_acc@0.10 " << joints_ok / 1200.0 << "\n";
  };
  method->Predict(out / "m.model", test, out / "p.jsonl", "human_joints", {});
  PredictStereoGridOrientation(out / "m.model", test, out / "o.jsonl");
  score("stereo_grid", out / "p.jsonl", out / "o.jsonl");
  // The depth-comparison baseline on the same frames, clusters and settings (its default seed and
  // k-means restarts give the same clusters).
  const auto depthcmp = MakeStereoDepthCmpMethod();
  core::Json depth_params = params;
  depth_params.erase("grid_search_max");
  depthcmp->Train(train, depthcmp->ResolveParams(core::ParseYamlConfig(depth_params.dump(), "p")),
                  out / "d.model", {});
  depthcmp->Predict(out / "d.model", test, out / "dp.jsonl", "human_joints", {});
  PredictStereoDepthCmpOrientation(out / "d.model", test, out / "do.jsonl");
  score("stereo_depthcmp", out / "dp.jsonl", out / "do.jsonl");
}

}  // namespace
}  // namespace posebench::methods
