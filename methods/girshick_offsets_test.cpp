#include "methods/girshick_offsets.h"

#include <cmath>
#include <functional>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/file.h"
#include "core/progress.h"
#include "core/rng.h"
#include "core/temp_dir.h"
#include "core/thread_pool.h"
#include "methods/internal/stereo_model_file.h"
#include "methods/internal/stereo_pipeline.h"
#include "metrics/prediction_files.h"
#include "scenes/generators.h"
#include "scenes/human_dataset.h"

namespace posebench::methods {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// The capsule body in small images: seconds under AddressSanitizer.
constexpr std::string_view kTinyDepth = R"(kind: human_depth
seed: 3
frames: 6
body: {model: capsule, kernel_points: 64}
pose: {clips: [bvh_01_01], perturbations_per_pose: 0, min_mean_joint_distance_m: 0.3}
camera: {width: 80, height: 60, distance_min_m: 2.0, distance_max_m: 3.0}
output: {correspondences: false}
)";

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

constexpr std::string_view kTinyParams = R"(num_trees: 2
max_depth: 6
pixels_per_image: 60
candidate_features: 20
candidate_thresholds: 5
leaf_reservoir: 16
predict_pixels: 80
)";

// A dataset of `yaml` (its seed replaced by `seed`), generated once per test binary.
fs::path Dataset(std::string_view name, std::string_view yaml, int64_t frames,
                 std::string_view seed = {}) {
  static const core::ScopedTempDir dir("posebench-girshick-offsets-test");
  const fs::path out = dir.path() / name;
  if (!fs::exists(out)) {
    std::string text(yaml);
    if (!seed.empty()) {
      const size_t at = text.find("seed: ");
      text.replace(at, text.find('\n', at) - at, seed);
    }
    const scenes::LoadedGenerator loaded = scenes::LoadGeneratorFromText(text, "tiny.yaml");
    scenes::GenerateOptions options;
    options.frames = frames;
    options.progress.mode = core::ProgressMode::kSilent;
    scenes::GenerateDataset(*loaded.generator, out, options);
  }
  return out;
}

core::Json Params(const Method& method, std::string extra = {}) {
  return ResolveParamsFromText(method, std::string(kTinyParams) + extra, "params");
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

// Trains on `train`, predicts `test` and checks every frame's 20 joints lie near the body.
void TrainPredictAndCheck(const fs::path& train, const fs::path& test, const fs::path& out) {
  const Method& method = FindMethod("girshick_offsets");
  const TrainSummary summary = method.Train(train, Params(method), out / "m.model", {});
  EXPECT_GT(summary.details.at("forest_nodes").get<int64_t>(), 3);
  method.Predict(out / "m.model", test, out / "p.jsonl", "human_joints", {});
  const auto joints = metrics::ReadJointPredictions(out / "p.jsonl");
  const scenes::HumanDataset data = scenes::HumanDataset::Open(test);
  ASSERT_EQ(static_cast<int64_t>(joints.size()), data.frames());
  for (const auto& [frame, p] : joints) {
    ASSERT_EQ(p.joints.rows(), 20);
    ASSERT_TRUE(p.joints.allFinite()) << frame;
    const scenes::HumanFrame truth =
        data.Read(frame, {.depth = false, .parts = false, .mask = false});
    for (int j = 0; j < 20; ++j)
      EXPECT_LT(
          (p.joints.row(j).transpose() - truth.joints_camera_m[static_cast<size_t>(j)]).norm(), 1.5)
          << frame << " " << j;
  }
}

TEST(GirshickOffsets, IsRegisteredForHumanJoints) {
  const Method& method = FindMethod("girshick_offsets");
  EXPECT_EQ(method.task(), "human_joints");
  const GirshickOffsetsOptions defaults =
      GirshickOffsetsOptionsFromJson(method.ResolveParams(core::ParseYamlConfig("{}", "p")), "p");
  EXPECT_EQ(defaults.leaf_modes, 2);
  EXPECT_EQ(defaults.VoteLimits()[7], defaults.vote_max_offset_m);
}

TEST(GirshickOffsets, TrainsAndPredictsOnRenderedDepth) {
  core::SetDefaultThreadCount(2);
  core::ScopedTempDir out;
  TrainPredictAndCheck(Dataset("depth_train", kTinyDepth, 6),
                       Dataset("depth_test", kTinyDepth, 2, "seed: 4"), out.path());
  const GirshickOffsetsModel model = LoadGirshickOffsetsModel(out / "m.model");
  EXPECT_EQ(model.forest.trees.size(), 2u);
  EXPECT_EQ(model.forest.leaf_size, 4 * 20 * 2);
}

TEST(GirshickOffsets, TrainsAndPredictsOnStereoDepth) {
  core::SetDefaultThreadCount(2);
  core::ScopedTempDir out;
  TrainPredictAndCheck(Dataset("stereo_train", kTinyStereo, 8),
                       Dataset("stereo_test", kTinyStereo, 2, "seed: 6"), out.path());
}

TEST(GirshickOffsets, ModelAndPredictionsDoNotDependOnThreadCount) {
  const Method& method = FindMethod("girshick_offsets");
  const fs::path train = Dataset("depth_train", kTinyDepth, 6);
  const fs::path test = Dataset("depth_test", kTinyDepth, 2, "seed: 4");
  core::ScopedTempDir out;
  std::string models[2], predictions[2];
  for (int threads = 1; threads <= 2; ++threads) {
    core::SetDefaultThreadCount(threads);
    const fs::path model = out / ("m" + std::to_string(threads));
    const fs::path predicted = out / ("p" + std::to_string(threads));
    method.Train(train, Params(method), model, {});
    method.Predict(model, test, predicted, "human_joints", {});
    models[threads - 1] = core::ReadFileToString(model);
    predictions[threads - 1] = core::ReadFileToString(predicted);
  }
  EXPECT_EQ(models[0], models[1]);
  EXPECT_EQ(predictions[0], predictions[1]);
}

TEST(GirshickOffsets, VoteLengthThresholdDropsLongModes) {
  const Method& method = FindMethod("girshick_offsets");
  core::SetDefaultThreadCount(2);
  core::ScopedTempDir out;
  // No leaf mode is a millimetre long: every joint is missing, NaN without the fallback and the
  // translated mean skeleton with it.
  method.Train(Dataset("depth_train", kTinyDepth, 6),
               Params(method, "vote_max_offset_m: 0.001\nfill_missing_joints: false\n"),
               out / "m.model", {});
  const fs::path test = Dataset("depth_test", kTinyDepth, 2, "seed: 4");
  method.Predict(out / "m.model", test, out / "p.jsonl", "human_joints", {});
  for (const auto& [frame, p] : metrics::ReadJointPredictions(out / "p.jsonl"))
    EXPECT_FALSE(p.joints.array().isFinite().any()) << frame;
  method.Train(Dataset("depth_train", kTinyDepth, 6), Params(method, "vote_max_offset_m: 0.001\n"),
               out / "f.model", {});
  method.Predict(out / "f.model", test, out / "f.jsonl", "human_joints", {});
  for (const auto& [frame, p] : metrics::ReadJointPredictions(out / "f.jsonl"))
    EXPECT_TRUE(p.joints.allFinite()) << frame;
}

TEST(GirshickOffsets, TwoModeLeavesFindBothClustersOfOffsets) {
  // Joint 0's offsets sit in two tight clusters of 6 and 4 samples; every other joint's at one.
  std::vector<float> offsets(10 * internal::kOffsetSize, 0.5f);
  for (int s = 0; s < 10; ++s) {
    const float x = s < 6 ? 0.1f : -0.3f;
    offsets[static_cast<size_t>(s) * internal::kOffsetSize] = x + 0.001f * static_cast<float>(s);
  }
  const internal::JointModesLeaf leaf(offsets, 0.05, 64, 2);
  ASSERT_EQ(leaf.leaf_size(), 4 * 20 * 2);
  std::vector<uint32_t> samples(10);
  for (uint32_t s = 0; s < 10; ++s) samples[s] = s;
  core::Rng rng = core::Rng::ForItem(1, core::RngStream::kTest, 0);
  std::vector<float> out(static_cast<size_t>(leaf.leaf_size()));
  leaf.Fit(samples, rng, out.data());
  EXPECT_FLOAT_EQ(out[0], 6.0f);
  EXPECT_NEAR(out[1], 0.1025, 1e-3);
  EXPECT_FLOAT_EQ(out[4], 4.0f);
  EXPECT_NEAR(out[5], -0.2925, 1e-3);
  // One cluster: one mode with every sample, the second empty.
  EXPECT_FLOAT_EQ(out[8], 10.0f);
  EXPECT_NEAR(out[9], 0.5, 1e-4);
  EXPECT_FLOAT_EQ(out[12], 0.0f);
}

TEST(GirshickOffsets, RefusesBadParamsNamingTheKey) {
  const Method& method = FindMethod("girshick_offsets");
  EXPECT_THAT(BadInputMessage([&] { Params(method, "no_such_key: 1\n"); }),
              HasSubstr("no_such_key"));
  EXPECT_THAT(BadInputMessage([&] { Params(method, "leaf_modes: 3\n"); }), HasSubstr("leaf_modes"));
  EXPECT_THAT(BadInputMessage([&] { Params(method, "vote_max_offsets_m: [0.5, 0.5]\n"); }),
              HasSubstr("vote_max_offsets_m"));
  EXPECT_THAT(BadInputMessage([&] {
                GirshickOffsetsOptionsFromJson(core::Json{{"num_trees", 0}}, "girshick params");
              }),
              HasSubstr("num_trees"));
}

TEST(GirshickOffsets, RefusesAnotherMethodsModelOrVersionNamingTheFile) {
  core::ScopedTempDir out;
  internal::ModelBundle other;
  other.header = {{"format", "posebench.stereo_grid"}, {"version", 1}};
  internal::WriteModelBundle(out / "other.model", other);
  EXPECT_THAT(BadInputMessage([&] { LoadGirshickOffsetsModel(out / "other.model"); }),
              HasSubstr((out / "other.model").string()));
  internal::ModelBundle future;
  future.header = {{"format", "posebench.girshick_offsets"},
                   {"version", kGirshickOffsetsModelVersion + 1}};
  internal::WriteModelBundle(out / "future.model", future);
  EXPECT_THAT(BadInputMessage([&] { LoadGirshickOffsetsModel(out / "future.model"); }),
              HasSubstr("version"));
  core::WriteFileAtomically(out / "junk.model", "not a model");
  EXPECT_THAT(BadInputMessage([&] { LoadGirshickOffsetsModel(out / "junk.model"); }),
              HasSubstr((out / "junk.model").string()));
  const Method& method = FindMethod("girshick_offsets");
  EXPECT_THAT(BadInputMessage([&] {
                // The model is read before the dataset, which need not exist.
                method.Predict(out / "other.model", out / "no_dataset", out / "p.jsonl",
                               "human_joints", {});
              }),
              HasSubstr("other.model"));
}

}  // namespace
}  // namespace posebench::methods
