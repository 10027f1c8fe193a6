#include "metrics/leakage.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace posebench::metrics {
namespace {

// Poses of two joints (root, one other), flattened.
std::vector<double> Poses(const std::vector<std::vector<double>>& frames) {
  std::vector<double> flat;
  for (const auto& f : frames) flat.insert(flat.end(), f.begin(), f.end());
  return flat;
}

TEST(NearestPoseDistances, AlignsTheRootTranslationAndAveragesJointDistances) {
  const PoseDistanceOptions two{.num_joints = 2, .root_joint = 0};
  // Training: one pose, second joint 1 m up from the root.
  const std::vector<double> train = Poses({{5, 5, 5, 5, 6, 5}});
  // Test poses: the same pose translated (distance 0); the second joint 0.3 m off (mean over the
  // two joints 0.15); the second joint off by (0.3, 0, 0.4), 0.5 m (mean 0.25).
  const std::vector<double> test = Poses({{-1, 2, 3, -1, 3, 3},  //
                                          {0, 0, 0, 0.3, 1, 0},  //
                                          {0, 0, 0, 0.3, 1, 0.4}});
  const std::vector<double> d = NearestPoseDistances(train, test, two);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_NEAR(d[0], 0.0, 1e-12);
  EXPECT_NEAR(d[1], 0.15, 1e-12);
  EXPECT_NEAR(d[2], 0.25, 1e-12);
}

TEST(NearestPoseDistances, TakesTheNearestOfManyTrainingPoses) {
  const PoseDistanceOptions two{.num_joints = 2, .root_joint = 0};
  const std::vector<double> train = Poses({{0, 0, 0, 0, 1, 0}, {0, 0, 0, 1, 0, 0}});
  const std::vector<double> test = Poses({{0, 0, 0, 0.9, 0, 0}});
  EXPECT_NEAR(NearestPoseDistances(train, test, two)[0], 0.05, 1e-12);
  EXPECT_TRUE(std::isinf(NearestPoseDistances({}, test, two)[0]));
}

TEST(Quantile, InterpolatesBetweenOrderStatistics) {
  // 21 values 0, 0.01, ..., 0.20: the q-quantile is 0.2 q exactly.
  std::vector<double> v;
  for (int i = 20; i >= 0; --i) v.push_back(0.01 * i);
  EXPECT_NEAR(Quantile(v, 0.05), 0.01, 1e-12);
  EXPECT_NEAR(Quantile(v, 0.50), 0.10, 1e-12);
  EXPECT_NEAR(Quantile(v, 0.95), 0.19, 1e-12);
  EXPECT_NEAR(Quantile({1.0, 2.0}, 0.25), 1.25, 1e-12);
  EXPECT_TRUE(std::isnan(Quantile({}, 0.5)));
}

TEST(SummariseLeakage, GivesPercentilesAndFlagsTestPosesWithinOneCentimetre) {
  std::vector<double> nearest;
  for (int i = 0; i <= 20; ++i) nearest.push_back(0.01 * i);
  const LeakageSummary s = SummariseLeakage(nearest, 7);
  EXPECT_EQ(s.train_poses, 7);
  EXPECT_EQ(s.test_poses, 21);
  EXPECT_NEAR(s.p5_m, 0.01, 1e-12);
  EXPECT_NEAR(s.p50_m, 0.10, 1e-12);
  EXPECT_NEAR(s.p95_m, 0.19, 1e-12);
  EXPECT_NEAR(s.min_m, 0.0, 1e-12);
  EXPECT_NEAR(s.mean_m, 0.10, 1e-12);
  EXPECT_NEAR(s.fraction_within, 2.0 / 21.0, 1e-12);  // 0 and 0.01.
  EXPECT_TRUE(s.flagged);
  const LeakageSummary far = SummariseLeakage(std::vector<double>{0.05, 0.2}, 3);
  EXPECT_FALSE(far.flagged);
  EXPECT_EQ(far.fraction_within, 0.0);
}

}  // namespace
}  // namespace posebench::metrics
