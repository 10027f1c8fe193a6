#include "methods/correction_methods.h"

#include <cmath>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/file.h"
#include "core/strings.h"
#include "core/thread_pool.h"
#include "forest/model_file.h"
#include "methods/internal/correction_pairs.h"
#include "methods/internal/correction_test_data.h"
#include "methods/pose_correction.h"
#include "metrics/prediction_files.h"
#include "scenes/skeleton_pairs.h"

namespace posebench::methods {
namespace {

namespace fs = std::filesystem;
using internal::CorrectionTestData;
using ::testing::HasSubstr;

constexpr std::string_view kSmallForest =
    "{num_trees: 6, max_depth: 5, min_samples_leaf: 2, candidate_features: 10, "
    "candidate_thresholds: 4, max_outer_iterations: 4";

core::Json Params(const Method& method, const std::string& extra = "") {
  const std::string yaml =
      method.name() == "ksys_nn"
          ? std::string("{}")
          : core::StrCat(kSmallForest, method.name() == "vmf_correction" ? ", clusters: 2" : "",
                         extra, "}");
  return ResolveParamsFromText(method, yaml, "params");
}

fs::path Dir() {
  return CorrectionTestData::Get().dir();
}

// Trains `method` on the training set with its estimates and predicts the test set from
// `test_estimates`; returns the prediction file's text.
std::string TrainAndPredict(const Method& method, int threads, const std::string& tag,
                            const std::string& extra = "", fs::path train_estimates = {},
                            fs::path test_estimates = {}) {
  const CorrectionTestData& data = CorrectionTestData::Get();
  if (train_estimates.empty()) train_estimates = data.train_estimates();
  if (test_estimates.empty()) test_estimates = data.test_estimates();
  const int before = core::DefaultThreadCount();
  core::SetDefaultThreadCount(threads);
  const fs::path model = Dir() / core::StrCat(method.name(), "-", tag, ".model");
  method.Train(data.train(), Params(method, extra), model, {{"estimates", train_estimates}});
  const fs::path predictions = Dir() / core::StrCat(method.name(), "-", tag, ".jsonl");
  method.Predict(model, data.test(), predictions, "skeleton_correction",
                 {{"estimates", test_estimates}});
  core::SetDefaultThreadCount(before);
  return core::ReadFileToString(predictions);
}

// The GS of `dataset` plus `offset` on every joint, as an estimates file.
fs::path OffsetEstimates(const fs::path& dataset, const Eigen::Vector3d& offset,
                         const std::string& name) {
  const scenes::SkeletonPairsDataset pairs = scenes::SkeletonPairsDataset::Open(dataset);
  std::map<int64_t, metrics::JointPredictionFrame> file;
  for (int64_t f = 0; f < pairs.frames(); ++f) {
    const scenes::SkeletonPair pair = pairs.Read(f);
    metrics::JointSet& joints = file[f].joints;
    joints.resize(20, 3);
    for (int j = 0; j < 20; ++j)
      joints.row(j) = (pair.gt_camera_m[static_cast<size_t>(j)] + offset).transpose();
  }
  const fs::path path = Dir() / name;
  metrics::WriteJointPredictions(path, file);
  return path;
}

TEST(CorrectionMethods, EveryMethodCorrectsEveryFrameDeterministically) {
  for (const char* name : {"ksys_nn", "rfr_correction", "vmf_correction", "gdpm_correction"}) {
    const Method& method = FindMethod(name);
    EXPECT_EQ(method.task(), "skeleton_correction");
    EXPECT_TRUE(method.HasTask("human_joints"));
    const std::string one = TrainAndPredict(method, 1, "1");
    const std::string two = TrainAndPredict(method, 2, "2");
    EXPECT_EQ(one, two) << name;
    EXPECT_EQ(core::ReadFileToString(Dir() / core::StrCat(name, "-1.model")),
              core::ReadFileToString(Dir() / core::StrCat(name, "-2.model")))
        << name;
    const auto frames = metrics::ReadJointPredictions(Dir() / core::StrCat(name, "-1.jsonl"), 20);
    ASSERT_EQ(frames.size(), 8u) << name;
    for (const auto& [f, frame] : frames) EXPECT_TRUE(frame.joints.allFinite()) << name << f;
    EXPECT_NE(one, core::ReadFileToString(CorrectionTestData::Get().test_estimates())) << name;
  }
}

TEST(CorrectionMethods, VmfWithoutItsPriorIsTheRegression) {
  EXPECT_EQ(TrainAndPredict(FindMethod("vmf_correction"), 2, "lambda0", ", lambda: 0"),
            TrainAndPredict(FindMethod("rfr_correction"), 2, "lambda0"));
}

// ES = GS + a constant offset on every frame: every tree votes the same bias, and rfr_correction
// removes it to well within sigma.
TEST(CorrectionMethods, RegressionRemovesAConstantOffset) {
  const CorrectionTestData& data = CorrectionTestData::Get();
  const Eigen::Vector3d offset(0.03, -0.05, 0.08);
  const fs::path train_es = OffsetEstimates(data.train(), offset, "offset_train.jsonl");
  const fs::path test_es = OffsetEstimates(data.test(), offset, "offset_test.jsonl");
  TrainAndPredict(FindMethod("rfr_correction"), 2, "offset", "", train_es, test_es);
  const auto corrected = metrics::ReadJointPredictions(Dir() / "rfr_correction-offset.jsonl", 20);
  const scenes::SkeletonPairsDataset pairs = scenes::SkeletonPairsDataset::Open(data.test());
  ASSERT_EQ(corrected.size(), 8u);
  for (const auto& [f, frame] : corrected) {
    const scenes::SkeletonPair pair = pairs.Read(f);
    for (int j = 0; j < 20; ++j)
      EXPECT_LT((frame.joints.row(j).transpose() - pair.gt_camera_m[static_cast<size_t>(j)]).norm(),
                0.01)
          << f << " " << j;
  }
}

// A frame missing from the input gets no line; a frame whose ES has a null joint is passed
// through unchanged (and skipped in training); every other frame is corrected as before.
TEST(CorrectionMethods, MissingAndNonFiniteEstimatesAreDocumentedPassThroughs) {
  const CorrectionTestData& data = CorrectionTestData::Get();
  auto es = metrics::ReadJointPredictions(data.test_estimates(), 20);
  const metrics::JointPredictionFrame frame5 = es.at(5);
  es.erase(2);
  es.at(5).joints.row(7).setConstant(std::numeric_limits<double>::quiet_NaN());
  metrics::WriteJointPredictions(Dir() / "holes_test.jsonl", es);
  auto train_es = metrics::ReadJointPredictions(data.train_estimates(), 20);
  train_es.at(0).joints.row(3).setConstant(std::numeric_limits<double>::quiet_NaN());
  train_es.erase(1);
  metrics::WriteJointPredictions(Dir() / "holes_train.jsonl", train_es);

  for (const char* name : {"ksys_nn", "vmf_correction"}) {
    const Method& method = FindMethod(name);
    const fs::path model = Dir() / core::StrCat(name, "-holes.model");
    const TrainSummary summary = method.Train(data.train(), Params(method), model,
                                              {{"estimates", Dir() / "holes_train.jsonl"}});
    EXPECT_EQ(summary.train_frames, 22) << name;
    EXPECT_EQ(summary.details.at("skipped_missing_estimate"), 1) << name;
    EXPECT_EQ(summary.details.at("skipped_nonfinite_estimate"), 1) << name;
    method.Predict(model, data.test(), Dir() / "holes_full.jsonl", "skeleton_correction",
                   {{"estimates", data.test_estimates()}});
    method.Predict(model, data.test(), Dir() / "holes.jsonl", "skeleton_correction",
                   {{"estimates", Dir() / "holes_test.jsonl"}});
    const auto full = metrics::ReadJointPredictions(Dir() / "holes_full.jsonl", 20);
    const auto holes = metrics::ReadJointPredictions(Dir() / "holes.jsonl", 20);
    ASSERT_EQ(holes.size(), 7u) << name;
    EXPECT_FALSE(holes.contains(2)) << name;
    for (const auto& [f, frame] : holes) {
      if (f == 5) {
        for (int j = 0; j < 20; ++j) {
          if (j == 7)
            EXPECT_TRUE(frame.joints.row(j).array().isNaN().all()) << name;
          else
            EXPECT_EQ(frame.joints.row(j), frame5.joints.row(j)) << name << " " << j;
        }
      } else {
        EXPECT_EQ(frame.joints, full.at(f).joints) << name << " " << f;
      }
    }
  }
}

// On human_depth datasets the GS is the frame's joints_camera_m.
TEST(CorrectionMethods, TrainOnHumanDepthGroundTruth) {
  const fs::path dir = Dir() / "human_depth";
  const scenes::LoadedGenerator loaded = scenes::LoadGeneratorFromText(
      "kind: human_depth\nseed: 1\nframes: 4\nbody: {model: capsule, kernel_points: 64, shapes: "
      "[3]}\npose: {clips: [bvh_01_01], perturbations_per_pose: 0}\ncamera: {width: 64, height: "
      "48}\n",
      "tiny_depth.yaml");
  scenes::GenerateOptions options;
  options.frames = 4;
  options.progress.mode = core::ProgressMode::kSilent;
  scenes::GenerateDataset(*loaded.generator, dir, options);
  const std::vector<CorrectionSkeleton> gs = internal::ReadGroundTruthSkeletons(dir);
  ASSERT_EQ(gs.size(), 4u);
  std::map<int64_t, metrics::JointPredictionFrame> file;
  for (size_t f = 0; f < gs.size(); ++f)
    file[static_cast<int64_t>(f)].joints = gs[f].rowwise() + Eigen::RowVector3d(0.0, 0.04, -0.03);
  metrics::WriteJointPredictions(Dir() / "depth_es.jsonl", file);
  const Method& rfr = FindMethod("rfr_correction");
  const InputFiles inputs = {{"estimates", Dir() / "depth_es.jsonl"}};
  rfr.Train(dir, Params(rfr), Dir() / "depth.model", inputs);
  rfr.Predict(Dir() / "depth.model", dir, Dir() / "depth.jsonl", "human_joints", inputs);
  const auto corrected = metrics::ReadJointPredictions(Dir() / "depth.jsonl", 20);
  ASSERT_EQ(corrected.size(), 4u);
  for (const auto& [f, frame] : corrected)
    EXPECT_LT((frame.joints - gs[static_cast<size_t>(f)]).rowwise().norm().maxCoeff(), 0.01) << f;
}

TEST(CorrectionMethods, RefusesAnotherMethodsModelNamingTheFile) {
  const CorrectionTestData& data = CorrectionTestData::Get();
  const Method& rfr = FindMethod("rfr_correction");
  const Method& vmf = FindMethod("vmf_correction");
  const Method& ksys = FindMethod("ksys_nn");
  rfr.Train(data.train(), Params(rfr), Dir() / "refuse_rfr.model",
            {{"estimates", data.train_estimates()}});
  ksys.Train(data.train(), Params(ksys), Dir() / "refuse_ksys.model",
             {{"estimates", data.train_estimates()}});
  const InputFiles inputs = {{"estimates", data.test_estimates()}};
  auto message = [&](const Method& method, const fs::path& model) {
    try {
      method.Predict(model, data.test(), Dir() / "refused.jsonl", "skeleton_correction", inputs);
    } catch (const core::Error& e) {
      EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput);
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message(vmf, Dir() / "refuse_rfr.model"),
              HasSubstr("refuse_rfr.model: not a vmf_correction model (it holds "
                        "posebench.rfr_correction)"));
  EXPECT_THAT(message(rfr, Dir() / "refuse_ksys.model"), HasSubstr("refuse_ksys.model"));
  EXPECT_THAT(message(ksys, Dir() / "refuse_rfr.model"),
              HasSubstr("refuse_rfr.model: is a posebench forest model, not a ksys_nn model"));
  EXPECT_FALSE(fs::exists(Dir() / "refused.jsonl"));
  // Training needs the input.
  EXPECT_THROW(rfr.Train(data.train(), Params(rfr), Dir() / "no_input.model", {}), core::Error);
  EXPECT_THROW(Params(rfr, ", lambda: 1"), core::Error);  // rfr_correction has no lambda.
  EXPECT_THROW(Params(vmf, ", sigma_m: 0"), core::Error);
}

// A model written by another version of the method (here: its metadata's version rewritten) is
// refused naming the file and both versions, for the forest models and ksys_nn's JSON.
TEST(CorrectionMethods, RefusesAModelOfAnotherVersion) {
  const CorrectionTestData& data = CorrectionTestData::Get();
  const Method& rfr = FindMethod("rfr_correction");
  const Method& ksys = FindMethod("ksys_nn");
  rfr.Train(data.train(), Params(rfr), Dir() / "old_rfr.model",
            {{"estimates", data.train_estimates()}});
  ksys.Train(data.train(), Params(ksys), Dir() / "old_ksys.model",
             {{"estimates", data.train_estimates()}});
  forest::RawModel raw = forest::ReadRawModel(Dir() / "old_rfr.model");
  core::Json meta = core::ParseJson(raw.metadata, "metadata");
  meta["version"] = kPoseCorrectionModelVersion - 1;
  raw.metadata = meta.dump();
  forest::WriteRawModel(Dir() / "old_rfr.model", raw);
  core::Json ksys_model = core::ParseJson(core::ReadFileToString(Dir() / "old_ksys.model"), "k");
  ksys_model["version"] = 0;
  core::WriteFileAtomically(Dir() / "old_ksys.model", ksys_model.dump());
  const InputFiles inputs = {{"estimates", data.test_estimates()}};
  auto message = [&](const Method& method, const fs::path& model) {
    try {
      method.Predict(model, data.test(), Dir() / "old.jsonl", "skeleton_correction", inputs);
    } catch (const core::Error& e) {
      EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput);
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message(rfr, Dir() / "old_rfr.model"),
              HasSubstr(core::StrCat("old_rfr.model: rfr_correction model version ",
                                     kPoseCorrectionModelVersion - 1, ", expected ",
                                     kPoseCorrectionModelVersion)));
  EXPECT_THAT(message(ksys, Dir() / "old_ksys.model"),
              HasSubstr("old_ksys.model: ksys_nn model version 0, expected "));
  EXPECT_FALSE(fs::exists(Dir() / "old.jsonl"));
}

}  // namespace
}  // namespace posebench::methods
