// Whole-image inference for depth-comparison forests (Shotton 2011): every pixel of one depth
// image goes down every tree, with the nodes flattened into 24-byte records (offsets, threshold,
// child: one cache line per visited node) and rows run in parallel on core's thread pool. Outputs
// equal PredictAverage over a DepthComparisonFeature built on the same pixels, bit for bit.
// Background pixels are exact shortcuts: when every offset, divided by the background depth, moves
// a probe by at most a quarter pixel, both probes of a background pixel read background (the pixel
// itself or off the image), every response is exactly 0 and every background pixel reaches the
// same leaves, computed once.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/image.h"
#include "forest/features.h"
#include "forest/forest.h"

namespace posebench::forest {

struct DepthInferenceOptions {
  // Skip pixels without a surface (depth <= 0, non-finite or >= background_depth_m): their
  // outputs are zeros. Shotton's pipeline evaluates the segmented body pixels only.
  bool skip_background = true;
};

struct DepthInferenceSummary {
  int64_t pixels_evaluated = 0;      // Pixels that went down the trees.
  bool background_shortcut = false;  // Background pixels took the precomputed output.
};

// A depth-comparison forest flattened for inference.
class DepthForestEvaluator {
 public:
  DepthForestEvaluator(const Forest<DepthComparisonFeature::Params>& forest,
                       DepthComparisonFeature::Options feature_options);
  int leaf_size() const { return leaf_size_; }
  bool has_background_shortcut() const { return !background_output_.empty(); }
  // out: width * height * leaf_size floats, row-major pixels; out[(y * width + x) * leaf_size + k]
  // is the average over trees of leaf output k (P(c | x) for class histograms).
  DepthInferenceSummary PredictAverage(core::ImageView<const float> depth_m, std::span<float> out,
                                       const DepthInferenceOptions& options = {}) const;

 private:
  struct FlatNode {
    float u_x, u_y, v_x, v_y, threshold;
    int32_t child;  // As Node::child.
  };
  struct FlatTree {
    std::vector<FlatNode> nodes;
    const float* leaf_data;
  };
  std::vector<FlatTree> trees_;
  int leaf_size_;
  // The averaged output of a background pixel when the shortcut above holds, else empty.
  std::vector<float> background_output_;
  DepthComparisonFeature::Options feature_options_;
};

}  // namespace posebench::forest
