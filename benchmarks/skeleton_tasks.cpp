#include "benchmarks/skeleton_tasks.h"

#include <array>
#include <limits>

#include "benchmarks/internal/joint_ground_truth.h"
#include "bodymodels/skeleton.h"
#include "core/error.h"
#include "core/strings.h"
#include "metrics/prediction_files.h"

namespace posebench::benchmarks {
namespace {

constexpr int kJoints = bodymodels::kNumJoints;
using bodymodels::Index;
using bodymodels::Joint;

// Flexion limits over the canonical skeleton (docs/tasks_skeleton.md has the table and why).
// Elbows and knees fold to at most 165 degrees (clinical ranges are about 150 and 140 degrees
// measured on the limb's axes; between joint centres the generated ground truth reaches 160.5); a
// knee bends forwards by at most 15 degrees, judged about the hip axis HipRight -> HipLeft (a
// straight leg leaves the sense undefined, hence the margin; the ground truth reaches 8.2). The
// neck, the spine, the shoulder girdle and the ankles keep to ranges wider than the ground
// truth's, so that only a broken skeleton leaves them: a head folded onto the chest, a shoulder
// on the spine's line, a foot along the shin.
constexpr std::array<metrics::FlexionLimit, 10> kLimits = {{
    {"elbow_left", Index(Joint::kShoulderLeft), Index(Joint::kElbowLeft), Index(Joint::kWristLeft),
     0.0, 165.0},
    {"elbow_right", Index(Joint::kShoulderRight), Index(Joint::kElbowRight),
     Index(Joint::kWristRight), 0.0, 165.0},
    {"knee_left", Index(Joint::kHipLeft), Index(Joint::kKneeLeft), Index(Joint::kAnkleLeft), 0.0,
     165.0, Index(Joint::kHipRight), Index(Joint::kHipLeft), 15.0},
    {"knee_right", Index(Joint::kHipRight), Index(Joint::kKneeRight), Index(Joint::kAnkleRight),
     0.0, 165.0, Index(Joint::kHipRight), Index(Joint::kHipLeft), 15.0},
    {"neck", Index(Joint::kSpine), Index(Joint::kShoulderCenter), Index(Joint::kHead), 0.0, 60.0},
    {"spine", Index(Joint::kHipCenter), Index(Joint::kSpine), Index(Joint::kShoulderCenter), 0.0,
     90.0},
    {"shoulder_left", Index(Joint::kSpine), Index(Joint::kShoulderCenter),
     Index(Joint::kShoulderLeft), 20.0, 160.0},
    {"shoulder_right", Index(Joint::kSpine), Index(Joint::kShoulderCenter),
     Index(Joint::kShoulderRight), 20.0, 160.0},
    {"ankle_left", Index(Joint::kKneeLeft), Index(Joint::kAnkleLeft), Index(Joint::kFootLeft), 20.0,
     160.0},
    {"ankle_right", Index(Joint::kKneeRight), Index(Joint::kAnkleRight), Index(Joint::kFootRight),
     20.0, 160.0},
}};

std::array<int, kJoints> Parents() {
  std::array<int, kJoints> parents{};
  for (int j = 0; j < kJoints; ++j) parents[static_cast<size_t>(j)] = bodymodels::JointParent(j);
  return parents;
}

// The prediction of every dataset frame, complete: skeleton_correction scores corrected
// skeletons, and a skeleton with a joint missing is no skeleton.
std::vector<metrics::JointSet> ReadCompletePredictions(const std::filesystem::path& predictions,
                                                       int64_t frames) {
  const std::map<int64_t, metrics::JointPredictionFrame> file =
      metrics::ReadJointPredictions(predictions, kJoints);
  std::vector<metrics::JointSet> predicted(static_cast<size_t>(frames));
  for (const auto& [frame, entry] : file) {
    if (frame < 0 || frame >= frames)
      throw core::Error::BadInput(
          internal::FrameWhere(predictions, frame),
          core::StrCat("frame ", frame, " is not in the dataset (frames 0..", frames - 1, ")"));
    for (int j = 0; j < kJoints; ++j)
      if (!entry.joints.row(j).allFinite())
        throw core::Error::BadInput(
            internal::FrameWhere(predictions, frame),
            core::StrCat("frame ", frame, ": joint ", j, " (", bodymodels::JointName(j),
                         ") is null; skeleton_correction needs every joint"));
    predicted[static_cast<size_t>(frame)] = entry.joints;
  }
  for (int64_t f = 0; f < frames; ++f)
    if (!file.contains(f))
      throw core::Error::BadInput(
          predictions.string(),
          core::StrCat("frame ", f, " has no prediction (", file.size(), " of ", frames,
                       " dataset frames present); skeleton_correction scores every frame"));
  return predicted;
}

}  // namespace

std::span<const metrics::FlexionLimit> CanonicalFlexionLimits() {
  return kLimits;
}

metrics::RegularityOptions CanonicalRegularityOptions() {
  static const std::array<int, kJoints> parents = Parents();
  metrics::RegularityOptions options;
  options.parents = parents;
  options.limits = kLimits;
  return options;
}

TaskEvaluation EvaluateSkeletonCorrection(const std::filesystem::path& dataset_dir,
                                          const std::filesystem::path& predictions,
                                          const EvalOptions& options) {
  const internal::JointGroundTruth gt = internal::ReadJointGroundTruth(dataset_dir);
  const auto frames = static_cast<int64_t>(gt.joints.size());
  const std::vector<metrics::JointSet> predicted = ReadCompletePredictions(predictions, frames);

  TaskEvaluation evaluation;
  evaluation.task = "skeleton_correction";
  evaluation.frames = frames;
  const Eigen::MatrixXd errors = metrics::JointErrors(gt.joints, predicted, predictions.string());
  const metrics::BootstrapOptions& b = options.bootstrap;
  auto& m = evaluation.metrics;
  m["msJE"] = metrics::MeanSumJointError(errors, b);
  m["joint_acc@0.10"] = metrics::JointAccuracy(errors, 0.10, b);
  m["worst_joint_acc@0.10"] = metrics::WorstJointAccuracy(errors, 0.10, b);
  const metrics::RegularitySummary regularity =
      metrics::ScoreRegularity(gt.joints, predicted, CanonicalRegularityOptions(), b);
  m["regularity"] = regularity.regularity;
  m["bone_length_error"] = regularity.bone_length_error;
  m["angle_violation_fraction"] = regularity.angle_violation_fraction;

  Curve worst;
  worst.x_label = "D (m)";
  worst.y_label = "fraction of frames with worst joint error <= D";
  worst.x = metrics::Thresholds(0.0, 0.30, 0.01);
  worst.y = metrics::WorstJointCurve(errors, worst.x);
  evaluation.curves["worst_joint"] = std::move(worst);
  evaluation.curves["per_joint_error_m"] =
      internal::PerJointCurve("mean error (m)", metrics::PerJointMeanError(errors));

  core::Json per_limit = core::Json::object();
  for (size_t l = 0; l < kLimits.size(); ++l) {
    const metrics::FlexionLimit& limit = kLimits[l];
    per_limit[std::string(limit.name)] = {
        {"min_deg", limit.min_deg},
        {"max_deg", limit.max_deg},
        {"violated_fraction", regularity.violations_per_limit[l]}};
  }
  evaluation.details["angle_limits"] = std::move(per_limit);
  evaluation.details["bone_length_tolerance"] = CanonicalRegularityOptions().bone_length_tolerance;
  return evaluation;
}

void ExportJointGroundTruth(const std::filesystem::path& dataset_dir,
                            const std::filesystem::path& out) {
  const internal::JointGroundTruth gt = internal::ReadJointGroundTruth(dataset_dir);
  std::map<int64_t, metrics::JointPredictionFrame> file;
  for (size_t f = 0; f < gt.joints.size(); ++f) file[static_cast<int64_t>(f)].joints = gt.joints[f];
  metrics::WriteJointPredictions(out, file);
}

}  // namespace posebench::benchmarks
