// Leaf repopulation: keeps a trained forest's split nodes and refits every leaf with another leaf
// model from another (usually larger) set of samples pushed down the trees. This is how a forest
// whose structure was grown with one objective comes to predict another target (Girshick et al.
// 2011 and Taylor et al. 2012 retrofit body-part trees with offset or correspondence modes; the
// MSIG paper §5.1.1 pushes 20,000 image pairs through trees grown on 5,000). The caller promises
// that `feature` indexes samples 0..num_samples-1 as the leaf model does, with the forest's
// feature type.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "core/thread_pool.h"
#include "forest/forest.h"
#include "forest/internal/tree_rng.h"
#include "forest/train.h"

namespace posebench::forest {

struct RepopulateSummary {
  int64_t num_leaves = 0;
  int64_t empty_leaves = 0;  // Leaves no sample reached (fitted on no samples).
};

// Replaces every tree's leaf outputs by leaf_model.Fit of the samples reaching the leaf (in sample
// order), with the leaf model's randomness keyed by (seed, tree, leaf node) as in training, and
// sets the forest's leaf tag and size to the leaf model's. Deterministic for any thread count.
template <typename Params, typename Feature, ForestLeafModel LeafModel>
RepopulateSummary RepopulateLeaves(Forest<Params>& forest, const Feature& feature,
                                   int64_t num_samples, const LeafModel& leaf_model,
                                   uint64_t seed) {
  const int leaf_size = leaf_model.leaf_size();
  RepopulateSummary summary;
  std::vector<int32_t> reached(static_cast<size_t>(num_samples));
  for (size_t t = 0; t < forest.trees.size(); ++t) {
    Tree<Params>& tree = forest.trees[t];
    const std::vector<Node<Params>>& nodes = tree.nodes;
    // The leaf node every sample reaches.
    core::ParallelFor(0, num_samples, 1024, [&](int64_t b, int64_t e) {
      for (int64_t s = b; s < e; ++s) {
        int32_t i = 0;
        while (nodes[static_cast<size_t>(i)].child >= 0) {
          const Node<Params>& n = nodes[static_cast<size_t>(i)];
          i = n.child +
              (feature.Response(n.params, static_cast<uint32_t>(s)) < n.threshold ? 0 : 1);
        }
        reached[static_cast<size_t>(s)] = nodes[static_cast<size_t>(i)].leaf_index();
      }
    });
    // Leaf index -> its node (the key of its randomness), and the samples bucketed by leaf in
    // sample order (a counting sort).
    int64_t num_leaves = 0;
    for (const Node<Params>& n : nodes)
      if (n.is_leaf()) num_leaves = std::max<int64_t>(num_leaves, n.leaf_index() + 1);
    std::vector<int64_t> leaf_node(static_cast<size_t>(num_leaves), 0);
    for (size_t i = 0; i < nodes.size(); ++i)
      if (nodes[i].is_leaf())
        leaf_node[static_cast<size_t>(nodes[i].leaf_index())] = static_cast<int64_t>(i);
    std::vector<int64_t> begin(static_cast<size_t>(num_leaves) + 1, 0);
    for (const int32_t leaf : reached) ++begin[static_cast<size_t>(leaf) + 1];
    for (size_t k = 0; k < static_cast<size_t>(num_leaves); ++k) begin[k + 1] += begin[k];
    std::vector<uint32_t> bucketed(static_cast<size_t>(num_samples));
    std::vector<int64_t> fill(begin.begin(), begin.end() - 1);
    for (int64_t s = 0; s < num_samples; ++s)
      bucketed[static_cast<size_t>(fill[static_cast<size_t>(reached[static_cast<size_t>(s)])]++)] =
          static_cast<uint32_t>(s);
    tree.leaf_data.assign(static_cast<size_t>(num_leaves) * static_cast<size_t>(leaf_size), 0.0f);
    core::ParallelFor(0, num_leaves, 16, [&](int64_t b, int64_t e) {
      for (int64_t k = b; k < e; ++k) {
        core::Rng rng =
            internal::LeafRng(seed, static_cast<int>(t), leaf_node[static_cast<size_t>(k)]);
        const auto n =
            static_cast<size_t>(begin[static_cast<size_t>(k) + 1] - begin[static_cast<size_t>(k)]);
        leaf_model.Fit(
            std::span<const uint32_t>(bucketed.data() + begin[static_cast<size_t>(k)], n), rng,
            tree.leaf_data.data() + k * leaf_size);
      }
    });
    summary.num_leaves += num_leaves;
    for (int64_t k = 0; k < num_leaves; ++k)
      if (begin[static_cast<size_t>(k) + 1] == begin[static_cast<size_t>(k)])
        ++summary.empty_leaves;
  }
  forest.tags.leaf = LeafModel::kTag;
  forest.leaf_size = leaf_size;
  return summary;
}

}  // namespace posebench::forest
