// Helpers shared by the human-pose methods: the foreground of a frame as pixels and camera-frame
// points, and its centroid.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/image.h"
#include "forest/features.h"
#include "scenes/human_dataset.h"

namespace posebench::methods::internal {

// The frame's foreground (mask != 0 with a valid sensor depth), in raster order, and the depth
// image segmented to it (0 elsewhere), which the depth-comparison feature reads.
struct Foreground {
  core::Image<float> depth_m;
  std::vector<forest::PixelSample> pixels;  // image = 0
  std::vector<Eigen::Vector3d> points_m;    // Back-projected, camera frame.
};
Foreground ExtractForeground(const scenes::HumanFrame& frame);
// Mean of the foreground points (metres, camera frame); false without foreground.
bool ForegroundCentroid(const Foreground& fg, Eigen::Vector3d* centroid_m);

// Segmented depth only (0 off the mask), for training images.
core::Image<float> SegmentedDepth(const scenes::HumanFrame& frame);

}  // namespace posebench::methods::internal
