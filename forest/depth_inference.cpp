#include "forest/depth_inference.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/thread_pool.h"

namespace posebench::forest {

DepthForestEvaluator::DepthForestEvaluator(const Forest<DepthComparisonFeature::Params>& forest,
                                           DepthComparisonFeature::Options feature_options)
    : leaf_size_(forest.leaf_size), feature_options_(feature_options) {
  if (!(feature_options.background_depth_m > 0.0f))
    throw core::Error::BadInput("forest.background_depth_m", "must be positive");
  const float background = feature_options.background_depth_m;
  bool shortcut = true;
  for (const Tree<DepthComparisonFeature::Params>& tree : forest.trees) {
    FlatTree& flat = trees_.emplace_back();
    for (const Node<DepthComparisonFeature::Params>& node : tree.nodes) {
      const DepthComparisonFeature::Params& p = node.params;
      flat.nodes.push_back({p.u_x, p.u_y, p.v_x, p.v_y, node.threshold, node.child});
      if (node.child >= 0)
        for (float offset : {p.u_x, p.u_y, p.v_x, p.v_y})
          shortcut = shortcut && std::abs(offset) <= 0.25f * background;
    }
    flat.leaf_data = tree.leaf_data.data();
  }
  if (!shortcut) return;
  // Response 0 at every node: the path of a background pixel; averaged as PredictAverage does.
  background_output_.assign(static_cast<size_t>(leaf_size_), 0.0f);
  for (const FlatTree& t : trees_) {
    int32_t i = 0;
    while (t.nodes[static_cast<size_t>(i)].child >= 0) {
      const FlatNode& n = t.nodes[static_cast<size_t>(i)];
      i = n.child + (0.0f < n.threshold ? 0 : 1);
    }
    const float* leaf =
        t.leaf_data + static_cast<size_t>(-t.nodes[static_cast<size_t>(i)].child - 1) *
                          static_cast<size_t>(leaf_size_);
    for (int k = 0; k < leaf_size_; ++k) background_output_[static_cast<size_t>(k)] += leaf[k];
  }
  const float scale = 1.0f / static_cast<float>(trees_.size());
  for (float& v : background_output_) v *= scale;
}

DepthInferenceSummary DepthForestEvaluator::PredictAverage(
    core::ImageView<const float> depth_m, std::span<float> out,
    const DepthInferenceOptions& options) const {
  const int w = depth_m.width(), h = depth_m.height();
  const auto size = static_cast<size_t>(leaf_size_);
  if (out.size() != static_cast<size_t>(w) * static_cast<size_t>(h) * size)
    throw core::Error::BadInput("forest.inference.out", "must hold width x height x leaf_size");
  const float background = feature_options_.background_depth_m;
  const float* data = depth_m.data();
  const std::ptrdiff_t stride = depth_m.row_stride();
  // DepthComparisonFeature's probe, the same float operations (features.h).
  auto probe = [&](float px, float py, float dx, float dy) {
    const float fx = std::clamp(px + dx, -1.0f, 65536.0f);
    const float fy = std::clamp(py + dy, -1.0f, 65536.0f);
    const int x = static_cast<int>(fx + 0.5f);
    const int y = static_cast<int>(fy + 0.5f);
    if (fx < -0.5f || fy < -0.5f || x >= w || y >= h) return background;
    const float d = data[y * stride + x];
    return d > 0.0f && d < background ? d : background;
  };
  const int num_trees = static_cast<int>(trees_.size());
  const float scale = num_trees > 0 ? 1.0f / static_cast<float>(num_trees) : 0.0f;
  const int64_t evaluated = core::ParallelReduce(
      0, h, 4, int64_t{0},
      [&](int64_t y0, int64_t y1) {
        int64_t count = 0;
        for (int64_t y = y0; y < y1; ++y) {
          for (int x = 0; x < w; ++x) {
            float* o = out.data() + (static_cast<size_t>(y) * w + x) * size;
            const float d = data[y * stride + x];
            const bool surface = d > 0.0f && d < background;
            if (!surface && (options.skip_background || !background_output_.empty())) {
              if (options.skip_background)
                std::fill(o, o + size, 0.0f);
              else
                std::copy(background_output_.begin(), background_output_.end(), o);
              continue;
            }
            std::fill(o, o + size, 0.0f);
            ++count;
            const float inv_d = 1.0f / (surface ? d : background);
            const auto fx = static_cast<float>(x), fy = static_cast<float>(y);
            for (const FlatTree& t : trees_) {
              const FlatNode* nodes = t.nodes.data();
              int32_t i = 0;
              while (nodes[i].child >= 0) {
                const FlatNode& n = nodes[i];
                const float f = probe(fx, fy, n.u_x * inv_d, n.u_y * inv_d) -
                                probe(fx, fy, n.v_x * inv_d, n.v_y * inv_d);
                i = n.child + (f < n.threshold ? 0 : 1);
              }
              const float* leaf = t.leaf_data + static_cast<size_t>(-nodes[i].child - 1) * size;
              for (size_t k = 0; k < size; ++k) o[k] += leaf[k];
            }
            for (size_t k = 0; k < size; ++k) o[k] *= scale;
          }
        }
        return count;
      },
      [](int64_t a, int64_t b) { return a + b; });
  return {evaluated, !options.skip_background && !background_output_.empty()};
}

}  // namespace posebench::forest
