// A trained decision forest stored as flat, breadth-first node arrays, and inference over it.
// A forest is typed by its feature's parameter struct (what each split node stores); leaves hold a
// fixed number of floats written by the leaf model. Callers traverse with the same feature type,
// built over their own data, that the forest was trained with.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "core/thread_pool.h"

namespace posebench::forest {

// Which feature, objective and leaf model built a forest; stored in model files (model_file.h).
struct ForestTags {
  uint32_t feature = 0;
  uint32_t objective = 0;
  uint32_t leaf = 0;
  bool operator==(const ForestTags&) const = default;
};

// One node. Internal: child >= 0, the sample goes to child (left) when the feature response is
// < threshold, else to child + 1 (right); children always come after their parent. Leaf: child < 0
// and its outputs are leaf_data[(-child - 1) * leaf_size ...].
template <typename Params>
struct Node {
  Params params{};
  float threshold = 0.0f;
  int32_t child = -1;
  bool is_leaf() const { return child < 0; }
  int32_t leaf_index() const { return -child - 1; }
};

template <typename Params>
struct Tree {
  std::vector<Node<Params>> nodes;  // nodes[0] is the root.
  std::vector<float> leaf_data;     // num_leaves() * leaf_size floats.
  int64_t num_leaves(int leaf_size) const {
    return leaf_size > 0 ? static_cast<int64_t>(leaf_data.size()) / leaf_size : 0;
  }
};

template <typename Params>
struct Forest {
  static_assert(std::is_trivially_copyable_v<Params>, "split parameters are stored as bytes");
  ForestTags tags;
  int leaf_size = 0;     // Floats per leaf.
  std::string metadata;  // Free-form JSON text (classes, target dimension, feature settings).
  std::vector<Tree<Params>> trees;

  // The leaf outputs reached by `sample` in tree `t`; feature.Response(params, sample) must be
  // valid for every stored params (model_file.h validates loaded ones).
  template <typename Feature>
  const float* LeafOf(int t, const Feature& feature, uint32_t sample) const {
    const Tree<Params>& tree = trees[static_cast<size_t>(t)];
    const Node<Params>* nodes = tree.nodes.data();
    int32_t i = 0;
    while (nodes[i].child >= 0) {
      const Node<Params>& n = nodes[i];
      i = n.child + (feature.Response(n.params, sample) < n.threshold ? 0 : 1);
    }
    return tree.leaf_data.data() + static_cast<size_t>(nodes[i].leaf_index()) * leaf_size;
  }
};

// Whole-batch inference on the thread pool: out[s * leaf_size + k] is the average over trees of
// leaf output k for sample s (class histograms average to P(c | x), mean vectors to their mean).
template <typename Params, typename Feature>
void PredictAverage(const Forest<Params>& forest, const Feature& feature, int64_t num_samples,
                    std::span<float> out) {
  const int size = forest.leaf_size;
  const int num_trees = static_cast<int>(forest.trees.size());
  const float scale = num_trees > 0 ? 1.0f / static_cast<float>(num_trees) : 0.0f;
  core::ParallelFor(0, num_samples, 1024, [&](int64_t b, int64_t e) {
    for (int64_t s = b; s < e; ++s) {
      float* o = out.data() + s * size;
      for (int k = 0; k < size; ++k) o[k] = 0.0f;
      for (int t = 0; t < num_trees; ++t) {
        const float* leaf = forest.LeafOf(t, feature, static_cast<uint32_t>(s));
        for (int k = 0; k < size; ++k) o[k] += leaf[k];
      }
      for (int k = 0; k < size; ++k) o[k] *= scale;
    }
  });
}

// Whole-batch inference keeping every tree's leaf: out[(s * num_trees + t) * leaf_size ...] is
// tree t's leaf for sample s. For mode leaves this pools the modes of all trees (Girshick 2011).
template <typename Params, typename Feature>
void PredictPooled(const Forest<Params>& forest, const Feature& feature, int64_t num_samples,
                   std::span<float> out) {
  const int size = forest.leaf_size;
  const int num_trees = static_cast<int>(forest.trees.size());
  core::ParallelFor(0, num_samples, 1024, [&](int64_t b, int64_t e) {
    for (int64_t s = b; s < e; ++s) {
      for (int t = 0; t < num_trees; ++t) {
        const float* leaf = forest.LeafOf(t, feature, static_cast<uint32_t>(s));
        float* o = out.data() + (s * num_trees + t) * size;
        for (int k = 0; k < size; ++k) o[k] = leaf[k];
      }
    }
  });
}

// Index of the largest element of each row of `scores` (num_rows x row_size), ties to the lowest.
std::vector<int> ArgMaxRows(std::span<const float> scores, int row_size);

}  // namespace posebench::forest
