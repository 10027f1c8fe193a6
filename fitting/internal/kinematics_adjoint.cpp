#include "fitting/internal/kinematics_adjoint.h"

#include <ceres/jet.h>

namespace posebench::fitting::internal {
namespace {

using bodymodels::kNumJoints;
using Jet4 = ceres::Jet<double, 4>;

// Adds Σ_rc adjoint(r, c) ∂R(q)(r, c)/∂q, R = QuaternionMatrix (normalising), times `factor`.
void AddQuaternionGradient(const double* q, const Eigen::Matrix3d& adjoint, double factor,
                           double* gradient) {
  Jet4 jq[4];
  for (int k = 0; k < 4; ++k) jq[k] = Jet4(q[k], k);
  const Eigen::Matrix<Jet4, 3, 3> r = bodymodels::QuaternionMatrix(jq);
  Eigen::Vector4d g = Eigen::Vector4d::Zero();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) g += adjoint(i, j) * r(i, j).v;
  for (int k = 0; k < 4; ++k) gradient[k] += factor * g[k];
}

}  // namespace

void AddForwardKinematicsGradient(const std::array<Eigen::Vector3f, kNumJoints>& rest_joints_m,
                                  const double* theta,
                                  const bodymodels::LimbTransforms<double>& limbs,
                                  const std::array<Eigen::Vector3d, kNumJoints>& joints_m,
                                  const LimbLinearAdjoints& adjoint_linear,
                                  const LimbOffsetAdjoints& adjoint_offset, double* gradient) {
  // Forward quantities, recovered from the outputs: A_l = S G_l, joint_l = S P_l + t with
  // S = s R_global, G_l the limb's rotation and P_l its joint before the global similarity.
  const double s = theta[bodymodels::kScaleParameter];
  const Eigen::Matrix3d rg =
      bodymodels::QuaternionMatrix(theta + bodymodels::kGlobalRotationParameter);
  const Eigen::Matrix3d global = s * rg;
  const Eigen::Matrix3d global_inverse = rg.transpose() / s;
  const Eigen::Vector3d t(theta[bodymodels::kTranslationParameter],
                          theta[bodymodels::kTranslationParameter + 1],
                          theta[bodymodels::kTranslationParameter + 2]);
  std::array<Eigen::Matrix3d, kNumJoints> g;
  std::array<Eigen::Vector3d, kNumJoints> p;
  for (size_t l = 0; l < static_cast<size_t>(kNumJoints); ++l) {
    g[l] = global_inverse * limbs.linear[l];
    p[l] = global_inverse * (joints_m[l] - t);
  }
  // Through A_l = S G_l and b_l = S (P_l - G_l r_l) + t.
  Eigen::Matrix3d adjoint_global = Eigen::Matrix3d::Zero();
  std::array<Eigen::Matrix3d, kNumJoints> adjoint_g;
  std::array<Eigen::Vector3d, kNumJoints> adjoint_p;
  Eigen::Vector3d adjoint_t = Eigen::Vector3d::Zero();
  for (size_t l = 0; l < static_cast<size_t>(kNumJoints); ++l) {
    const Eigen::Vector3d rest = rest_joints_m[l].cast<double>();
    const Eigen::Vector3d local = p[l] - g[l] * rest;
    adjoint_t += adjoint_offset[l];
    adjoint_global += adjoint_linear[l] * g[l].transpose() + adjoint_offset[l] * local.transpose();
    const Eigen::Vector3d back = global.transpose() * adjoint_offset[l];
    adjoint_g[l] = global.transpose() * adjoint_linear[l] - back * rest.transpose();
    adjoint_p[l] = back;
  }
  // Children before parents: G_j = M_j L_j and P_j = P_parent + M_j bone_j, where M_j = G_parent
  // (times the clavicle's rotation C for a shoulder).
  for (int j = kNumJoints - 1; j >= 0; --j) {
    const auto sj = static_cast<size_t>(j);
    const double* q = theta + bodymodels::JointRotationParameter(j);
    const int parent = bodymodels::JointParent(j);
    if (parent < 0) {
      AddQuaternionGradient(q, adjoint_g[sj], 1.0,
                            gradient + bodymodels::JointRotationParameter(j));
      continue;
    }
    const auto sp = static_cast<size_t>(parent);
    const Eigen::Matrix3d local = bodymodels::QuaternionMatrix(q);
    const Eigen::Vector3d bone = (rest_joints_m[sj] - rest_joints_m[sp]).cast<double>();
    const Eigen::Matrix3d m = g[sj] * local.transpose();
    AddQuaternionGradient(q, m.transpose() * adjoint_g[sj], 1.0,
                          gradient + bodymodels::JointRotationParameter(j));
    const Eigen::Matrix3d adjoint_m =
        adjoint_g[sj] * local.transpose() + adjoint_p[sj] * bone.transpose();
    adjoint_p[sp] += adjoint_p[sj];
    const int clavicle = bodymodels::ClavicleRotation(j);
    if (clavicle < 0) {
      adjoint_g[sp] += adjoint_m;
    } else {
      const double* qc = theta + bodymodels::JointRotationParameter(clavicle);
      const Eigen::Matrix3d c = bodymodels::QuaternionMatrix(qc);
      adjoint_g[sp] += adjoint_m * c.transpose();
      AddQuaternionGradient(qc, g[sp].transpose() * adjoint_m, 1.0,
                            gradient + bodymodels::JointRotationParameter(clavicle));
    }
  }
  // The root's P_0 = r_0 is constant. S = s R_global.
  gradient[bodymodels::kScaleParameter] += (adjoint_global.cwiseProduct(rg)).sum();
  AddQuaternionGradient(theta + bodymodels::kGlobalRotationParameter, adjoint_global, s,
                        gradient + bodymodels::kGlobalRotationParameter);
  for (int i = 0; i < 3; ++i) gradient[bodymodels::kTranslationParameter + i] += adjoint_t[i];
}

}  // namespace posebench::fitting::internal
