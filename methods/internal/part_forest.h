// The body-part forest of `shotton_parts` (Shotton et al. 2011): depth-comparison features on
// the segmented depth (background probes read a far constant), the Shannon objective over the 31
// parts and class-histogram leaves; training on labelled pixels and P(c | x) for a frame.
#pragma once

#include <cstdint>
#include <vector>

#include "forest/features.h"
#include "forest/forest.h"
#include "forest/model_file.h"
#include "forest/train.h"
#include "methods/internal/human_frames.h"
#include "methods/shotton_parts_options.h"

namespace posebench::methods::internal {

using PartForest = forest::Forest<forest::DepthComparisonFeature::Params>;

// The feature, objective and leaf tags a shotton_parts model file must carry.
forest::ForestTags PartForestTags();

// Feature options for probe offsets up to max_offset_px_m (pixel * metres).
forest::DepthComparisonFeature::Options PartFeatureOptions(float max_offset_px_m);

// Trains the forest (options' trees, depth, candidates, seed) on the labelled `pixels` of the
// segmented depth images `depth_m` (PixelSample::image indexes them); labels are parts 0..30.
PartForest TrainPartForest(const std::vector<core::Image<float>>& depth_m,
                           const std::vector<forest::PixelSample>& pixels,
                           const std::vector<int32_t>& labels, const ShottonPartsOptions& options,
                           float max_offset_px_m, forest::TrainSummary* summary);

// P(c | x) for every foreground pixel of one frame (n x kNumParts, row-major).
std::vector<float> PartProbabilities(const PartForest& forest, float max_offset_px_m,
                                     const Foreground& fg);

}  // namespace posebench::methods::internal
