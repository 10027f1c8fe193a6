#include "methods/internal/stereo_pipeline.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/rng.h"

namespace posebench::methods::internal {
namespace {

TEST(JointModesLeaf, StoresEachJointsMainModeAndTheCountVotingForIt) {
  // Ten samples: joint 0's offset is near (0.1, 0, 0) for seven of them and near (0.5, 0, 0) for
  // three; every other joint's offset is (0, 0.2, 0).
  std::vector<float> offsets(10 * kOffsetSize, 0.0f);
  std::vector<uint32_t> samples;
  for (uint32_t s = 0; s < 10; ++s) {
    float* o = offsets.data() + s * kOffsetSize;
    o[0] = (s < 7 ? 0.1f : 0.5f) + 0.002f * static_cast<float>(s % 3);
    for (int j = 1; j < kNumJoints; ++j) o[3 * j + 1] = 0.2f;
    samples.push_back(s);
  }
  const JointModesLeaf leaf(offsets, 0.05, 64);
  std::vector<float> out(static_cast<size_t>(leaf.leaf_size()));
  core::Rng rng(3);
  leaf.Fit(samples, rng, out.data());
  EXPECT_FLOAT_EQ(out[0], 7.0f);
  EXPECT_NEAR(out[1], 0.102, 0.003);
  EXPECT_NEAR(out[2], 0.0, 1e-6);
  for (int j = 1; j < kNumJoints; ++j) {
    EXPECT_FLOAT_EQ(out[static_cast<size_t>(4 * j)], 10.0f);
    EXPECT_NEAR(out[static_cast<size_t>(4 * j + 2)], 0.2, 1e-6);
  }
  // A reservoir of 5 of the 10: counts are scaled back to the leaf's 10 samples.
  const JointModesLeaf small(offsets, 0.05, 5);
  small.Fit(samples, rng, out.data());
  EXPECT_FLOAT_EQ(out[4], 10.0f);
}

TEST(StereoPipeline, TopClustersAndWeightedVotes) {
  const std::vector<double> p = {0.2, 0.5, 0.2, 0.1};
  EXPECT_EQ(TopClusters(p, 3), (std::vector<int>{1, 0, 2}));  // Ties: the lower index first.
  EXPECT_EQ(TopClusters(p, 9).size(), 4u);
  JointVotes votes;
  // Joint 0: three light votes at x = 0, one heavy vote at x = 1; joint 1: none.
  for (int i = 0; i < 3; ++i) {
    votes.points_m[0].push_back(Eigen::Vector3d(0.0, 0.0, 2.0));
    votes.weights[0].push_back(1.0);
  }
  votes.points_m[0].push_back(Eigen::Vector3d(1.0, 0.0, 2.0));
  votes.weights[0].push_back(5.0);
  const auto joints = JointsFromVotes(votes, 0.1, 1500);
  EXPECT_NEAR(joints(0, 0), 1.0, 1e-6);
  EXPECT_TRUE(std::isnan(joints(1, 0)));
}

// Beyond max_votes a joint keeps its heaviest votes: 100 light votes at x = 0 outweigh 10 heavy
// ones at x = 1 together (50 against 20), but not when only the 10 heaviest are kept. A cap of at
// least the votes changes nothing.
TEST(StereoPipeline, VoteCapKeepsTheHeaviestVotes) {
  JointVotes votes;
  for (int i = 0; i < 110; ++i) {
    const bool heavy = i % 11 == 5;
    votes.points_m[3].push_back(Eigen::Vector3d(heavy ? 1.0 : 0.0, 0.0, 2.0));
    votes.weights[3].push_back(heavy ? 2.0 : 0.5);
  }
  EXPECT_NEAR(JointsFromVotes(votes, 0.1, 1500)(3, 0), 0.0, 1e-6);
  EXPECT_NEAR(JointsFromVotes(votes, 0.1, 10)(3, 0), 1.0, 1e-6);
  EXPECT_EQ(JointsFromVotes(votes, 0.1, 110).row(3), JointsFromVotes(votes, 0.1, 1500).row(3));
}

}  // namespace
}  // namespace posebench::methods::internal
