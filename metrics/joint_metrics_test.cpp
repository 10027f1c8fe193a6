#include "metrics/joint_metrics.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "core/error.h"

namespace posebench::metrics {
namespace {

const double kNan = std::numeric_limits<double>::quiet_NaN();

// Two frames of three joints; predictions offset along x by hand-chosen amounts.
struct Fixture {
  std::vector<JointSet> truth;
  std::vector<JointSet> predicted;
  Fixture() {
    JointSet gt(3, 3);
    gt << 0, 0, 2, 0.5, 0, 2, 0, 0.5, 2;
    truth = {gt, gt};
    JointSet p0 = gt;
    p0(0, 0) += 0.05;  // errors 0.05, 0.00, 0.20
    p0(2, 0) += 0.20;
    JointSet p1 = gt;
    p1(0, 0) += 0.12;  // errors 0.12, 0.08, missing
    p1(1, 0) += 0.08;
    p1.row(2).setConstant(kNan);
    predicted = {p0, p1};
  }
};

TEST(JointErrors, AreEuclideanWithMissingJointsInfinite) {
  const Fixture f;
  const Eigen::MatrixXd e = JointErrors(f.truth, f.predicted);
  EXPECT_NEAR(e(0, 0), 0.05, 1e-12);
  EXPECT_NEAR(e(0, 1), 0.00, 1e-12);
  EXPECT_NEAR(e(0, 2), 0.20, 1e-12);
  EXPECT_NEAR(e(1, 1), 0.08, 1e-12);
  EXPECT_TRUE(std::isinf(e(1, 2)));
}

TEST(WorstJoint, CountsFramesWhoseLargestErrorIsWithinTheThreshold) {
  const Fixture f;
  const Eigen::MatrixXd e = JointErrors(f.truth, f.predicted);
  // Frame 0's worst joint is 0.20 m off; frame 1 has a missing joint, so it is never correct.
  EXPECT_EQ(WorstJointCurve(e, std::vector<double>{0.1, 0.2, 0.3}),
            (std::vector<double>{0.0, 0.5, 0.5}));
  EXPECT_DOUBLE_EQ(WorstJointAccuracy(e, 0.25).value, 0.5);
}

TEST(JointAccuracy, PerJointAndPooledFractionsWithin10cm) {
  const Fixture f;
  const Eigen::MatrixXd e = JointErrors(f.truth, f.predicted);
  EXPECT_EQ(PerJointAccuracy(e, 0.1), (std::vector<double>{0.5, 1.0, 0.0}));
  EXPECT_DOUBLE_EQ(JointAccuracy(e, 0.1).value, 3.0 / 6.0);
  const std::vector<double> medians = PerJointMedianError(e);
  EXPECT_NEAR(medians[0], 0.085, 1e-12);
  EXPECT_NEAR(medians[1], 0.04, 1e-12);
  EXPECT_TRUE(std::isinf(medians[2]));
}

TEST(MeanSumJointError, IsTheMeanOverFramesOfTheSummedErrors) {
  Fixture f;
  f.predicted[1].row(2) = f.truth[1].row(2);
  f.predicted[1](2, 2) += 0.3;  // Frame 1: 0.12 + 0.08 + 0.30 = 0.50; frame 0: 0.25.
  const Eigen::MatrixXd e = JointErrors(f.truth, f.predicted);
  EXPECT_NEAR(MeanSumJointError(e).value, (0.25 + 0.50) / 2.0, 1e-12);
}

TEST(JointErrors, MismatchedCountsAreBadInput) {
  const Fixture f;
  EXPECT_THROW(JointErrors(f.truth, std::vector<JointSet>{f.predicted[0]}), core::Error);
  std::vector<JointSet> short_predictions = f.predicted;
  short_predictions[1] = JointSet::Zero(2, 3);
  EXPECT_THROW(JointErrors(f.truth, short_predictions), core::Error);
}

TEST(AveragePrecision, MatchesAHandComputedRanking) {
  // One joint, three frames, ground truth at the origin.
  std::vector<JointSet> truth(3, JointSet::Zero(1, 3));
  const Eigen::Vector3d hit(0.05, 0, 0);
  const Eigen::Vector3d miss(0.5, 0, 0);
  const std::vector<JointProposal> proposals = {
      {0, 0, hit, 0.9},   // TP
      {1, 0, miss, 0.8},  // FP
      {0, 0, hit, 0.7},   // FP: frame 0 already matched
      {2, 0, hit, 0.6},   // TP
  };
  // Precision 1, 1/2, 1/3, 1/2 at recall 1/3, 1/3, 1/3, 2/3; envelope 1, .5, .5, .5 -> AP = 1/3 +
  // 1/6.
  const std::vector<double> ap = AveragePrecisionPerJoint(truth, VisibilityMask(), proposals);
  ASSERT_EQ(ap.size(), 1u);
  EXPECT_NEAR(ap[0], 0.5, 1e-12);
  EXPECT_NEAR(MeanAveragePrecision(truth, VisibilityMask(), proposals).value, 0.5, 1e-12);
}

TEST(AveragePrecision, InvisibleJointsAreNeitherMissedNorFalsePositives) {
  std::vector<JointSet> truth(2, JointSet::Zero(1, 3));
  VisibilityMask visible(2, 1);
  visible << true, false;
  const std::vector<JointProposal> proposals = {{0, 0, Eigen::Vector3d::Zero(), 0.5},
                                                {1, 0, Eigen::Vector3d(3, 0, 0), 0.9}};
  EXPECT_NEAR(AveragePrecisionPerJoint(truth, visible, proposals)[0], 1.0, 1e-12);
  visible << false, false;
  EXPECT_TRUE(std::isnan(AveragePrecisionPerJoint(truth, visible, proposals)[0]));
}

TEST(AveragePrecision, PerfectRegressionGivesOneAndOutOfRangeProposalsAreRefused) {
  const Fixture f;
  EXPECT_NEAR(
      MeanAveragePrecision(f.truth, VisibilityMask(), ProposalsFromJointSets(f.truth)).value, 1.0,
      1e-12);
  const std::vector<JointProposal> bad = {{5, 0, Eigen::Vector3d::Zero(), 1.0}};
  EXPECT_THROW(AveragePrecisionPerJoint(f.truth, VisibilityMask(), bad), core::Error);
}

}  // namespace
}  // namespace posebench::metrics
