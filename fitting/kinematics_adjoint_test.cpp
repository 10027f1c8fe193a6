#include "fitting/internal/kinematics_adjoint.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "bodymodels/capsule_body.h"
#include "core/rng.h"

namespace posebench::fitting::internal {
namespace {

using bodymodels::kNumJoints;
using bodymodels::kNumPoseParameters;

TEST(KinematicsAdjoint, MatchesJetsThroughTheForwardKinematics) {
  const bodymodels::BodyModel body = bodymodels::MakeCapsuleBody({.grid_step_m = 0.05});
  core::Rng rng = core::Rng::ForItem(8, core::RngStream::kTest, 0);
  bodymodels::PoseVector theta = bodymodels::RestPose();
  for (int i = 0; i < kNumPoseParameters; ++i) theta[i] += rng.Uniform(-0.4, 0.4);
  theta[bodymodels::kScaleParameter] = 1.2;
  LimbLinearAdjoints adjoint_linear;
  LimbOffsetAdjoints adjoint_offset;
  for (int l = 0; l < kNumJoints; ++l) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) adjoint_linear[static_cast<size_t>(l)](r, c) = rng.Normal();
      adjoint_offset[static_cast<size_t>(l)][r] = rng.Normal();
    }
  }
  bodymodels::LimbTransforms<double> limbs;
  std::array<Eigen::Vector3d, kNumJoints> joints;
  bodymodels::ForwardKinematics<double>(body.rig.joints_m, theta.data(), &limbs, &joints);
  bodymodels::PoseVector gradient = bodymodels::PoseVector::Zero();
  AddForwardKinematicsGradient(body.rig.joints_m, theta.data(), limbs, joints, adjoint_linear,
                               adjoint_offset, gradient.data());

  using Jet = ceres::Jet<double, kNumPoseParameters>;
  std::array<Jet, kNumPoseParameters> x;
  for (int i = 0; i < kNumPoseParameters; ++i) x[static_cast<size_t>(i)] = Jet(theta[i], i);
  bodymodels::LimbTransforms<Jet> jet_limbs;
  bodymodels::ForwardKinematics<Jet>(body.rig.joints_m, x.data(), &jet_limbs, nullptr);
  Eigen::Matrix<double, kNumPoseParameters, 1> expected =
      Eigen::Matrix<double, kNumPoseParameters, 1>::Zero();
  for (size_t l = 0; l < static_cast<size_t>(kNumJoints); ++l) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) expected += adjoint_linear[l](r, c) * jet_limbs.linear[l](r, c).v;
      expected += adjoint_offset[l][r] * jet_limbs.offset[l][r].v;
    }
  }
  for (int i = 0; i < kNumPoseParameters; ++i)
    EXPECT_NEAR(gradient[i], expected[i], 1e-9 * std::max(1.0, std::abs(expected[i]))) << i;
}

}  // namespace
}  // namespace posebench::fitting::internal
