#include "methods/correspondence_fit.h"

#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/file.h"
#include "core/progress.h"
#include "core/strings.h"
#include "core/temp_dir.h"
#include "core/thread_pool.h"
#include "methods/method.h"
#include "metrics/prediction_files.h"
#include "scenes/dataset_writer.h"
#include "scenes/generators.h"

namespace posebench::methods {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// The capsule body at 64x48: seconds under AddressSanitizer.
constexpr std::string_view kTinyConfig = R"(kind: human_depth
seed: 1
frames: 6
body: {model: capsule, kernel_points: 64, shapes: [3, 7, 12]}
pose: {clips: [bvh_01_01], perturbations_per_pose: 0, min_mean_joint_distance_m: 0.3}
camera: {width: 64, height: 48, distance_min_m: 2.0, distance_max_m: 3.0}
output: {correspondences: true}
)";

constexpr std::string_view kTinyParams =
    "{num_trees: 1, max_depth: 6, pixels_per_image: 60, candidate_features: 12, "
    "candidate_thresholds: 4, structure_fraction: 0.5, repopulate_pixels_per_image: 150, "
    "modes: {reservoir: 30, max_iterations: 20}, icp_iterations: 2, fit_max_iterations: 40";

class CorrespondenceFit : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new core::ScopedTempDir("posebench-corr-fit-test");
    for (const auto& [name, seed, frames] :
         {std::tuple{"train", "seed: 1", 6}, std::tuple{"test", "seed: 2", 3}}) {
      std::string yaml(kTinyConfig);
      yaml.replace(yaml.find("seed: 1"), 7, seed);
      const scenes::LoadedGenerator loaded = scenes::LoadGeneratorFromText(yaml, "tiny.yaml");
      scenes::GenerateOptions options;
      options.frames = frames;
      options.progress.mode = core::ProgressMode::kSilent;
      scenes::GenerateDataset(*loaded.generator, dir_->path() / name, options);
    }
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static fs::path Dir() { return dir_->path(); }
  static core::Json Params(const Method& method, const std::string& extra = "") {
    const core::ConfigNode node =
        core::ParseYamlConfig(core::StrCat(kTinyParams, extra, "}"), "params");
    core::Json params = method.ResolveParams(node);
    node.RejectUnknownKeys();
    return params;
  }
  // Trains `method` with `threads` and predicts the test set; returns the prediction file's text.
  static std::string TrainAndPredict(const Method& method, int threads, const std::string& tag,
                                     const std::string& extra = "") {
    const int before = core::DefaultThreadCount();
    core::SetDefaultThreadCount(threads);
    const fs::path model = Dir() / core::StrCat(method.name(), "-", tag, ".model");
    method.Train(Dir() / "train", Params(method, extra), model, {});
    const fs::path predictions = Dir() / core::StrCat(method.name(), "-", tag, ".jsonl");
    method.Predict(model, Dir() / "test", predictions, "human_joints", {});
    core::SetDefaultThreadCount(before);
    return core::ReadFileToString(predictions);
  }
  static core::ScopedTempDir* dir_;
};
core::ScopedTempDir* CorrespondenceFit::dir_ = nullptr;

TEST_F(CorrespondenceFit, BothMethodsPredictEveryJointDeterministically) {
  for (const char* name : {"vitruvian_parts_fit", "msig_corr_fit"}) {
    const Method& method = FindMethod(name);
    const std::string one = TrainAndPredict(method, 1, "1");
    const std::string two = TrainAndPredict(method, 2, "2");
    EXPECT_EQ(one, two) << name;
    EXPECT_EQ(core::ReadFileToString(Dir() / core::StrCat(name, "-1.model")),
              core::ReadFileToString(Dir() / core::StrCat(name, "-2.model")))
        << name;
    const auto frames = metrics::ReadJointPredictions(Dir() / core::StrCat(name, "-1.jsonl"), 20);
    ASSERT_EQ(frames.size(), 3u) << name;
    for (const auto& [f, frame] : frames) EXPECT_TRUE(frame.joints.allFinite()) << name << f;
  }
}

// A frame that cannot be fitted gets the training set's mean skeleton at its centroid: with
// min_correspondences beyond any frame, exactly mean_pose's prediction.
TEST_F(CorrespondenceFit, UnfittableFramesFallBackToTheMeanSkeleton) {
  const std::string fallback =
      TrainAndPredict(FindMethod("msig_corr_fit"), 2, "fallback", ", min_correspondences: 1000000");
  const Method& mean_pose = FindMethod("mean_pose");
  mean_pose.Train(Dir() / "train", core::Json::object(), Dir() / "mean.model", {});
  mean_pose.Predict(Dir() / "mean.model", Dir() / "test", Dir() / "mean.jsonl", "human_joints", {});
  EXPECT_EQ(fallback, core::ReadFileToString(Dir() / "mean.jsonl"));
}

TEST_F(CorrespondenceFit, RefusesOtherModelsAndBadParams) {
  const Method& fit = FindMethod("msig_corr_fit");
  const Method& corr = FindMethod("msig_corr");
  corr.Train(
      Dir() / "train",
      corr.ResolveParams(core::ParseYamlConfig("{num_trees: 1, max_depth: 4, pixels_per_image: 30, "
                                               "candidate_features: 5, candidate_thresholds: 2}",
                                               "params")),
      Dir() / "corr.model", {});
  try {
    fit.Predict(Dir() / "corr.model", Dir() / "test", Dir() / "x.jsonl", "human_joints", {});
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput);
    EXPECT_THAT(e.what(), HasSubstr("corr.model: not a msig_corr_fit model"));
  }
  EXPECT_THROW(Params(fit, ", icp_iterations: -1"), core::Error);
  EXPECT_THROW(Params(fit, ", min_correspondences: 10"), core::Error);
  EXPECT_FALSE(fs::exists(Dir() / "x.jsonl"));
}

}  // namespace
}  // namespace posebench::methods
