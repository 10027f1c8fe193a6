#include "bodymodels/procedural_poses.h"

#include <gtest/gtest.h>

#include "bodymodels/internal/test_bodies.h"

namespace posebench::bodymodels {
namespace {

using internal::TestCapsuleBody;

ProceduralPoseOptions Options(const BodyModel& body, int num_poses, uint64_t seed = 7) {
  ProceduralPoseOptions o;
  o.seed = seed;
  o.num_poses = num_poses;
  o.leg_spheres = LegIntersectionSpheres(body.rest_mesh, body.rig);
  return o;
}

TEST(ProceduralPoses, AreDeterministicPerSeedAndItem) {
  const BodyModel& body = TestCapsuleBody();
  const auto a = SampleProceduralPoses(body.rig, AnatomicalJointLimits(), Options(body, 20));
  const auto b = SampleProceduralPoses(body.rig, AnatomicalJointLimits(), Options(body, 20));
  ASSERT_EQ(a.size(), 20u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].theta, b[i].theta) << i;
    EXPECT_EQ(a[i].clip, "procedural");
    EXPECT_EQ(a[i].frame, static_cast<int>(i));
    EXPECT_FALSE(a[i].mirrored);
    EXPECT_EQ(a[i].perturbation, -1);
    if (i > 0) {
      EXPECT_NE(a[i].theta, a[i - 1].theta) << i;
    }
  }
  // Item k is the same pose whatever else is drawn.
  ProceduralPoseOptions tail = Options(body, 5);
  tail.first_item = 15;
  const auto c = SampleProceduralPoses(body.rig, AnatomicalJointLimits(), tail);
  for (size_t i = 0; i < c.size(); ++i) EXPECT_EQ(c[i].theta, a[15 + i].theta) << i;
  EXPECT_EQ(SampleProceduralPose(body.rig, AnatomicalJointLimits(), Options(body, 1), 3),
            a[3].theta);
  const auto other = SampleProceduralPoses(body.rig, AnatomicalJointLimits(), Options(body, 20, 8));
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NE(a[i].theta, other[i].theta) << i;
}

TEST(ProceduralPoses, StayWithinTheJointLimitsWithoutSelfIntersection) {
  const BodyModel& body = TestCapsuleBody();
  const ProceduralPoseOptions options = Options(body, 300);
  const auto poses = SampleProceduralPoses(body.rig, AnatomicalJointLimits(), options);
  ASSERT_EQ(poses.size(), 300u);
  for (size_t i = 0; i < poses.size(); ++i) {
    const PoseVector& theta = poses[i].theta;
    EXPECT_EQ(JointRotation(theta, Index(Joint::kHipCenter)).coeffs(),
              Eigen::Quaterniond::Identity().coeffs());
    for (int r = 0; r < kNumPoseRotations; ++r)
      EXPECT_TRUE(WithinJointLimits(AnatomicalJointLimits(), r, JointRotation(theta, r))) << i;
    EXPECT_FALSE(LegSpheresIntersect(body.rig, options.leg_spheres, theta)) << i;
    EXPECT_FALSE(LimbsIntersectTorso(body.rig, theta, options)) << i;
  }
}

TEST(ProceduralPoses, CoverTheRangesBeyondTheRestPose) {
  // Over many poses each hip and shoulder flexion reaches far on both sides of the rest pose.
  const BodyModel& body = TestCapsuleBody();
  const auto poses = SampleProceduralPoses(body.rig, AnatomicalJointLimits(), Options(body, 300));
  for (const Joint j : {Joint::kHipLeft, Joint::kShoulderRight, Joint::kKneeLeft}) {
    double lo = 0.0, hi = 0.0;
    for (const auto& p : poses) {
      const double flex =
          DecomposeJointRotation(Index(j), JointRotation(p.theta, Index(j))).flex_deg;
      lo = std::min(lo, flex);
      hi = std::max(hi, flex);
    }
    const JointRange& range = AnatomicalJointLimits()[static_cast<size_t>(Index(j))];
    EXPECT_LT(lo, 0.3 * range.min.flex_deg) << Index(j);
    EXPECT_GT(hi, 0.5 * range.max.flex_deg) << Index(j);
  }
}

TEST(ProceduralPoses, CrossedLegsAndAnArmThroughTheChestAreDetected) {
  const BodyModel& body = TestCapsuleBody();
  const ProceduralPoseOptions options = Options(body, 0);
  EXPECT_FALSE(LegSpheresIntersect(body.rig, options.leg_spheres, RestPose()));
  EXPECT_FALSE(LimbsIntersectTorso(body.rig, RestPose(), options));
  PoseVector crossed = RestPose();  // Both thighs adducted 30 degrees: the knees collide.
  for (const Joint j : {Joint::kHipLeft, Joint::kHipRight})
    SetJointRotation(crossed, Index(j), ComposeJointRotation(Index(j), {0.0, -30.0, 0.0}));
  EXPECT_TRUE(LegSpheresIntersect(body.rig, options.leg_spheres, crossed));
  PoseVector hugging = RestPose();  // Upper arm forward and across, elbow bent into the chest.
  SetJointRotation(hugging, Index(Joint::kShoulderLeft),
                   ComposeJointRotation(Index(Joint::kShoulderLeft), {-60.0, -60.0, 0.0}));
  SetJointRotation(hugging, Index(Joint::kElbowLeft),
                   ComposeJointRotation(Index(Joint::kElbowLeft), {-140.0, 0.0, 0.0}));
  EXPECT_TRUE(LimbsIntersectTorso(body.rig, hugging, options));
}

}  // namespace
}  // namespace posebench::bodymodels
