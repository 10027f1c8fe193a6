// The reverse pass of bodymodels::ForwardKinematics: given dE/dA_l and dE/db_l for every limb
// transform x -> A_l x + b_l (lbs.h's LimbTransforms), dE/dθ. Exact, and a few thousand flops
// instead of a forward pass in 96-wide jets; the quaternions' normalisation and rotation matrices
// are still differentiated by jets through lbs.h's QuaternionMatrix.
#pragma once

#include <array>

#include <Eigen/Core>

#include "bodymodels/lbs.h"

namespace posebench::fitting::internal {

using LimbLinearAdjoints = std::array<Eigen::Matrix3d, bodymodels::kNumJoints>;
using LimbOffsetAdjoints = std::array<Eigen::Vector3d, bodymodels::kNumJoints>;

// `limbs` and `joints_m` are ForwardKinematics<double>'s outputs for θ; the gradient (96 values)
// is added to `gradient`.
void AddForwardKinematicsGradient(
    const std::array<Eigen::Vector3f, bodymodels::kNumJoints>& rest_joints_m, const double* theta,
    const bodymodels::LimbTransforms<double>& limbs,
    const std::array<Eigen::Vector3d, bodymodels::kNumJoints>& joints_m,
    const LimbLinearAdjoints& adjoint_linear, const LimbOffsetAdjoints& adjoint_offset,
    double* gradient);

}  // namespace posebench::fitting::internal
