#include "benchmarks/tasks.h"

#include <cmath>
#include <fstream>
#include <limits>

#include "benchmarks/image_tasks.h"
#include "bodymodels/skeleton.h"
#include "core/error.h"
#include "core/json.h"
#include "core/strings.h"
#include "core/thread_pool.h"
#include "metrics/prediction_files.h"
#include "scenes/human_dataset.h"

namespace posebench::benchmarks {
namespace {

constexpr int kJoints = bodymodels::kNumJoints;

// 1-based line of `path` whose JSON object has "frame": frame (0 if none), for error messages.
int64_t LineOfFrame(const std::filesystem::path& path, int64_t frame) {
  std::ifstream in(path);
  int64_t line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    const core::Json json = core::Json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (json.is_object() && json.contains("frame") && json["frame"].is_number_integer() &&
        json["frame"].get<int64_t>() == frame)
      return line_number;
  }
  return 0;
}

std::vector<std::string> JointNames() {
  std::vector<std::string> names;
  for (int j = 0; j < kJoints; ++j) names.emplace_back(bodymodels::JointName(j));
  return names;
}

Curve PerJointCurve(std::string y_label, std::vector<double> values) {
  Curve curve;
  curve.x_label = "joint";
  curve.y_label = std::move(y_label);
  for (int j = 0; j < static_cast<int>(values.size()); ++j) curve.x.push_back(j);
  curve.y = std::move(values);
  curve.x_names = JointNames();
  return curve;
}

struct HumanGroundTruth {
  std::vector<metrics::JointSet> joints;
  metrics::VisibilityMask visible;
};

HumanGroundTruth ReadHumanGroundTruth(const std::filesystem::path& dataset_dir) {
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
  const int64_t frames = data.frames();
  HumanGroundTruth gt;
  gt.joints.resize(static_cast<size_t>(frames));
  gt.visible.resize(frames, kJoints);
  core::ParallelFor(0, frames, 8, [&](int64_t b, int64_t e) {
    for (int64_t f = b; f < e; ++f) {
      const scenes::HumanFrame frame =
          data.Read(f, {.depth = false, .parts = false, .mask = false});
      if (frame.joints_camera_m.size() != static_cast<size_t>(kJoints))
        throw core::Error::BadInput(dataset_dir.string(),
                                    core::StrCat("frame ", f, " has ", frame.joints_camera_m.size(),
                                                 " joints, expected ", kJoints));
      metrics::JointSet& set = gt.joints[static_cast<size_t>(f)];
      set.resize(kJoints, 3);
      for (int j = 0; j < kJoints; ++j) {
        set.row(j) = frame.joints_camera_m[static_cast<size_t>(j)].transpose();
        gt.visible(f, j) = frame.joint_visible.size() == static_cast<size_t>(kJoints)
                               ? frame.joint_visible[static_cast<size_t>(j)] != 0
                               : true;
      }
    }
  });
  return gt;
}

TaskEvaluation EvaluateHumanJoints(const std::filesystem::path& dataset_dir,
                                   const std::filesystem::path& predictions,
                                   const EvalOptions& options) {
  const HumanGroundTruth gt = ReadHumanGroundTruth(dataset_dir);
  const auto frames = static_cast<int64_t>(gt.joints.size());
  const std::map<int64_t, metrics::JointPredictionFrame> file =
      metrics::ReadJointPredictions(predictions, kJoints);
  std::vector<metrics::JointSet> predicted(
      static_cast<size_t>(frames),
      metrics::JointSet::Constant(kJoints, 3, std::numeric_limits<double>::quiet_NaN()));
  std::vector<metrics::JointProposal> proposals;
  for (const auto& [frame, entry] : file) {
    if (frame < 0 || frame >= frames) {
      const int64_t line = LineOfFrame(predictions, frame);
      throw core::Error::BadInput(
          line > 0 ? core::StrCat(predictions.string(), ":", line) : predictions.string(),
          core::StrCat("frame ", frame, " is not in the dataset (frames 0..", frames - 1, ")"));
    }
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

void ExportHumanJoints(const std::filesystem::path& dataset_dir, const std::filesystem::path& out) {
  const HumanGroundTruth gt = ReadHumanGroundTruth(dataset_dir);
  std::map<int64_t, metrics::JointPredictionFrame> file;
  for (size_t f = 0; f < gt.joints.size(); ++f) file[static_cast<int64_t>(f)].joints = gt.joints[f];
  metrics::WriteJointPredictions(out, file);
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
                                                 "human_correspondences"};
  return tasks;
}

const std::vector<std::string>& TaskMetricNames(std::string_view task) {
  static const std::map<std::string, std::vector<std::string>, std::less<>> names = {
      {"human_joints",
       {"worst_joint_acc@0.10", "worst_joint_acc@0.20", "joint_acc@0.10", "mAP@0.10", "msJE"}},
      {"human_parts", {"part_acc", "part_mean_class_acc"}},
      {"human_correspondences",
       {"corr_acc@0.05", "corr_acc@0.10", "corr_acc@0.15", "corr_acc_mean", "corr_mean_error_m"}}};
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

  Curve worst;
  worst.x_label = "D (m)";
  worst.y_label = "fraction of frames with worst joint error <= D";
  worst.x = metrics::Thresholds(0.0, 0.30, 0.01);
  worst.y = metrics::WorstJointCurve(errors, worst.x);
  evaluation.curves["worst_joint"] = std::move(worst);
  evaluation.curves["joint_acc@0.10"] =
      PerJointCurve("accuracy within 0.10 m", metrics::PerJointAccuracy(errors, 0.10));
  evaluation.curves["AP@0.10"] =
      PerJointCurve("average precision at 0.10 m",
                    metrics::AveragePrecisionPerJoint(ground_truth, visible, proposals, 0.10));
  evaluation.curves["median_error_m"] =
      PerJointCurve("median error (m)", metrics::PerJointMedianError(errors));
  return evaluation;
}

TaskEvaluation EvaluateTask(std::string_view task, const std::filesystem::path& dataset_dir,
                            const std::filesystem::path& predictions, const EvalOptions& options) {
  RequireTask(task);
  if (task == "human_parts") return EvaluateHumanParts(dataset_dir, predictions, options);
  if (task == "human_correspondences")
    return EvaluateHumanCorrespondences(dataset_dir, predictions, options);
  return EvaluateHumanJoints(dataset_dir, predictions, options);
}

void ExportGroundTruth(std::string_view task, const std::filesystem::path& dataset_dir,
                       const std::filesystem::path& out) {
  RequireTask(task);
  if (task == "human_parts") return ExportHumanParts(dataset_dir, out);
  if (task == "human_correspondences") return ExportHumanCorrespondences(dataset_dir, out);
  ExportHumanJoints(dataset_dir, out);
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
