#include "metrics/skeleton_metrics.h"

#include <array>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace posebench::metrics {
namespace {

// A three-joint chain shoulder (0) -> elbow (1) -> wrist (2) with a 0.3 m upper arm along x and a
// 0.25 m forearm at `flexion_deg` from it, bending in the x-y plane towards +y.
JointSet Arm(double flexion_deg, double forearm_m = 0.25) {
  const double a = flexion_deg * std::numbers::pi / 180.0;
  JointSet s(3, 3);
  s.row(0) << 0.0, 0.0, 2.0;
  s.row(1) << 0.3, 0.0, 2.0;
  s.row(2) << 0.3 + forearm_m * std::cos(a), forearm_m * std::sin(a), 2.0;
  return s;
}

constexpr std::array<int, 3> kParents = {-1, 0, 1};
constexpr std::array<FlexionLimit, 1> kElbow = {{{"elbow", 0, 1, 2, 0.0, 160.0}}};

RegularityOptions ArmOptions() {
  RegularityOptions options;
  options.parents = kParents;
  options.limits = kElbow;
  return options;
}

TEST(FlexionAngleDeg, IsZeroStraightNinetyAtARightAngleAndNaNForADegenerateBone) {
  const Eigen::Vector3d p(0, 0, 0), j(1, 0, 0);
  EXPECT_NEAR(FlexionAngleDeg(p, j, Eigen::Vector3d(2, 0, 0)), 0.0, 1e-12);
  EXPECT_NEAR(FlexionAngleDeg(p, j, Eigen::Vector3d(1, 1, 0)), 90.0, 1e-12);
  EXPECT_NEAR(FlexionAngleDeg(p, j, Eigen::Vector3d(0.5, 0, 0)), 180.0, 1e-12);
  EXPECT_TRUE(std::isnan(FlexionAngleDeg(p, p, j)));
}

TEST(CheckSkeleton, FlagsAForearmBentPastTheLimitOnly) {
  const JointSet gt = Arm(90.0);
  for (const double flexion : {0.0, 45.0, 120.0, 159.0}) {
    const SkeletonCheck check = CheckSkeleton(Arm(flexion), gt, ArmOptions());
    EXPECT_TRUE(check.regular) << flexion;
    EXPECT_NEAR(check.bone_length_error, 0.0, 1e-12);
  }
  const SkeletonCheck bent = CheckSkeleton(Arm(170.0), gt, ArmOptions());
  EXPECT_FALSE(bent.regular);
  EXPECT_EQ(bent.angle_violations, 1);
  EXPECT_NEAR(bent.bone_length_error, 0.0, 1e-12);
  ASSERT_EQ(bent.violated.size(), 1u);
  EXPECT_TRUE(bent.violated[0]);
}

TEST(CheckSkeleton, BoneLengthsBeyondTheToleranceMakeASkeletonIrregular) {
  const JointSet gt = Arm(90.0);
  // Forearm 0.25 -> 0.27 m: 8% longer, within 10%; mean over the two bones 4%.
  const SkeletonCheck within = CheckSkeleton(Arm(90.0, 0.27), gt, ArmOptions());
  EXPECT_TRUE(within.regular);
  EXPECT_NEAR(within.bone_length_error, 0.04, 1e-12);
  // 0.25 -> 0.10 m: 60% shorter, a mean of 30% over the two bones.
  const SkeletonCheck shrunk = CheckSkeleton(Arm(90.0, 0.10), gt, ArmOptions());
  EXPECT_FALSE(shrunk.regular);
  EXPECT_NEAR(shrunk.bone_length_error, 0.30, 1e-12);
  // The bound is on the mean: 0.25 -> 0.15 m is 40% on one bone, 20% on average.
  EXPECT_TRUE(CheckSkeleton(Arm(90.0, 0.15), gt, ArmOptions()).regular);
  RegularityOptions strict = ArmOptions();
  strict.bone_length_tolerance = 0.10;
  EXPECT_FALSE(CheckSkeleton(Arm(90.0, 0.15), gt, strict).regular);
}

TEST(CheckSkeleton, ALateralAxisRefusesABendTheWrongWayRound) {
  // A fourth joint gives the lateral axis +z; bending towards +y has (x x y) . z = +1, the
  // normal sense, and towards -y the reverse.
  const std::array<int, 4> parents = {-1, 0, 1, 0};
  const std::array<FlexionLimit, 1> knee = {{{"knee", 0, 1, 2, 0.0, 160.0, 0, 3, 15.0}}};
  RegularityOptions options;
  options.parents = parents;
  options.limits = knee;
  const auto with_axis = [](JointSet arm) {
    JointSet s(4, 3);
    s.topRows(3) = arm;
    s.row(3) << 0.0, 0.0, 2.2;
    return s;
  };
  const JointSet gt = with_axis(Arm(10.0));
  EXPECT_TRUE(CheckSkeleton(with_axis(Arm(60.0)), gt, options).regular);
  EXPECT_TRUE(CheckSkeleton(with_axis(Arm(-10.0)), gt, options).regular);  // Within the margin.
  EXPECT_FALSE(CheckSkeleton(with_axis(Arm(-30.0)), gt, options).regular);
}

TEST(ScoreRegularity, CountsFramesAndChecks) {
  const std::vector<JointSet> gt = {Arm(30.0), Arm(30.0), Arm(30.0), Arm(30.0)};
  const std::vector<JointSet> same = gt;
  const RegularitySummary perfect = ScoreRegularity(gt, same, ArmOptions());
  EXPECT_EQ(perfect.regularity.value, 1.0);
  EXPECT_EQ(perfect.bone_length_error.value, 0.0);
  EXPECT_EQ(perfect.angle_violation_fraction.value, 0.0);

  std::vector<JointSet> one_bent = gt;
  one_bent[2] = Arm(175.0);
  const RegularitySummary bent = ScoreRegularity(gt, one_bent, ArmOptions());
  EXPECT_DOUBLE_EQ(bent.regularity.value, 0.75);
  EXPECT_DOUBLE_EQ(bent.angle_violation_fraction.value, 0.25);
  ASSERT_EQ(bent.violations_per_limit.size(), 1u);
  EXPECT_DOUBLE_EQ(bent.violations_per_limit[0], 0.25);
  EXPECT_LE(bent.regularity.ci_low, bent.regularity.value);
  EXPECT_GE(bent.regularity.ci_high, bent.regularity.value);
}

TEST(PerJointMeanError, AveragesEachColumn) {
  Eigen::MatrixXd errors(2, 2);
  errors << 0.1, 0.4, 0.3, 0.0;
  const std::vector<double> mean = PerJointMeanError(errors);
  ASSERT_EQ(mean.size(), 2u);
  EXPECT_DOUBLE_EQ(mean[0], 0.2);
  EXPECT_DOUBLE_EQ(mean[1], 0.2);
}

}  // namespace
}  // namespace posebench::metrics
