// The `mean_pose` baseline: every frame gets the training set's mean skeleton, placed relative to
// the centroid of the frame's foreground points. Training averages, over the training frames, each
// joint's offset from the foreground centroid (camera frame, metres); prediction adds those offsets
// to the test frame's centroid. It uses no appearance at all, so it is the floor any learned
// method should clear. Model file: JSON {"format": "posebench.mean_pose", "version": 1,
// "offsets_m": 20 x [x, y, z], "train_frames": N}.
#pragma once

#include <array>
#include <filesystem>
#include <memory>

#include <Eigen/Core>

#include "methods/method.h"

namespace posebench::methods {

inline constexpr int kMeanPoseModelVersion = 1;

std::array<Eigen::Vector3d, 20> LoadMeanPoseModel(const std::filesystem::path& path);

// The training: each joint's mean offset from the foreground centroid over the frames of the
// dataset that have a foreground (camera frame, metres), summed in frame order. Also the fallback
// skeleton of methods that find no joints in a frame. Bad-input Error when no frame has one.
struct MeanJointOffsets {
  std::array<Eigen::Vector3d, 20> offsets_m;
  int64_t frames = 0;
};
MeanJointOffsets TrainMeanJointOffsets(const std::filesystem::path& dataset_dir);

std::unique_ptr<Method> MakeMeanPoseMethod();

}  // namespace posebench::methods
