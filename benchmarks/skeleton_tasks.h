// Task skeleton_correction (pose-correction paper, §5.1): a corrected skeleton per frame of a
// skeleton_pairs or human dataset, in the joint prediction format (metrics/prediction_files.h),
// scored against the ground-truth skeleton (GS) by msJE, joint and worst-joint accuracy and the
// regularity of the corrected poses (metrics/skeleton_metrics.h). Used through EvaluateTask /
// ExportGroundTruth (benchmarks/tasks.h); docs/tasks_skeleton.md has the definitions.
#pragma once

#include <filesystem>
#include <span>

#include "benchmarks/tasks.h"
#include "metrics/skeleton_metrics.h"

namespace posebench::benchmarks {

// The anatomical limits a regular skeleton of the canonical 20 joints keeps (the table in
// docs/tasks_skeleton.md), and the options of metrics::ScoreRegularity over that skeleton.
std::span<const metrics::FlexionLimit> CanonicalFlexionLimits();
metrics::RegularityOptions CanonicalRegularityOptions();

// Every dataset frame must have a prediction with every joint: a missing frame or a null joint is
// a bad-input Error naming the file (and line) and the frame.
TaskEvaluation EvaluateSkeletonCorrection(const std::filesystem::path& dataset_dir,
                                          const std::filesystem::path& predictions,
                                          const EvalOptions& options);

// The GS of every frame as a joint prediction file (also human_joints' ground truth).
void ExportJointGroundTruth(const std::filesystem::path& dataset_dir,
                            const std::filesystem::path& out);

}  // namespace posebench::benchmarks
