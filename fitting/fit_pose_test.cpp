#include "fitting/fit_pose.h"

#include <cstring>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/log.h"
#include "fitting/initial_pose.h"
#include "fitting/internal/synthetic_frame.h"

namespace posebench::fitting {
namespace {

using internal::MakeSyntheticFrame;
using internal::SyntheticFrame;

const FitBody& Body() {
  return internal::TestCapsuleBody();
}

const GaussianPosePrior& Prior() {
  static const GaussianPosePrior prior = internal::ProceduralPosePrior(Body(), 300);
  return prior;
}

double WorstJointError(const FitResult& fit, const SyntheticFrame& frame) {
  double worst = 0.0;
  for (size_t j = 0; j < fit.joints_m.size(); ++j)
    worst = std::max(worst, (fit.joints_m[j] - frame.joints_m[j]).norm());
  return worst;
}

// The defaults, without ICP and with fewer correspondences used (the sanitised tests' speed).
FitOptions NoIcp() {
  FitOptions options;
  options.icp_iterations = 0;
  options.max_correspondences = 500;
  return options;
}

TEST(FitPose, ExactCorrespondencesRecoverEveryJointWithinOneCentimetre) {
  for (int64_t item : {5000, 5002}) {
    const SyntheticFrame frame = MakeSyntheticFrame(Body(), item, 1500, 0.0, 1);
    const FitResult fit = FitPose(Body(), frame.correspondences, Prior(), NoIcp());
    EXPECT_NE(fit.summary.status, FitStatus::kFailed) << fit.summary.message;
    EXPECT_LT(fit.summary.final_energy, fit.summary.initial_energy);
    EXPECT_LT(WorstJointError(fit, frame), 0.01) << "pose " << item;
    EXPECT_NEAR(fit.theta[bodymodels::kScaleParameter], 1.0, 0.01);
    std::printf("pose %lld: worst joint %.2f mm, %d iterations, %.1f ms (sanitized build)\n",
                static_cast<long long>(item), 1e3 * WorstJointError(fit, frame),
                fit.summary.iterations, 1e3 * fit.summary.elapsed_s);
  }
}

TEST(FitPose, ThirtyPercentWrongCorrespondencesStillWithinThreeCentimetres) {
  for (int64_t item : {5003, 5004}) {
    const SyntheticFrame frame = MakeSyntheticFrame(Body(), item, 1500, 0.3, 2);
    const FitResult fit = FitPose(Body(), frame.correspondences, Prior(), NoIcp());
    EXPECT_NE(fit.summary.status, FitStatus::kFailed) << fit.summary.message;
    EXPECT_LT(WorstJointError(fit, frame), 0.03) << "pose " << item;
    std::printf("pose %lld, 30%% outliers: worst joint %.2f mm, %d iterations\n",
                static_cast<long long>(item), 1e3 * WorstJointError(fit, frame),
                fit.summary.iterations);
  }
}

TEST(FitPose, ArticulatedIcpNeverRaisesTheEnergy) {
  const SyntheticFrame frame = MakeSyntheticFrame(Body(), 5005, 800, 0.3, 3);
  FitOptions options = NoIcp();
  options.icp_iterations = 4;
  const FitResult fit =
      FitPose(Body(), frame.correspondences, Prior(), options, frame.depth_points_m);
  ASSERT_FALSE(fit.summary.icp_rounds.empty());
  double previous = fit.summary.icp_initial_energy;
  for (const IcpRound& round : fit.summary.icp_rounds) {
    if (round.accepted) {
      EXPECT_LE(round.energy, previous);
      previous = round.energy;
    }
  }
  // Only the last round may be refused, and it ends ICP.
  for (size_t r = 0; r + 1 < fit.summary.icp_rounds.size(); ++r)
    EXPECT_TRUE(fit.summary.icp_rounds[r].accepted);
  EXPECT_LE(fit.summary.final_energy, fit.summary.icp_initial_energy);
  std::printf("ICP: %zu rounds, energy %.4g -> %.4g, worst joint %.2f mm\n",
              fit.summary.icp_rounds.size(), fit.summary.icp_initial_energy,
              fit.summary.final_energy, 1e3 * WorstJointError(fit, frame));
}

TEST(FitPose, TooFewCorrespondencesIsAStatusNotAnError) {
  const SyntheticFrame frame = MakeSyntheticFrame(Body(), 5006, kPoseDegreesOfFreedom - 1, 0.0, 1);
  ASSERT_EQ(frame.correspondences.size(), static_cast<size_t>(kPoseDegreesOfFreedom - 1));
  FitResult fit;
  ASSERT_NO_THROW(fit = FitPose(Body(), frame.correspondences, Prior(), NoIcp()));
  EXPECT_EQ(fit.summary.status, FitStatus::kTooFewCorrespondences);
  EXPECT_EQ(FitStatusName(fit.summary.status), "too_few_correspondences");
  EXPECT_TRUE(fit.theta.allFinite());
  // Unusable correspondences (behind the camera, zero weight) do not count.
  std::vector<Correspondence> padded = frame.correspondences;
  for (int i = 0; i < 100; ++i) padded.push_back({Eigen::Vector3d(0, 0, -1), 0, 1.0});
  for (int i = 0; i < 100; ++i) padded.push_back({Eigen::Vector3d(0, 0, 2), 0, 0.0});
  EXPECT_EQ(FitPose(Body(), padded, Prior(), NoIcp()).summary.status,
            FitStatus::kTooFewCorrespondences);
  EXPECT_EQ(FitPose(Body(), {}, Prior(), NoIcp()).summary.status,
            FitStatus::kTooFewCorrespondences);
}

TEST(FitPose, AVertexOutsideTheBodyIsABadInputError) {
  SyntheticFrame frame = MakeSyntheticFrame(Body(), 5007, 200, 0.0, 1);
  frame.correspondences[17].vertex = static_cast<uint32_t>(Body().num_vertices());
  try {
    FitPose(Body(), frame.correspondences, Prior(), NoIcp());
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput);
    EXPECT_NE(std::string(e.what()).find("correspondences[17].vertex"), std::string::npos);
  }
  FitOptions bad = NoIcp();
  bad.geman_mcclure_scale_m = 0.0;
  EXPECT_THROW(FitPose(Body(), {}, Prior(), bad), core::Error);
}

TEST(FitPose, SameInputGivesIdenticalTheta) {
  const SyntheticFrame frame = MakeSyntheticFrame(Body(), 5008, 400, 0.2, 4);
  FitOptions options = NoIcp();
  options.icp_iterations = 1;
  const FitResult a =
      FitPose(Body(), frame.correspondences, Prior(), options, frame.depth_points_m);
  const FitResult b =
      FitPose(Body(), frame.correspondences, Prior(), options, frame.depth_points_m);
  EXPECT_EQ(std::memcmp(a.theta.data(), b.theta.data(), sizeof(double) * a.theta.size()), 0);
  EXPECT_EQ(a.summary.iterations, b.summary.iterations);
}

TEST(InitialPose, ScalesAndAlignsTheMeanPoseToThePoints) {
  SyntheticFrame frame = MakeSyntheticFrame(Body(), 5009, 1000, 0.3, 5);
  const Eigen::Vector3d centre(0.0, 0.0, 3.0);
  for (auto& c : frame.correspondences) c.point_m = centre + 1.2 * (c.point_m - centre);
  const bodymodels::PoseVector theta = InitialPose(Body().body(), frame.correspondences, Prior());
  EXPECT_NEAR(theta[bodymodels::kScaleParameter], 1.2, 0.12);
  const Eigen::Quaterniond truth(frame.theta[1], frame.theta[2], frame.theta[3], frame.theta[4]);
  const Eigen::Quaterniond found(theta[1], theta[2], theta[3], theta[4]);
  EXPECT_LT(truth.angularDistance(found), 0.25);
  const Eigen::Vector3d hip_truth = centre + 1.2 * (frame.joints_m[0] - centre);
  EXPECT_LT((bodymodels::PoseJoints(Body().body().rig, theta)[0] - hip_truth).norm(), 0.1);
}

}  // namespace
}  // namespace posebench::fitting
