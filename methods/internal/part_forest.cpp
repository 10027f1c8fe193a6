#include "methods/internal/part_forest.h"

#include "forest/leaves.h"
#include "forest/objectives.h"
#include "methods/joint_proposals.h"

namespace posebench::methods::internal {
namespace {

// What a probe off the segmented body reads: Shotton 2011 gives background and off-image probes
// a large positive constant depth, so that a comparison across the silhouette is large.
constexpr double kBackgroundDepthM = 1000.0;

}  // namespace

forest::ForestTags PartForestTags() {
  return {forest::DepthComparisonFeature::kTag, forest::ShannonObjective::kTag,
          forest::ClassHistogramLeaf::kTag};
}

forest::DepthComparisonFeature::Options PartFeatureOptions(float max_offset_px_m) {
  forest::DepthComparisonFeature::Options o;
  o.max_offset_px_m = max_offset_px_m;
  o.background_depth_m = static_cast<float>(kBackgroundDepthM);
  return o;
}

PartForest TrainPartForest(const std::vector<core::Image<float>>& depth_m,
                           const std::vector<forest::PixelSample>& pixels,
                           const std::vector<int32_t>& labels, const ShottonPartsOptions& options,
                           float max_offset_px_m, forest::TrainSummary* summary) {
  forest::DepthImageSamples samples;
  for (const core::Image<float>& image : depth_m) samples.depth_m.push_back(image.view());
  samples.pixels = pixels;
  const forest::DepthComparisonFeature feature(samples, PartFeatureOptions(max_offset_px_m));
  const forest::ShannonObjective objective(labels, kNumParts);
  const forest::ClassHistogramLeaf leaf(labels, kNumParts);
  forest::TrainOptions train;
  train.num_trees = options.num_trees;
  train.max_depth = options.max_depth;
  train.candidate_features = options.candidate_features;
  train.candidate_thresholds = options.candidate_thresholds;
  train.min_samples_leaf = options.min_samples_leaf;
  train.seed = options.seed;
  return forest::Train(feature, objective, leaf, static_cast<int64_t>(labels.size()), train,
                       summary);
}

std::vector<float> PartProbabilities(const PartForest& forest, float max_offset_px_m,
                                     const Foreground& fg) {
  forest::DepthImageSamples samples;
  samples.depth_m.push_back(fg.depth_m.view());
  samples.pixels = fg.pixels;
  const forest::DepthComparisonFeature feature(samples, PartFeatureOptions(max_offset_px_m));
  std::vector<float> probabilities(fg.pixels.size() * kNumParts);
  forest::PredictAverage(forest, feature, static_cast<int64_t>(fg.pixels.size()), probabilities);
  return probabilities;
}

}  // namespace posebench::methods::internal
