#include "benchmarks/tasks.h"

#include <cmath>
#include <limits>

#include "benchmarks/image_tasks.h"
#include "benchmarks/internal/joint_ground_truth.h"
#include "benchmarks/orientation_task.h"
#include "benchmarks/skeleton_tasks.h"
#include "bodymodels/skeleton.h"
#include "core/error.h"
#include "core/json.h"
#include "core/strings.h"
#include "metrics/prediction_files.h"

namespace posebench::benchmarks {
namespace {

constexpr int kJoints = bodymodels::kNumJoints;

TaskEvaluation EvaluateHumanJoints(const std::filesystem::path& dataset_dir,
                                   const std::filesystem::path& predictions,
                                   const EvalOptions& options) {
  const internal::JointGroundTruth gt = internal::ReadJointGroundTruth(dataset_dir);
  const auto frames = static_cast<int64_t>(gt.joints.size());
  const std::map<int64_t, metrics::JointPredictionFrame> file =
      metrics::ReadJointPredictions(predictions, kJoints);
  std::vector<metrics::JointSet> predicted(
      static_cast<size_t>(frames),
      metrics::JointSet::Constant(kJoints, 3, std::numeric_limits<double>::quiet_NaN()));
  std::vector<metrics::JointProposal> proposals;
  for (const auto& [frame, entry] : file) {
    if (frame < 0 || frame >= frames)
      throw core::Error::BadInput(
          internal::FrameWhere(predictions, frame),
          core::StrCat("frame ", frame, " is not in the dataset (frames 0..", frames - 1, ")"));
    predicted[static_cast<size_t>(frame)] = entry.joints;
    if (!entry.proposals.empty()) {
      for (metrics::JointProposal p : entry.proposals) {
        p.frame = frame;
        proposals.push_back(p);
      }
    } else {
      for (int j = 0; j < kJoints; ++j) {
        const Eigen::Vector3d p = entry.joints.row(j).transpose();
        if (p.allFinite()) proposals.push_back({frame, j, p, 1.0});
      }
    }
  }
  TaskEvaluation evaluation = EvaluateJoints(gt.joints, gt.visible, predicted, proposals, options);
  evaluation.missing_frames = frames - static_cast<int64_t>(file.size());
  return evaluation;
}

// The columns of the MSIG paper's 19 evaluation joints.
Eigen::MatrixXd MsigJointErrors(const Eigen::MatrixXd& errors) {
  const std::span<const int> joints = bodymodels::MsigEvaluationJoints().joints;
  if (errors.cols() == 0) return errors;  // No frames.
  Eigen::MatrixXd out(errors.rows(), static_cast<Eigen::Index>(joints.size()));
  for (size_t k = 0; k < joints.size(); ++k)
    out.col(static_cast<Eigen::Index>(k)) = errors.col(joints[k]);
  return out;
}

void RequireTask(std::string_view task) {
  for (const std::string& t : Tasks())
    if (t == task) return;
  throw core::Error::BadInput(
      "--task",
      core::StrCat("unknown task '", task, "' (known: ", core::StrJoin(Tasks(), ", "), ")"));
}

core::Json EstimateJson(const metrics::Estimate& e) {
  const auto number = [](double v) {
    return std::isfinite(v) ? core::Json(v) : core::Json(nullptr);
  };
  return {{"value", number(e.value)}, {"ci_low", number(e.ci_low)}, {"ci_high", number(e.ci_high)}};
}

}  // namespace

const std::vector<std::string>& Tasks() {
  static const std::vector<std::string> tasks = {"human_joints", "human_parts",
                                                 "human_correspondences", "skeleton_correction",
                                                 "human_orientation"};
  return tasks;
}

const std::vector<std::string>& TaskMetricNames(std::string_view task) {
  static const std::map<std::string, std::vector<std::string>, std::less<>> names = {
      {"human_joints",
       {"worst_joint_acc@0.10", "worst_joint_acc@0.20", "joint_acc@0.10", "mAP@0.10", "msJE",
        "worst_joint_acc19@0.10", "worst_joint_acc19@0.20"}},
      {"human_parts", {"part_acc", "part_mean_class_acc"}},
      {"human_correspondences",
       {"corr_acc@0.05", "corr_acc@0.10", "corr_acc@0.15", "corr_acc_mean", "corr_mean_error_m"}},
      {"skeleton_correction",
       {"msJE", "joint_acc@0.10", "worst_joint_acc@0.10", "regularity", "bone_length_error",
        "angle_violation_fraction"}},
      {"human_orientation", {"orientation_acc", "direction8_acc"}}};
  RequireTask(task);
  return names.find(task)->second;
}

TaskEvaluation EvaluateJoints(std::span<const metrics::JointSet> ground_truth,
                              const metrics::VisibilityMask& visible,
                              std::span<const metrics::JointSet> predicted,
                              std::span<const metrics::JointProposal> proposals,
                              const EvalOptions& options) {
  TaskEvaluation evaluation;
  evaluation.task = "human_joints";
  evaluation.frames = static_cast<int64_t>(ground_truth.size());
  const Eigen::MatrixXd errors = metrics::JointErrors(ground_truth, predicted);
  const metrics::BootstrapOptions& b = options.bootstrap;
  auto& m = evaluation.metrics;
  m["worst_joint_acc@0.10"] = metrics::WorstJointAccuracy(errors, 0.10, b);
  m["worst_joint_acc@0.20"] = metrics::WorstJointAccuracy(errors, 0.20, b);
  m["joint_acc@0.10"] = metrics::JointAccuracy(errors, 0.10, b);
  m["mAP@0.10"] = metrics::MeanAveragePrecision(ground_truth, visible, proposals, 0.10, b);
  m["msJE"] = metrics::MeanSumJointError(errors, b);
  // The MSIG paper's 19 evaluation joints (§5: every canonical joint but Spine).
  const Eigen::MatrixXd errors19 = MsigJointErrors(errors);
  m["worst_joint_acc19@0.10"] = metrics::WorstJointAccuracy(errors19, 0.10, b);
  m["worst_joint_acc19@0.20"] = metrics::WorstJointAccuracy(errors19, 0.20, b);

  Curve worst;
  worst.x_label = "D (m)";
  worst.y_label = "fraction of frames with worst joint error <= D";
  worst.x = metrics::Thresholds(0.0, 0.30, 0.01);
  worst.y = metrics::WorstJointCurve(errors, worst.x);
  Curve worst19 = worst;
  worst19.y_label = "fraction of frames with worst error over the 19 MSIG joints <= D";
  worst19.y = metrics::WorstJointCurve(errors19, worst19.x);
  evaluation.curves["worst_joint"] = std::move(worst);
  evaluation.curves["worst_joint19"] = std::move(worst19);
  evaluation.curves["joint_acc@0.10"] =
      internal::PerJointCurve("accuracy within 0.10 m", metrics::PerJointAccuracy(errors, 0.10));
  evaluation.curves["AP@0.10"] = internal::PerJointCurve(
      "average precision at 0.10 m",
      metrics::AveragePrecisionPerJoint(ground_truth, visible, proposals, 0.10));
  evaluation.curves["median_error_m"] =
      internal::PerJointCurve("median error (m)", metrics::PerJointMedianError(errors));
  return evaluation;
}

const std::string& TaskHeadlineMetric(std::string_view task) {
  static const std::map<std::string, std::string, std::less<>> headline = {
      {"human_joints", "joint_acc@0.10"},
      {"human_parts", "part_acc"},
      {"human_correspondences", "corr_acc@0.05"},
      {"skeleton_correction", "msJE"},
      {"human_orientation", "orientation_acc"}};
  RequireTask(task);
  return headline.find(task)->second;
}

TaskEvaluation EvaluateTask(std::string_view task, const std::filesystem::path& dataset_dir,
                            const std::filesystem::path& predictions, const EvalOptions& options) {
  RequireTask(task);
  if (task == "human_parts") return EvaluateHumanParts(dataset_dir, predictions, options);
  if (task == "human_correspondences")
    return EvaluateHumanCorrespondences(dataset_dir, predictions, options);
  if (task == "skeleton_correction")
    return EvaluateSkeletonCorrection(dataset_dir, predictions, options);
  if (task == "human_orientation")
    return EvaluateHumanOrientation(dataset_dir, predictions, options);
  return EvaluateHumanJoints(dataset_dir, predictions, options);
}

void ExportGroundTruth(std::string_view task, const std::filesystem::path& dataset_dir,
                       const std::filesystem::path& out) {
  RequireTask(task);
  if (task == "human_parts") return ExportHumanParts(dataset_dir, out);
  if (task == "human_correspondences") return ExportHumanCorrespondences(dataset_dir, out);
  if (task == "human_orientation") ExportOrientationGroundTruth(dataset_dir);
  // human_joints and skeleton_correction share the format and the ground truth.
  ExportJointGroundTruth(dataset_dir, out);
}

core::Json TaskEvaluationToJson(const TaskEvaluation& evaluation) {
  core::Json metrics = core::Json::object();
  for (const auto& [name, estimate] : evaluation.metrics) metrics[name] = EstimateJson(estimate);
  core::Json curves = core::Json::object();
  for (const auto& [name, curve] : evaluation.curves) curves[name] = CurveToJson(curve);
  return {{"task", evaluation.task},
          {"frames", evaluation.frames},
          {"missing_frames", evaluation.missing_frames},
          {"metrics", metrics},
          {"curves", curves},
          {"details", evaluation.details}};
}

}  // namespace posebench::benchmarks
