// Tasks skeleton_correction and human_joints on the two kinds of dataset with ground-truth
// skeletons (a tiny human_depth and a tiny skeleton_pairs dataset): analytic scores, the
// regularity of the ground truth, and the bad inputs that must be refused.
#include "benchmarks/skeleton_tasks.h"

#include <cmath>
#include <functional>
#include <map>
#include <numbers>

#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "benchmarks/results.h"
#include "bodymodels/skeleton.h"
#include "core/error.h"
#include "core/file.h"
#include "core/json.h"
#include "core/temp_dir.h"
#include "metrics/prediction_files.h"
#include "scenes/dataset_writer.h"
#include "scenes/generators.h"
#include "scenes/skeleton_pairs.h"

namespace posebench::benchmarks {
namespace {

namespace fs = std::filesystem;
using bodymodels::Index;
using bodymodels::Joint;
using ::testing::HasSubstr;
using Frames = std::map<int64_t, metrics::JointPredictionFrame>;

// The capsule body at 64x48, as the CLI tests use: seconds under the sanitizers.
constexpr const char* kHumanConfig = R"(kind: human_depth
seed: 21
frames: 6
body: {model: capsule, kernel_points: 64, shapes: [3, 7, 12]}
pose: {clips: [bvh_01_01], perturbations_per_pose: 0, min_mean_joint_distance_m: 0.3}
camera: {width: 64, height: 48, distance_min_m: 2.0, distance_max_m: 3.0}
output: {correspondences: false}
)";

// As scenes/skeleton_pairs_test.cpp's, with all three clips.
constexpr const char* kPairsConfig = R"(kind: skeleton_pairs
seed: 5
frames: 12
camera: {width: 64, height: 48}
motion: {clips: [bvh_01_01, bvh_01_03, bvh_boxing_toes], frame_stride: 20, sequence_frames: 3}
body: {shapes: [0, 7, 14]}
output: {write_depth: false}
)";

std::string BadInputMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return {};
}

class SkeletonTasks : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    temp_ = new core::ScopedTempDir("posebench-skeleton-tasks");
    for (const auto& [name, yaml] : {std::pair{"human", kHumanConfig}, {"pairs", kPairsConfig}}) {
      auto loaded = scenes::LoadGeneratorFromText(yaml, std::string(name) + ".yaml");
      scenes::GenerateOptions options;
      options.frames = loaded.frames;
      options.progress.mode = core::ProgressMode::kSilent;
      scenes::GenerateDataset(*loaded.generator, Dir() / name, options);
    }
  }
  static void TearDownTestSuite() {
    delete temp_;
    temp_ = nullptr;
  }
  static fs::path Dir() { return temp_->path(); }

  // The exported ground truth of a dataset.
  static Frames GroundTruth(const std::string& dataset) {
    const fs::path out = Dir() / (dataset + "_gt.jsonl");
    ExportGroundTruth("skeleton_correction", Dir() / dataset, out);
    return metrics::ReadJointPredictions(out);
  }
  static fs::path Write(const std::string& name, const Frames& frames) {
    metrics::WriteJointPredictions(Dir() / name, frames);
    return Dir() / name;
  }
  static TaskEvaluation Evaluate(const std::string& task, const std::string& dataset,
                                 const fs::path& predictions) {
    EvalOptions options;
    options.bootstrap.num_resamples = 50;
    return EvaluateTask(task, Dir() / dataset, predictions, options);
  }

  static core::ScopedTempDir* temp_;
};
core::ScopedTempDir* SkeletonTasks::temp_ = nullptr;

TEST_F(SkeletonTasks, TheGroundTruthOfBothKindsIsRegular) {
  for (const std::string dataset : {"human", "pairs"}) {
    std::vector<metrics::JointSet> gt;
    for (const auto& [frame, entry] : GroundTruth(dataset)) gt.push_back(entry.joints);
    ASSERT_FALSE(gt.empty());
    const metrics::RegularitySummary summary =
        metrics::ScoreRegularity(gt, gt, CanonicalRegularityOptions());
    EXPECT_GE(summary.regularity.value, 0.99) << dataset;
    for (size_t l = 0; l < summary.violations_per_limit.size(); ++l)
      EXPECT_EQ(summary.violations_per_limit[l], 0.0)
          << dataset << ": " << CanonicalFlexionLimits()[l].name;
  }
}

TEST_F(SkeletonTasks, TheGroundTruthScoresZeroErrorAndFullRegularity) {
  for (const std::string dataset : {"human", "pairs"}) {
    const TaskEvaluation e =
        Evaluate("skeleton_correction", dataset, Write(dataset + "_p.jsonl", GroundTruth(dataset)));
    EXPECT_EQ(e.task, "skeleton_correction");
    EXPECT_EQ(e.missing_frames, 0);
    EXPECT_EQ(e.metrics.at("msJE").value, 0.0) << dataset;
    EXPECT_EQ(e.metrics.at("joint_acc@0.10").value, 1.0);
    EXPECT_EQ(e.metrics.at("worst_joint_acc@0.10").value, 1.0);
    EXPECT_EQ(e.metrics.at("regularity").value, 1.0);
    EXPECT_EQ(e.metrics.at("bone_length_error").value, 0.0);
    EXPECT_EQ(e.metrics.at("angle_violation_fraction").value, 0.0);
    std::vector<std::string> names;
    for (const auto& [name, estimate] : e.metrics) names.push_back(name);
    EXPECT_THAT(names,
                ::testing::UnorderedElementsAreArray(TaskMetricNames("skeleton_correction")));
    EXPECT_EQ(e.curves.at("per_joint_error_m").y.size(), 20u);
    EXPECT_EQ(e.curves.at("worst_joint").y.back(), 1.0);
    EXPECT_TRUE(e.details.at("angle_limits").contains("elbow_left"));
  }
}

TEST_F(SkeletonTasks, ACentimetreOnEveryJointIsAnMsJEOfTwentyCentimetres) {
  Frames shifted = GroundTruth("pairs");
  for (auto& [frame, entry] : shifted) entry.joints.col(1).array() += 0.01;
  const TaskEvaluation e = Evaluate("skeleton_correction", "pairs", Write("cm.jsonl", shifted));
  EXPECT_NEAR(e.metrics.at("msJE").value, 0.20, 1e-9);
  EXPECT_NEAR(e.metrics.at("msJE").ci_low, 0.20, 1e-9);
  EXPECT_NEAR(e.metrics.at("msJE").ci_high, 0.20, 1e-9);
  // A translation keeps every bone and angle.
  EXPECT_EQ(e.metrics.at("regularity").value, 1.0);
  for (const double y : e.curves.at("per_joint_error_m").y) EXPECT_NEAR(y, 0.01, 1e-9);
}

TEST_F(SkeletonTasks, AForearmFoldedPastTheElbowLimitIsFlagged) {
  Frames bent = GroundTruth("pairs");
  const auto frames = static_cast<double>(bent.size());
  metrics::JointSet& s = bent.at(1).joints;
  const Eigen::Vector3d shoulder = s.row(Index(Joint::kShoulderLeft)).transpose();
  const Eigen::Vector3d elbow = s.row(Index(Joint::kElbowLeft)).transpose();
  const Eigen::Vector3d wrist = s.row(Index(Joint::kWristLeft)).transpose();
  const Eigen::Vector3d upper = (elbow - shoulder).normalized();
  // The forearm turned back along the upper arm, 10 degrees off it: a flexion of 170 degrees.
  const Eigen::Vector3d axis = upper.unitOrthogonal();
  const Eigen::Vector3d forearm =
      -(Eigen::AngleAxisd(10.0 * std::numbers::pi / 180.0, axis) * upper) * (wrist - elbow).norm();
  const Eigen::Vector3d hand_offset = s.row(Index(Joint::kHandLeft)).transpose() - wrist;
  s.row(Index(Joint::kWristLeft)) = (elbow + forearm).transpose();
  s.row(Index(Joint::kHandLeft)) = (elbow + forearm + hand_offset).transpose();
  EXPECT_NEAR(metrics::FlexionAngleDeg(shoulder, elbow, elbow + forearm), 170.0, 1e-9);

  const TaskEvaluation e = Evaluate("skeleton_correction", "pairs", Write("bent.jsonl", bent));
  EXPECT_DOUBLE_EQ(e.metrics.at("regularity").value, (frames - 1) / frames);
  EXPECT_NEAR(e.metrics.at("bone_length_error").value, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(e.metrics.at("angle_violation_fraction").value,
                   1.0 / (frames * static_cast<double>(CanonicalFlexionLimits().size())));
  EXPECT_DOUBLE_EQ(
      e.details.at("angle_limits").at("elbow_left").at("violated_fraction").get<double>(),
      1.0 / frames);
  EXPECT_EQ(e.details.at("angle_limits").at("elbow_right").at("violated_fraction"), 0.0);
}

TEST_F(SkeletonTasks, TheEstimatedSkeletonsScoreTheSameUnderBothTasks) {
  const scenes::SkeletonPairsDataset data = scenes::SkeletonPairsDataset::Open(Dir() / "pairs");
  Frames estimates;
  double msje = 0.0;
  for (int64_t f = 0; f < data.frames(); ++f) {
    const scenes::SkeletonPair pair = data.Read(f);
    metrics::JointSet& set = estimates[f].joints;
    set.resize(20, 3);
    for (int j = 0; j < 20; ++j) {
      set.row(j) = pair.estimate_camera_m[static_cast<size_t>(j)].transpose();
      msje += (pair.estimate_camera_m[static_cast<size_t>(j)] -
               pair.gt_camera_m[static_cast<size_t>(j)])
                  .norm();
    }
  }
  msje /= static_cast<double>(data.frames());
  const fs::path file = Write("es.jsonl", estimates);
  const TaskEvaluation correction = Evaluate("skeleton_correction", "pairs", file);
  const TaskEvaluation joints = Evaluate("human_joints", "pairs", file);
  EXPECT_NEAR(correction.metrics.at("msJE").value, msje, 1e-9);
  EXPECT_EQ(joints.metrics.at("msJE").value, correction.metrics.at("msJE").value);
  EXPECT_EQ(joints.metrics.at("joint_acc@0.10").value,
            correction.metrics.at("joint_acc@0.10").value);
  EXPECT_GT(joints.metrics.at("msJE").value, 0.0);
  // The simulator shrinks limbs by 6% with noise: its skeletons are not all regular.
  EXPECT_LT(correction.metrics.at("regularity").value, 1.0);
  EXPECT_GT(correction.metrics.at("bone_length_error").value, 0.0);
}

TEST_F(SkeletonTasks, HumanJointsScoresSkeletonPairsAndTheMsigNineteenJoints) {
  Frames gt = GroundTruth("pairs");
  const TaskEvaluation perfect = Evaluate("human_joints", "pairs", Write("hj.jsonl", gt));
  EXPECT_EQ(perfect.metrics.at("worst_joint_acc@0.10").value, 1.0);
  EXPECT_EQ(perfect.metrics.at("mAP@0.10").value, 1.0);
  EXPECT_EQ(perfect.metrics.at("worst_joint_acc19@0.10").value, 1.0);
  // Half a metre off on Spine only: every frame misses under all 20 joints, none under the 19.
  for (auto& [frame, entry] : gt) entry.joints(Index(Joint::kSpine), 0) += 0.5;
  const TaskEvaluation spine = Evaluate("human_joints", "pairs", Write("spine.jsonl", gt));
  EXPECT_EQ(spine.metrics.at("worst_joint_acc@0.10").value, 0.0);
  EXPECT_EQ(spine.metrics.at("worst_joint_acc@0.20").value, 0.0);
  EXPECT_EQ(spine.metrics.at("worst_joint_acc19@0.10").value, 1.0);
  EXPECT_EQ(spine.metrics.at("worst_joint_acc19@0.20").value, 1.0);
  EXPECT_EQ(spine.curves.at("worst_joint19").y.front(), 1.0);
  EXPECT_EQ(spine.curves.at("worst_joint").y.back(), 0.0);
}

TEST_F(SkeletonTasks, IncompletePredictionsAreRefusedNamingTheFileAndFrame) {
  Frames gt = GroundTruth("human");
  Frames missing = gt;
  missing.erase(3);
  const fs::path missing_file = Write("missing.jsonl", missing);
  EXPECT_THAT(BadInputMessage([&] { Evaluate("skeleton_correction", "human", missing_file); }),
              HasSubstr("missing.jsonl: frame 3 has no prediction"));
  // human_joints scores a missing frame as missed instead.
  EXPECT_EQ(Evaluate("human_joints", "human", missing_file).missing_frames, 1);

  Frames null_joint = gt;
  null_joint.at(2).joints.row(Index(Joint::kWristRight)).setConstant(std::nan(""));
  const fs::path null_file = Write("null.jsonl", null_joint);
  EXPECT_THAT(BadInputMessage([&] { Evaluate("skeleton_correction", "human", null_file); }),
              HasSubstr("null.jsonl:3: frame 2: joint 10 (WristRight) is null"));

  Frames extra = gt;
  extra[99] = gt.at(0);
  EXPECT_THAT(BadInputMessage(
                  [&] { Evaluate("skeleton_correction", "human", Write("extra.jsonl", extra)); }),
              HasSubstr("extra.jsonl:7: frame 99 is not in the dataset"));
}

TEST_F(SkeletonTasks, ASkeletonPairsDatasetWithoutItsGroundTruthIsRefused) {
  const fs::path copy = Dir() / "pairs_no_gs";
  fs::copy(Dir() / "pairs", copy, fs::copy_options::recursive);
  core::Json frame = core::ReadJsonFile(copy / "frames/000004.json");
  frame.erase("gt_camera_m");
  core::WriteJsonFile(copy / "frames/000004.json", frame);
  const fs::path gt = Write("pairs_gt.jsonl", GroundTruth("pairs"));
  EvalOptions options;
  options.bootstrap.num_resamples = 10;
  const std::string message =
      BadInputMessage([&] { EvaluateTask("skeleton_correction", copy, gt, options); });
  EXPECT_THAT(message, HasSubstr("frames/000004.json"));
  EXPECT_THAT(message, HasSubstr("gt_camera_m"));
}

TEST(DirectionOf, KnowsTheSkeletonCorrectionMetrics) {
  EXPECT_EQ(DirectionOf("regularity"), MetricDirection::kHigherIsBetter);
  EXPECT_EQ(DirectionOf("bone_length_error"), MetricDirection::kLowerIsBetter);
  EXPECT_EQ(DirectionOf("angle_violation_fraction"), MetricDirection::kLowerIsBetter);
  EXPECT_EQ(DirectionOf("worst_joint_acc19@0.10"), MetricDirection::kHigherIsBetter);
}

}  // namespace
}  // namespace posebench::benchmarks
