#include "forest/leaves.h"

#include <cmath>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

#include "core/rng.h"

namespace posebench::forest {
namespace {

TEST(ReservoirSample, KeepsEveryItemWithEqualProbability) {
  std::vector<uint32_t> items(50);
  std::iota(items.begin(), items.end(), 0u);
  std::vector<int> hits(50, 0);
  const int trials = 20000, capacity = 10;
  for (int t = 0; t < trials; ++t) {
    core::Rng rng = core::Rng::ForItem(1, core::RngStream::kTest, static_cast<uint64_t>(t));
    const auto r = ReservoirSample(items, capacity, rng);
    ASSERT_EQ(r.size(), 10u);
    for (uint32_t i : r) ++hits[i];
  }
  // Expected 20000 * 10 / 50 = 4000 per item; binomial sd ~ 57.
  for (int h : hits) EXPECT_NEAR(h, 4000, 300);
}

TEST(ReservoirSample, KeepsAllWhenFewerThanCapacity) {
  const std::vector<uint32_t> items = {4, 8, 15};
  core::Rng rng = core::Rng::ForItem(2, core::RngStream::kTest, 0);
  EXPECT_EQ(ReservoirSample(items, 10, rng), items);
}

TEST(ClassHistogramLeaf, IsTheNormalisedHistogram) {
  const std::vector<int32_t> labels = {0, 2, 2, 1, 2};
  const ClassHistogramLeaf leaf(labels, 3);
  const std::vector<uint32_t> samples = {1, 2, 3, 4};
  std::vector<float> out(3);
  core::Rng rng = core::Rng::ForItem(3, core::RngStream::kTest, 0);
  leaf.Fit(samples, rng, out.data());
  EXPECT_FLOAT_EQ(out[0], 0.0f);
  EXPECT_FLOAT_EQ(out[1], 0.25f);
  EXPECT_FLOAT_EQ(out[2], 0.75f);
}

TEST(ModesLeaf, FindsTwoClustersWithTheirWeights) {
  core::Rng rng = core::Rng::ForItem(4, core::RngStream::kTest, 0);
  std::vector<float> targets;
  for (int i = 0; i < 300; ++i) {
    const bool first = i % 3 != 0;  // Two thirds near (0,0,0), one third near (1,1,1).
    for (int d = 0; d < 3; ++d)
      targets.push_back(static_cast<float>((first ? 0.0 : 1.0) + rng.Normal(0.0, 0.02)));
  }
  targets.insert(targets.end(), {NAN, 0, 0});  // A sample without a target is ignored.
  std::vector<uint32_t> samples(301);
  std::iota(samples.begin(), samples.end(), 0u);
  const ModesLeaf leaf(targets, 3, {3, 0.1, 300, 50});
  std::vector<float> out(static_cast<size_t>(leaf.leaf_size()));
  leaf.Fit(samples, rng, out.data());
  EXPECT_NEAR(out[0], 2.0 / 3.0, 0.02);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(out[1 + d], 0.0, 0.01);
  EXPECT_NEAR(out[4], 1.0 / 3.0, 0.02);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(out[5 + d], 1.0, 0.01);
  EXPECT_EQ(out[8], 0.0f);  // No third mode.
}

}  // namespace
}  // namespace posebench::forest
