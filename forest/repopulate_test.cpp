#include "forest/repopulate.h"

#include <vector>

#include <gtest/gtest.h>

#include "forest/features.h"
#include "forest/leaves.h"

namespace posebench::forest {
namespace {

using Params = AxisAlignedFeature::Params;

// A stump on feature 0 at 0.5: samples below go to leaf 0 (node 1), the others to leaf 1 (node 2).
Forest<Params> Stump() {
  Forest<Params> forest;
  forest.tags = {AxisAlignedFeature::kTag, 0, ClassHistogramLeaf::kTag};
  forest.leaf_size = 2;
  Tree<Params>& tree = forest.trees.emplace_back();
  tree.nodes.resize(3);
  tree.nodes[0].threshold = 0.5f;
  tree.nodes[0].child = 1;
  tree.nodes[1].child = -1;
  tree.nodes[2].child = -2;
  tree.leaf_data = {0.5f, 0.5f, 0.5f, 0.5f};
  return forest;
}

TEST(RepopulateLeaves, RefitsEachLeafFromTheSamplesReachingIt) {
  Forest<Params> forest = Stump();
  const std::vector<float> x = {0.1f, 0.9f, 0.2f};
  const AxisAlignedFeature feature(x, 3, 1);
  const std::vector<float> targets = {1.0f, 10.0f, 3.0f};
  const MeanVectorLeaf leaf(targets, 1);
  const RepopulateSummary summary = RepopulateLeaves(forest, feature, 3, leaf, 1);
  EXPECT_EQ(forest.tags.leaf, MeanVectorLeaf::kTag);
  EXPECT_EQ(forest.leaf_size, 1);
  EXPECT_EQ(forest.trees[0].leaf_data, (std::vector<float>{2.0f, 10.0f}));
  EXPECT_EQ(summary.num_leaves, 2);
  EXPECT_EQ(summary.empty_leaves, 0);
  // The split nodes are kept.
  EXPECT_EQ(forest.trees[0].nodes[0].threshold, 0.5f);
}

TEST(RepopulateLeaves, ALeafNoSampleReachesIsFittedOnNoSamples) {
  Forest<Params> forest = Stump();
  const std::vector<float> x = {0.1f, 0.2f};
  const AxisAlignedFeature feature(x, 2, 1);
  const std::vector<float> targets = {1.0f, 3.0f};
  const MeanVectorLeaf leaf(targets, 1);
  const RepopulateSummary summary = RepopulateLeaves(forest, feature, 2, leaf, 1);
  EXPECT_EQ(forest.trees[0].leaf_data, (std::vector<float>{2.0f, 0.0f}));
  EXPECT_EQ(summary.empty_leaves, 1);
}

}  // namespace
}  // namespace posebench::forest
