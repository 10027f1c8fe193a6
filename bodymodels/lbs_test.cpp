#include "bodymodels/lbs.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "bodymodels/internal/test_bodies.h"
#include "core/error.h"
#include "core/rng.h"

namespace posebench::bodymodels {
namespace {

using internal::TestCapsuleBody;
using internal::TestMakeHumanBody;

TEST(Lbs, RestPoseReproducesTheRestMesh) {
  const BodyModel& body = TestMakeHumanBody();
  const auto posed = PoseVertices(body.rest_mesh.positions, body.rig, RestPose());
  float worst = 0.0f;
  for (size_t v = 0; v < posed.size(); ++v)
    worst = std::max(worst, (posed[v] - body.rest_mesh.positions[v]).norm());
  EXPECT_LT(worst, 1e-6f);
  const auto joints = PoseJoints(body.rig, RestPose());
  for (int j = 0; j < kNumJoints; ++j)
    EXPECT_LT(
        (joints[static_cast<size_t>(j)] - body.rig.joints_m[static_cast<size_t>(j)].cast<double>())
            .norm(),
        1e-6);
}

TEST(Lbs, GlobalSimilarityMovesEveryVertexRigidly) {
  const BodyModel& body = TestCapsuleBody();
  PoseVector theta = RestPose();
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  theta[kScaleParameter] = 1.3;
  SetGlobalRotation(theta, q);
  theta.segment<3>(kTranslationParameter) = Eigen::Vector3d(0.1, -0.2, 2.0);
  const auto posed = PoseVertices(body.rest_mesh.positions, body.rig, theta);
  for (size_t v = 0; v < posed.size(); v += 97) {
    const Eigen::Vector3d expected =
        1.3 * (q * body.rest_mesh.positions[v].cast<double>()) + Eigen::Vector3d(0.1, -0.2, 2.0);
    EXPECT_LT((posed[v].cast<double>() - expected).norm(), 1e-5);
  }
}

TEST(Lbs, RotatingTheElbowMovesOnlyTheForearmChain) {
  const BodyModel& body = TestCapsuleBody();
  PoseVector theta = RestPose();
  SetJointRotation(theta, Index(Joint::kElbowLeft),
                   Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ())));
  const auto joints = PoseJoints(body.rig, theta);
  const auto& rest = body.rig.joints_m;
  for (int j = 0; j < kNumJoints; ++j) {
    const bool moves = j == Index(Joint::kWristLeft) || j == Index(Joint::kHandLeft);
    const double moved =
        (joints[static_cast<size_t>(j)] - rest[static_cast<size_t>(j)].cast<double>()).norm();
    if (moves)
      EXPECT_GT(moved, 0.05) << JointName(j);
    else
      EXPECT_LT(moved, 1e-9) << JointName(j);
  }
  // The forearm keeps its length and turns by 90 degrees about z.
  const Eigen::Vector3d before = (rest[6] - rest[5]).cast<double>();
  const Eigen::Vector3d after = joints[6] - joints[5];
  EXPECT_NEAR(after.norm(), before.norm(), 1e-9);
  EXPECT_NEAR(after.dot(before), 0.0, 1e-9);
}

TEST(Lbs, TheLeftClavicleTurnsTheCollarboneAndCarriesTheWholeLeftArmRigidly) {
  const BodyModel& body = TestCapsuleBody();
  PoseVector theta = RestPose();
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.5, Eigen::Vector3d(0.2, 0.3, 1.0).normalized()));
  SetJointRotation(theta, Index(Joint::kElbowLeft),
                   Eigen::Quaterniond(Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitX())));
  const auto before = PoseJoints(body.rig, theta);
  SetJointRotation(theta, kClavicleLeft, q);
  const auto after = PoseJoints(body.rig, theta);
  const auto centre = static_cast<size_t>(Index(Joint::kShoulderCenter));
  for (int j = 0; j < kNumJoints; ++j) {
    const auto sj = static_cast<size_t>(j);
    const bool left_arm = j == Index(Joint::kShoulderLeft) || j == Index(Joint::kElbowLeft) ||
                          j == Index(Joint::kWristLeft) || j == Index(Joint::kHandLeft);
    // The left arm turns by q about ShoulderCenter (whose frame is the world frame here).
    const Eigen::Vector3d expected =
        left_arm ? Eigen::Vector3d(before[centre] + q * (before[sj] - before[centre])) : before[sj];
    EXPECT_LT((after[sj] - expected).norm(), 1e-9) << JointName(j);
    if (left_arm) {
      EXPECT_GT((after[sj] - before[sj]).norm(), 0.02) << JointName(j);
    }
  }
  // The upper-arm limb's skin moves with it; the collar region (ShoulderCenter's limb) does not.
  LimbTransforms<double> limbs;
  ForwardKinematics<double>(body.rig.joints_m, theta.data(), &limbs, nullptr);
  const auto shoulder = static_cast<size_t>(Index(Joint::kShoulderLeft));
  EXPECT_LT((limbs.linear[shoulder] - q.toRotationMatrix()).norm(), 1e-12);
  EXPECT_LT((limbs.linear[centre] - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(Lbs, PoseRotationsNameAndMirrorTheClavicles) {
  EXPECT_EQ(kNumPoseParameters, 96);
  EXPECT_EQ(JointRotationParameter(kClavicleLeft), 88);
  EXPECT_EQ(JointRotationParameter(kClavicleRight), 92);
  EXPECT_EQ(PoseRotationName(kClavicleLeft), "ClavicleLeft");
  EXPECT_EQ(PoseRotationName(Index(Joint::kElbowRight)), "ElbowRight");
  EXPECT_EQ(MirrorPoseRotation(kClavicleLeft), kClavicleRight);
  EXPECT_EQ(MirrorPoseRotation(Index(Joint::kHipLeft)), Index(Joint::kHipRight));
  EXPECT_EQ(ClavicleRotation(Index(Joint::kShoulderRight)), kClavicleRight);
  EXPECT_EQ(ClavicleRotation(Index(Joint::kHead)), -1);
  EXPECT_THROW(JointRotation(RestPose(), kNumPoseRotations), core::Error);
}

TEST(Lbs, JetDerivativesMatchCentralDifferences) {
  using Jet = ceres::Jet<double, kNumPoseParameters>;
  const BodyModel& body = TestCapsuleBody();
  core::Rng rng = core::Rng::ForItem(1, core::RngStream::kTest, 0);
  PoseVector theta = RestPose();
  for (int i = 0; i < kNumPoseParameters; ++i) theta[i] += rng.Uniform(-0.3, 0.3);
  std::array<Jet, kNumPoseParameters> x;
  for (int i = 0; i < kNumPoseParameters; ++i) x[static_cast<size_t>(i)] = Jet(theta[i], i);
  LimbTransforms<Jet> limbs;
  std::array<Eigen::Matrix<Jet, 3, 1>, kNumJoints> joints;
  ForwardKinematics<Jet>(body.rig.joints_m, x.data(), &limbs, &joints);
  const size_t vertex = body.rest_mesh.num_vertices() / 3;
  const Eigen::Matrix<Jet, 3, 1> skinned =
      SkinVertex(limbs, body.rest_mesh.positions[vertex], body.rig.weights[vertex]);
  auto evaluate = [&](const PoseVector& t) {
    LimbTransforms<double> l;
    std::array<Eigen::Vector3d, kNumJoints> p;
    ForwardKinematics<double>(body.rig.joints_m, t.data(), &l, &p);
    return std::make_pair(
        p[static_cast<size_t>(Index(Joint::kHandLeft))],
        SkinVertex(l, body.rest_mesh.positions[vertex], body.rig.weights[vertex]));
  };
  const double h = 1e-6;
  double worst = 0.0;
  for (int i = 0; i < kNumPoseParameters; ++i) {
    PoseVector plus = theta, minus = theta;
    plus[i] += h;
    minus[i] -= h;
    const auto [hand_plus, vertex_plus] = evaluate(plus);
    const auto [hand_minus, vertex_minus] = evaluate(minus);
    const Eigen::Vector3d hand_fd = (hand_plus - hand_minus) / (2 * h);
    const Eigen::Vector3d vertex_fd = (vertex_plus - vertex_minus) / (2 * h);
    for (int k = 0; k < 3; ++k) {
      worst = std::max(
          worst,
          std::abs(joints[static_cast<size_t>(Index(Joint::kHandLeft))][k].v[i] - hand_fd[k]));
      worst = std::max(worst, std::abs(skinned[k].v[i] - vertex_fd[k]));
    }
  }
  EXPECT_LT(worst, 1e-6);
}

}  // namespace
}  // namespace posebench::bodymodels
