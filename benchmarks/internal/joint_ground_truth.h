// The ground-truth skeletons the joint tasks (human_joints, skeleton_correction) score against,
// read from a human dataset (human_depth, human_stereo: joints_camera_m) or a skeleton_pairs
// dataset (the GS in the camera frame, the frame its ES and every joint prediction file use).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "benchmarks/results.h"
#include "metrics/joint_metrics.h"

namespace posebench::benchmarks::internal {

struct JointGroundTruth {
  std::vector<metrics::JointSet> joints;  // frames x 20, camera-frame metres.
  metrics::VisibilityMask visible;        // frames x 20.
};

// Dispatches on the dataset's kind; any other kind is a bad-input Error naming the dataset.
// Visibility: a human dataset's joint_visible flags (all visible when absent), the negation of a
// skeleton pair's occluded flags.
JointGroundTruth ReadJointGroundTruth(const std::filesystem::path& dataset_dir);

// 1-based line of `path` whose JSON object has "frame": frame (0 if none), for error messages.
int64_t LineOfFrame(const std::filesystem::path& path, int64_t frame);

// "<path>:<line>" of the frame's line, or "<path>" when the file has no such line.
std::string FrameWhere(const std::filesystem::path& path, int64_t frame);

// A curve over the 20 canonical joints, x the joint index and x_names the joint names.
Curve PerJointCurve(std::string y_label, std::vector<double> values);

}  // namespace posebench::benchmarks::internal
