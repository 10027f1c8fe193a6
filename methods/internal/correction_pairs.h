// What the pose-correction methods read besides their model: the ground-truth skeletons (GS) of a
// dataset of kind human_depth, human_stereo or skeleton_pairs, in the camera frame the estimates
// are in, and the estimated skeletons (ES) of input `estimates`, paired frame by frame.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <vector>

#include "fitting/skeleton_feature.h"

namespace posebench::methods::internal {

// 20 canonical joints x (x, y, z) in camera-frame metres.
using CorrectionSkeleton = fitting::JointPositions;

// The GS of every frame, in frame order: HumanFrame::joints_camera_m, or SkeletonPair::gt_camera_m
// (the frame of the stored ES). A bad-input Error naming the folder for another kind.
std::vector<CorrectionSkeleton> ReadGroundTruthSkeletons(const std::filesystem::path& dataset_dir);

// The number of frames of a dataset of one of those kinds.
int64_t CorrectionDatasetFrames(const std::filesystem::path& dataset_dir);

// The estimates of input `estimates` by frame: a frame absent from the file is absent here; a
// joint the file has as null is NaN. A frame index at or beyond `frames` is a bad-input Error
// naming the file (estimates of another dataset).
std::map<int64_t, CorrectionSkeleton> ReadEstimateSkeletons(
    const std::filesystem::path& path, int64_t frames, const std::filesystem::path& dataset_dir);

// Training pairs: frames whose ES is absent or has a non-finite coordinate are skipped and
// counted.
struct CorrectionTrainingPairs {
  std::vector<CorrectionSkeleton> estimates;
  std::vector<CorrectionSkeleton> ground_truth;
  int64_t dataset_frames = 0;
  int64_t skipped_missing = 0;    // No line in the estimates file.
  int64_t skipped_nonfinite = 0;  // A null or non-finite joint.
};
CorrectionTrainingPairs ReadCorrectionTrainingPairs(const std::filesystem::path& dataset_dir,
                                                    const std::filesystem::path& estimates_path);

}  // namespace posebench::methods::internal
