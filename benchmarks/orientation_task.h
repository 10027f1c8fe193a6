// Task human_orientation (stereo paper "Human Pose Estimation in Stereo Images", §3.3, §4.2): an
// orientation cluster and one of the 8 directions per frame of a human dataset, in the
// orientation JSON lines of methods/stereo_orientation.h, scored by orientation-cluster accuracy
// and 8-direction accuracy with bootstrap intervals. Used through EvaluateTask / ExportGroundTruth
// (benchmarks/tasks.h); docs/tasks_orientation.md has the definitions.
#pragma once

#include <filesystem>

#include "benchmarks/tasks.h"

namespace posebench::benchmarks {

// Datasets of kind human_depth or human_stereo (another kind: a bad-input Error naming the
// dataset). Every dataset frame needs exactly one prediction. orientation_acc compares `cluster`
// with the frame's true cluster, the nearest centre of its joint angles among the clusters of the
// file's header (methods::DatasetClusters); a file whose header has no clusters gets only
// direction8_acc, with details.orientation_acc saying why. direction8_acc compares `direction8`
// with methods::DirectionFromYaw of the frame's torso yaw. Bad input naming the file (and line):
// a frame missing or not in the dataset, a cluster outside the header's clusters, probabilities
// not one per cluster, and whatever methods::ReadOrientationPredictions refuses.
TaskEvaluation EvaluateHumanOrientation(const std::filesystem::path& dataset_dir,
                                        const std::filesystem::path& predictions,
                                        const EvalOptions& options);

// There is no ground truth in this format: the true cluster exists only under a method's
// clusters. Always a bad-input Error naming the task.
[[noreturn]] void ExportOrientationGroundTruth(const std::filesystem::path& dataset_dir);

}  // namespace posebench::benchmarks
