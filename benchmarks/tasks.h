// Scoring predictions of a dataset under a task, and exporting the task's ground truth in the
// prediction format, so that any method — ours or an external one — is scored the same way
// (`posebench eval`, `posebench export-gt`, the suites).
//
// Task human_joints (datasets of kind human_depth, human_stereo or skeleton_pairs): joint
// prediction files (metrics/prediction_files.h, docs/formats.md), scored with worst-joint accuracy
// over all 20 joints and over the MSIG paper's 19 (MSIG / Taylor), accuracy within 10 cm (stereo
// paper), AP per joint and mAP at 0.1 m (Shotton 2011) and msJE (pose-correction paper), every one
// with a bootstrap 95% interval over frames. Task skeleton_correction: benchmarks/skeleton_tasks.h;
// task human_orientation: benchmarks/orientation_task.h.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "benchmarks/results.h"
#include "metrics/joint_metrics.h"
#include "metrics/statistics.h"

namespace posebench::benchmarks {

struct EvalOptions {
  metrics::BootstrapOptions bootstrap;
};

struct TaskEvaluation {
  std::string task;
  int64_t frames = 0;
  int64_t missing_frames = 0;  // Dataset frames absent from the prediction file (scored as missed).
  std::map<std::string, metrics::Estimate> metrics;
  std::map<std::string, Curve> curves;
  core::Json details = core::Json::object();  // Task-specific extras (the confusion matrix).
};

// The tasks eval and export-gt know, in documentation order.
const std::vector<std::string>& Tasks();
// The metric names a task reports (a bad-input Error for an unknown task).
const std::vector<std::string>& TaskMetricNames(std::string_view task);
// The one metric that ranks a task's methods in the results index: joint_acc@0.10, part_acc,
// corr_acc@0.05, msJE, orientation_acc (a bad-input Error for an unknown task).
const std::string& TaskHeadlineMetric(std::string_view task);

// Scores `predictions` against the ground truth of `dataset_dir`. Bad prediction files are refused
// with a bad-input Error naming the file and line.
TaskEvaluation EvaluateTask(std::string_view task, const std::filesystem::path& dataset_dir,
                            const std::filesystem::path& predictions,
                            const EvalOptions& options = {});

// Writes the ground truth of `dataset_dir` in the task's prediction format, atomically
// (human_orientation has none: a bad-input Error).
void ExportGroundTruth(std::string_view task, const std::filesystem::path& dataset_dir,
                       const std::filesystem::path& out);

// The joint metrics of human_joints from errors and proposals already in memory (frames x 20).
TaskEvaluation EvaluateJoints(std::span<const metrics::JointSet> ground_truth,
                              const metrics::VisibilityMask& visible,
                              std::span<const metrics::JointSet> predicted,
                              std::span<const metrics::JointProposal> proposals,
                              const EvalOptions& options);

core::Json TaskEvaluationToJson(const TaskEvaluation& evaluation);

}  // namespace posebench::benchmarks
