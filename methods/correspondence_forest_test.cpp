#include "methods/correspondence_forest.h"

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
#include "methods/canonical_body.h"
#include "methods/method.h"
#include "metrics/correspondence_metrics.h"
#include "metrics/image_predictions.h"
#include "scenes/dataset_writer.h"
#include "scenes/generators.h"
#include "scenes/human_dataset.h"

namespace posebench::methods {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// The capsule body at 64x48 with a 64-point discretisation: seconds under AddressSanitizer.
constexpr std::string_view kTinyConfig = R"(kind: human_depth
seed: 1
frames: 6
body: {model: capsule, kernel_points: 64, shapes: [3, 7, 12]}
pose: {clips: [bvh_01_01], perturbations_per_pose: 0, min_mean_joint_distance_m: 0.3}
camera: {width: 64, height: 48, distance_min_m: 2.0, distance_max_m: 3.0}
output: {correspondences: true}
)";

constexpr std::string_view kTinyParams = R"(num_trees: 2
max_depth: 6
pixels_per_image: 60
candidate_features: 12
candidate_thresholds: 4
structure_fraction: 0.5
repopulate_pixels_per_image: 150
modes: {reservoir: 30, max_iterations: 20}
)";

void Generate(std::string yaml, const fs::path& out, int64_t frames) {
  const scenes::LoadedGenerator loaded = scenes::LoadGeneratorFromText(yaml, "tiny.yaml");
  scenes::GenerateOptions options;
  options.frames = frames;
  options.progress.mode = core::ProgressMode::kSilent;
  scenes::GenerateDataset(*loaded.generator, out, options);
}

// A dataset of the tiny config with `replace` -> `by` applied, generated once per test binary
// and only when a test asks for it.
fs::path Dataset(std::string_view name, int64_t frames, std::string_view replace = {},
                 std::string_view by = {}) {
  static const core::ScopedTempDir dir("posebench-corr-forest-test");
  const fs::path out = dir.path() / name;
  if (!fs::exists(out)) {
    std::string yaml(kTinyConfig);
    if (!replace.empty()) yaml.replace(yaml.find(replace), replace.size(), by);
    Generate(yaml, out, frames);
  }
  return out;
}
fs::path TrainSet() {
  return Dataset("train", 6);
}
fs::path TestSet() {
  return Dataset("test", 3, "seed: 1", "seed: 2");
}
fs::path NoCorrespondenceSet() {
  return Dataset("no_corr", 2, "correspondences: true", "correspondences: false");
}

core::Json Params(const Method& method) {
  return method.ResolveParams(core::ParseYamlConfig(kTinyParams, "params"));
}

TEST(CorrespondenceForest, ModelBytesAreIdenticalForOneAndTwoThreads) {
  for (const std::string_view name : {"vitruvian_parts", "msig_corr"}) {
    const Method& method = FindMethod(name);
    core::ScopedTempDir out;
    core::SetDefaultThreadCount(1);
    method.Train(TrainSet(), Params(method), out.path() / "one.model", {});
    core::SetDefaultThreadCount(2);
    method.Train(TrainSet(), Params(method), out.path() / "two.model", {});
    EXPECT_EQ(core::ReadFileToString(out.path() / "one.model"),
              core::ReadFileToString(out.path() / "two.model"))
        << name;
  }
}

TEST(CorrespondenceForest, RefusesADatasetWithoutCorrespondences) {
  const Method& method = FindMethod("msig_corr");
  core::ScopedTempDir out;
  try {
    method.Train(NoCorrespondenceSet(), Params(method), out.path() / "m.model", {});
    ADD_FAILURE() << "trained without correspondences";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput);
    EXPECT_THAT(e.what(), HasSubstr("dataset.json"));
    EXPECT_THAT(e.what(), HasSubstr("output.correspondences: true"));
  }
  EXPECT_FALSE(fs::exists(out.path() / "m.model"));
}

TEST(CorrespondenceForest, RefusesAnotherMethodsModelNamingTheFile) {
  const Method& msig = FindMethod("msig_corr");
  core::ScopedTempDir out;
  const fs::path model = out.path() / "msig.model";
  msig.Train(TrainSet(), Params(msig), model, {});
  for (const std::string_view other : {"vitruvian_parts", "shotton_parts"}) {
    try {
      FindMethod(other).Predict(model, TestSet(), out.path() / "p", "human_correspondences", {});
      ADD_FAILURE() << other << " accepted an msig_corr model";
    } catch (const core::Error& e) {
      EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput);
      EXPECT_THAT(e.what(), HasSubstr(model.string())) << other;
    }
  }
}

// Predicts the test set with each method and scores it as `posebench eval --task
// human_correspondences` does (geodesic error of each foreground pixel's discretisation point).
TEST(CorrespondenceForest, BothMethodsPredictScorableCorrespondences) {
  const auto body = CanonicalBody::ForDataset(TestSet());
  const scenes::HumanDataset test = scenes::HumanDataset::Open(TestSet());
  for (const std::string_view name : {"vitruvian_parts", "msig_corr"}) {
    const Method& method = FindMethod(name);
    EXPECT_EQ(method.task(), "human_correspondences");
    core::ScopedTempDir out;
    const fs::path model_path = out.path() / "m.model", predictions = out.path() / "pred";
    const TrainSummary trained = method.Train(TrainSet(), Params(method), model_path, {});
    EXPECT_EQ(trained.train_frames, 6);
    EXPECT_EQ(trained.details["structure_frames"], 3);
    EXPECT_GT(trained.details["repopulation_pixels"].get<int64_t>(),
              trained.details["structure_pixels"].get<int64_t>());
    method.Predict(model_path, TestSet(), predictions, "human_correspondences", {});
    ASSERT_EQ(metrics::OpenPredictionFolder(predictions, metrics::kCorrespondencesFormat,
                                            metrics::kCorrespondencesFormatVersion)
                  .size(),
              3u);

    const CorrespondenceForestModel model = LoadCorrespondenceForestModel(
        model_path,
        name == "msig_corr" ? CorrespondenceObjective::kMsig : CorrespondenceObjective::kParts);
    std::vector<std::vector<float>> errors;
    int64_t predicted = 0;
    for (int64_t f = 0; f < test.frames(); ++f) {
      const scenes::HumanFrame frame = test.Read(f, {.correspondences = true});
      const auto image =
          metrics::ReadCorrespondencePrediction(predictions, f, test.width(), test.height());
      ASSERT_TRUE(image.has_value());
      // The folder holds exactly what the per-frame API predicts.
      for (const PixelCorrespondence& c : PredictFrameCorrespondences(model, frame)) {
        EXPECT_EQ(image->vertex_index(c.x, c.y), c.vertex);
        EXPECT_GT(c.confidence, 0.0f);
        EXPECT_LE(c.confidence, 1.0f);
        EXPECT_LT(c.vertex, body->num_vertices());
        EXPECT_FLOAT_EQ(static_cast<float>(c.point_m.z()), frame.depth_m(c.x, c.y));
        EXPECT_EQ(c.canonical_m, body->rest_mesh().positions[c.vertex]);
        ++predicted;
      }
      std::vector<uint32_t> truth, points;
      for (int y = 0; y < test.height(); ++y)
        for (int x = 0; x < test.width(); ++x) {
          if (frame.region_index(x, y) == scenes::kNoCorrespondence) continue;
          truth.push_back(frame.region_index(x, y));
          const uint32_t v = image->vertex_index(x, y);
          points.push_back(v == metrics::kNoVertexPredicted ? metrics::kNoCorrespondencePoint
                                                            : body->PointOfVertex(v));
        }
      errors.push_back(metrics::CorrespondenceErrors(truth, points, body->table()));
    }
    EXPECT_GT(predicted, 100) << name;

    // human_parts: the part of each predicted vertex, 255 where nothing was predicted.
    const fs::path parts = out.path() / "parts";
    method.Predict(model_path, TestSet(), parts, "human_parts", {});
    int64_t labelled = 0, correct = 0;
    for (int64_t f = 0; f < test.frames(); ++f) {
      const scenes::HumanFrame frame = test.Read(f, {.parts = true, .correspondences = true});
      const auto labels = metrics::ReadPartsPrediction(parts, f, test.width(), test.height());
      ASSERT_TRUE(labels.has_value());
      for (const PixelCorrespondence& c : PredictFrameCorrespondences(model, frame)) {
        EXPECT_EQ((*labels)(c.x, c.y), body->vertex_parts()[c.vertex]);
        ++labelled;
        correct += (*labels)(c.x, c.y) == frame.parts(c.x, c.y) ? 1 : 0;
      }
    }
    // Above chance (1 in 31 parts) even for these tiny trees.
    EXPECT_GT(correct * 20, labelled) << name;
    const std::vector<double> thresholds = {0.1, 0.3, 1.0};
    const std::vector<double> curve = metrics::CorrespondenceCurve(errors, thresholds);
    // Far better than nothing: most pixels land within a metre of the truth.
    EXPECT_GT(curve[2], 0.5) << name;
    EXPECT_LE(curve[0], curve[1]);
  }
}

}  // namespace
}  // namespace posebench::methods
