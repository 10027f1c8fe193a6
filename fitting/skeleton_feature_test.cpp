#include "fitting/skeleton_feature.h"

#include <gtest/gtest.h>

#include "core/rng.h"
#include "fitting/internal/test_skeletons.h"

namespace posebench::fitting {
namespace {

TEST(SkeletonFeature, RowsAreUnitBoneDirectionsWithoutTheRoot) {
  core::Rng rng(7);
  const JointPositions s = internal::RandomTestSkeleton(false, 0.5, 1.0, rng);
  const BoneDirections h = SkeletonFeature(s);
  ASSERT_EQ(h.rows(), 19);
  for (int b = 0; b < kNumBones; ++b) {
    const int j = BoneChild(b);
    const Eigen::RowVector3d bone = s.row(j) - s.row(bodymodels::JointParent(j));
    EXPECT_NEAR(h.row(b).norm(), 1.0, 1e-12) << b;
    EXPECT_NEAR((h.row(b) - bone / bone.norm()).norm(), 0.0, 1e-12) << b;
  }
  // Bone 0 is the spine, HipCenter -> Spine, pointing up in the standing skeleton.
  EXPECT_GT(SkeletonFeature(internal::SkeletonFromOffsets(internal::TestBoneOffsets(false),
                                                          Eigen::Vector3d::Zero()))(0, 1),
            0.99);
}

TEST(SkeletonFeature, IgnoresTranslationAndScale) {
  core::Rng rng(8);
  const JointPositions s = internal::RandomTestSkeleton(true, 0.5, 1.0, rng);
  JointPositions moved = 1.7 * s;
  moved.rowwise() += Eigen::RowVector3d(0.3, -2.0, 5.0);
  EXPECT_NEAR((SkeletonFeature(moved) - SkeletonFeature(s)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(SkeletonScale(moved), 1.7 * SkeletonScale(s), 1e-12);
}

TEST(SkeletonFeature, ZeroLengthBoneGetsTheFixedDirection) {
  JointPositions s =
      internal::SkeletonFromOffsets(internal::TestBoneOffsets(false), Eigen::Vector3d(0, 0, 3));
  const int hand = bodymodels::Index(bodymodels::Joint::kHandLeft);
  s.row(hand) = s.row(bodymodels::JointParent(hand));
  const BoneDirections h = SkeletonFeature(s);
  EXPECT_TRUE(h.allFinite());
  EXPECT_EQ(h.row(hand - 1), Eigen::RowVector3d(0.0, 1.0, 0.0));
  EXPECT_EQ(BoneDirection(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 2, 3)),
            Eigen::Vector3d::UnitY());
}

TEST(SkeletonFeature, ScaleIsTheTotalBoneLength) {
  const auto offsets = internal::TestBoneOffsets(false);
  double total = 0.0;
  for (int j = 1; j < bodymodels::kNumJoints; ++j) total += offsets[static_cast<size_t>(j)].norm();
  EXPECT_NEAR(SkeletonScale(internal::SkeletonFromOffsets(offsets, Eigen::Vector3d(1, 1, 1))),
              total, 1e-12);
}

TEST(CosineSimilarity, IsOneForIdenticalAndMinusOneForOppositeFeatures) {
  core::Rng rng(9);
  const BoneDirections h = SkeletonFeature(internal::RandomTestSkeleton(false, 1.0, 1.0, rng));
  EXPECT_NEAR(CosineSimilarity(h, h), 1.0, 1e-12);
  EXPECT_NEAR(CosineSimilarity(h, -h), -1.0, 1e-12);
  // Eq. 7 is the mean of the per-bone cosines: flipping one bone of 19 lowers it by 2/19.
  BoneDirections flipped = h;
  flipped.row(4) *= -1.0;
  EXPECT_NEAR(CosineSimilarity(h, flipped), 1.0 - 2.0 / 19.0, 1e-12);
}

}  // namespace
}  // namespace posebench::fitting
