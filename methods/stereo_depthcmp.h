// The `stereo_depthcmp` baseline of the stereo paper ("Human Pose Estimation in Stereo Images",
// §4.2-4.3): the two-stage pipeline of `stereo_grid` (methods/stereo_grid.h) with Shotton et al.'s
// depth comparison feature instead of the grid feature in the orientation forest and the
// per-cluster pose forests. As in the paper's regression comparison, the pose stage takes its top
// clusters from a grid-feature orientation forest trained alongside (own_orientation: from its
// own); its orientation predictions are its own depth-comparison forest's. Model file: a model
// bundle (the grid orientation forest, the depth-comparison orientation forest, one pose forest
// per cluster, and a JSON header).
#pragma once

#include <filesystem>
#include <memory>
#include <vector>

#include "forest/features.h"
#include "forest/forest.h"
#include "methods/method.h"
#include "methods/stereo_grid_options.h"
#include "methods/stereo_orientation.h"

namespace posebench::methods {

inline constexpr int kStereoDepthCmpModelVersion = 1;

struct StereoDepthCmpModel {
  StereoDepthCmpOptions options;
  float max_offset_px_m = 0.0f;
  OrientationClusters clusters;
  forest::Forest<forest::AxisAlignedFeature::Params> grid_orientation;
  forest::Forest<forest::DepthComparisonFeature::Params> orientation;
  std::vector<forest::Forest<forest::DepthComparisonFeature::Params>> pose;  // One per cluster.
};
// Bad input naming the file for another method's model, another version or a damaged file.
StereoDepthCmpModel LoadStereoDepthCmpModel(const std::filesystem::path& path);

// The orientation JSON lines (stereo_orientation.h) of the depth-comparison orientation forest.
PredictSummary PredictStereoDepthCmpOrientation(const std::filesystem::path& model_path,
                                                const std::filesystem::path& dataset_dir,
                                                const std::filesystem::path& predictions_path);

std::unique_ptr<Method> MakeStereoDepthCmpMethod();

}  // namespace posebench::methods
