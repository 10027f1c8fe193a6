#include "methods/joint_proposals.h"

#include <gtest/gtest.h>

#include "bodymodels/parts.h"
#include "bodymodels/skeleton.h"

namespace posebench::methods {
namespace {

TEST(MeanShiftModes, FindsTheCentresOfTwoSymmetricClustersStrongestFirst) {
  // Cluster A: 6 points symmetric about (0, 0, 2), weight 2 each; cluster B: about (1, 0, 2),
  // weight 1. Symmetric clusters far apart (1 m >> b) have their modes at the centres.
  std::vector<Eigen::Vector3d> points;
  std::vector<double> weights;
  for (const Eigen::Vector3d& centre : {Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(1, 0, 2)}) {
    for (int axis = 0; axis < 3; ++axis) {
      for (double s : {-0.01, 0.01}) {
        Eigen::Vector3d p = centre;
        p[axis] += s;
        points.push_back(p);
        weights.push_back(centre.x() == 0.0 ? 2.0 : 1.0);
      }
    }
  }
  const std::vector<Mode> modes = MeanShiftModes(points, weights, 0.05);
  ASSERT_EQ(modes.size(), 2u);
  EXPECT_NEAR((modes[0].position_m - Eigen::Vector3d(0, 0, 2)).norm(), 0.0, 1e-4);
  EXPECT_NEAR((modes[1].position_m - Eigen::Vector3d(1, 0, 2)).norm(), 0.0, 1e-4);
  // Confidence at the centre: sum_i w_i exp(-0.01^2 / 0.05^2) over the 6 points of the cluster.
  EXPECT_NEAR(modes[0].confidence, 12.0 * std::exp(-0.04), 1e-3);
  EXPECT_NEAR(modes[1].confidence, 6.0 * std::exp(-0.04), 1e-3);
}

TEST(MeanShiftModes, NoPointsGiveNoModes) {
  EXPECT_TRUE(MeanShiftModes({}, {}, 0.1).empty());
}

TEST(PushBack, MovesAlongTheViewingRay) {
  const Eigen::Vector3d p(0.3, 0.0, 0.4);  // |p| = 0.5
  const Eigen::Vector3d q = PushBack(p, 0.1);
  EXPECT_NEAR(q.norm(), 0.6, 1e-12);
  EXPECT_NEAR(q.normalized().dot(p.normalized()), 1.0, 1e-12);
}

TEST(JointParts, EveryJointHasPartsAndLeftRightMirror) {
  for (int j = 0; j < kNumJoints; ++j) {
    const auto& parts = JointParts()[static_cast<size_t>(j)];
    ASSERT_FALSE(parts.empty()) << bodymodels::JointName(j);
    const auto& mirrored = JointParts()[static_cast<size_t>(bodymodels::MirrorJoint(j))];
    ASSERT_EQ(parts.size(), mirrored.size());
    for (size_t k = 0; k < parts.size(); ++k) {
      const int m = bodymodels::MirrorBodyPart(parts[k]);
      EXPECT_NE(std::find(mirrored.begin(), mirrored.end(), m), mirrored.end())
          << bodymodels::JointName(j);
    }
  }
}

TEST(ProposeJoints, UsesOnlyPixelsAboveTheThresholdAndPushesBack) {
  // Two pixels: one certainly the head (all four head parts share its probability), one certainly
  // the left hand. The head's proposal is the head pixel pushed back by zeta.
  const std::vector<Eigen::Vector3d> points = {{0, -0.8, 2.0}, {0.4, 0.0, 2.0}};
  std::vector<float> probabilities(2 * kNumParts, 0.0f);
  for (int c : JointParts()[bodymodels::Index(bodymodels::Joint::kHead)])
    probabilities[static_cast<size_t>(c)] = 0.25f;
  probabilities[kNumParts + static_cast<int>(bodymodels::BodyPart::kLeftHand)] = 1.0f;
  std::vector<ProposalParams> params(kNumJoints, {0.5, 0.05, 0.04});
  const auto proposals = ProposeJoints(points, probabilities, params);
  const auto& head = proposals[bodymodels::Index(bodymodels::Joint::kHead)];
  ASSERT_EQ(head.size(), 1u);
  EXPECT_NEAR((head[0].position_m - PushBack(points[0], 0.04)).norm(), 0.0, 1e-9);
  // Weight P * z^2 = 1 * 4 at the mode itself.
  EXPECT_NEAR(head[0].confidence, 4.0, 1e-6);
  const auto& hand = proposals[bodymodels::Index(bodymodels::Joint::kHandLeft)];
  ASSERT_EQ(hand.size(), 1u);
  EXPECT_NEAR((hand[0].position_m - PushBack(points[1], 0.04)).norm(), 0.0, 1e-9);
  EXPECT_TRUE(proposals[bodymodels::Index(bodymodels::Joint::kKneeLeft)].empty());
}

}  // namespace
}  // namespace posebench::methods
