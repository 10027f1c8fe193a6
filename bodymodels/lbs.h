// Linear blend skinning exactly as the MSIG paper's Eq. 16, with forward kinematics of the
// canonical skeleton. Templated on the scalar so that Ceres jets give exact derivatives of joint
// and vertex positions with respect to θ (see lbs_test.cpp); double is the everyday instance.
//
// Layout of θ (kNumPoseParameters = 96 values):
//   θ[0]           isotropic scale s of the global similarity (1 in the rest pose)
//   θ[1..4]        global rotation quaternion (w, x, y, z)
//   θ[5..7]        global translation, metres
//   θ[8+4j..11+4j] pose rotation j, quaternion (w, x, y, z), for j = 0 .. kNumPoseRotations-1:
//     j < 20       joint j's rotation relative to its parent's frame (skeleton.h order);
//     j = 20       θ[88..91] the left clavicle (kClavicleLeft): turns the bone ShoulderCenter ->
//                  ShoulderLeft, relative to ShoulderCenter's frame;
//     j = 21       θ[92..95] the right clavicle (kClavicleRight), the same for ShoulderRight.
//   The rest pose θ0 has every quaternion = identity, so T_l(θ0) is a translation.
// Frames: g_j = g_parent R_j and p_j = p_parent + g_parent (r_j - r_parent) (r the rest joints),
// except for the shoulders, whose bone and frame pass through the clavicle rotation C:
// p_ShoulderLeft = p_SC + g_SC C_left (r_ShoulderLeft - r_SC), g_ShoulderLeft = g_SC C_left
// R_ShoulderLeft (SC = ShoulderCenter). So ShoulderCenter's rotation turns the neck and, with the
// clavicles at identity, the collarbones; each clavicle turns one collarbone and its whole arm.
// The neck and the two collarbones can thus follow mocap independently (retarget.h). A θ of the
// older 88-value layout is the same pose with both clavicles at identity.
// Quaternions are normalised before use, so any non-zero 4-vector is a rotation; a fitter should
// keep them on the unit sphere (e.g. a Ceres quaternion manifold).
#pragma once

#include <array>
#include <cmath>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "bodymodels/rig.h"
#include "bodymodels/skeleton.h"

namespace posebench::bodymodels {

// Pose rotations: one per joint (index = joint index) and the two clavicles.
inline constexpr int kClavicleLeft = kNumJoints;
inline constexpr int kClavicleRight = kNumJoints + 1;
inline constexpr int kNumPoseRotations = kNumJoints + 2;
inline constexpr int kNumPoseParameters = 8 + 4 * kNumPoseRotations;
inline constexpr int kScaleParameter = 0;
inline constexpr int kGlobalRotationParameter = 1;
inline constexpr int kTranslationParameter = 5;
// Offset in θ of pose rotation `rotation` (a joint index or kClavicleLeft / kClavicleRight).
constexpr int JointRotationParameter(int rotation) {
  return 8 + 4 * rotation;
}
// The clavicle rotation that turns the bone ending at `joint` (kClavicleLeft for ShoulderLeft,
// kClavicleRight for ShoulderRight), -1 for every other joint.
constexpr int ClavicleRotation(int joint) {
  return joint == static_cast<int>(Joint::kShoulderLeft)    ? kClavicleLeft
         : joint == static_cast<int>(Joint::kShoulderRight) ? kClavicleRight
                                                            : -1;
}
// "HipCenter" .. "FootRight" (JointName) for joints, "ClavicleLeft", "ClavicleRight".
std::string_view PoseRotationName(int rotation);
// The rotation on the other side of the body (MirrorJoint; ClavicleLeft <-> ClavicleRight).
int MirrorPoseRotation(int rotation);

using PoseVector = Eigen::Matrix<double, kNumPoseParameters, 1>;

// θ0: unit scale, identity rotations, zero translation.
PoseVector RestPose();
// Sets pose rotation j (a joint or a clavicle; see the layout above), or the global rotation.
void SetJointRotation(PoseVector& theta, int rotation, const Eigen::Quaterniond& q);
Eigen::Quaterniond JointRotation(const PoseVector& theta, int rotation);
void SetGlobalRotation(PoseVector& theta, const Eigen::Quaterniond& q);

// The affine map x -> A x + b of T_l(θ) T_l^{-1}(θ0) for every limb l (paper Eq. 16's product).
template <typename T>
struct LimbTransforms {
  std::array<Eigen::Matrix<T, 3, 3>, kNumJoints> linear;
  std::array<Eigen::Matrix<T, 3, 1>, kNumJoints> offset;
};

// Rotation matrix of the quaternion (w, x, y, z) at q, normalised first.
template <typename T>
Eigen::Matrix<T, 3, 3> QuaternionMatrix(const T* q) {
  using std::sqrt;
  const T n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  const T w = q[0] / n, x = q[1] / n, y = q[2] / n, z = q[3] / n;
  Eigen::Matrix<T, 3, 3> r;
  const T one(1.0), two(2.0);
  r << one - two * (y * y + z * z), two * (x * y - w * z), two * (x * z + w * y),
      two * (x * y + w * z), one - two * (x * x + z * z), two * (y * z - w * x),
      two * (x * z - w * y), two * (y * z + w * x), one - two * (x * x + y * y);
  return r;
}

// Forward kinematics: limb transforms and posed joint positions (world frame) for θ. Each limb's
// frame is its parent's frame, translated by the rest bone and rotated by the limb's quaternion
// (the shoulders' bone and frame also by their clavicle's, see the layout above); the global
// similarity s R_g (.) + t is applied last. The limbs are the 20 joints: a clavicle has no limb
// of its own, its rotation reaches the skin through the arm limbs it carries.
template <typename T>
void ForwardKinematics(const std::array<Eigen::Vector3f, kNumJoints>& rest_joints_m, const T* theta,
                       LimbTransforms<T>* limbs,
                       std::array<Eigen::Matrix<T, 3, 1>, kNumJoints>* joints_m) {
  using Mat3 = Eigen::Matrix<T, 3, 3>;
  using Vec3 = Eigen::Matrix<T, 3, 1>;
  std::array<Mat3, kNumJoints> g;  // Rotation of each limb's frame, before the global similarity.
  std::array<Vec3, kNumJoints> p;  // Joint positions, before the global similarity.
  const Mat3 global = theta[kScaleParameter] * QuaternionMatrix(theta + kGlobalRotationParameter);
  const Vec3 translation(theta[kTranslationParameter], theta[kTranslationParameter + 1],
                         theta[kTranslationParameter + 2]);
  for (int j = 0; j < kNumJoints; ++j) {
    const auto sj = static_cast<size_t>(j);
    const Mat3 local = QuaternionMatrix(theta + JointRotationParameter(j));
    const Vec3 rest = rest_joints_m[sj].cast<double>().template cast<T>();
    const int parent = JointParent(j);
    if (parent < 0) {
      g[sj] = local;
      p[sj] = rest;
    } else {
      const auto sp = static_cast<size_t>(parent);
      const Vec3 bone = rest - rest_joints_m[sp].cast<double>().template cast<T>();
      const int clavicle = ClavicleRotation(j);
      if (clavicle < 0) {
        g[sj] = g[sp] * local;
        p[sj] = p[sp] + g[sp] * bone;
      } else {
        const Mat3 carried = g[sp] * QuaternionMatrix(theta + JointRotationParameter(clavicle));
        g[sj] = carried * local;
        p[sj] = p[sp] + carried * bone;
      }
    }
    if (limbs != nullptr) {
      limbs->linear[sj] = global * g[sj];
      limbs->offset[sj] = global * (p[sj] - g[sj] * rest) + translation;
    }
    if (joints_m != nullptr) (*joints_m)[sj] = global * p[sj] + translation;
  }
}

// Paper Eq. 16: G(v_j; θ) = Σ_k α_jk T_{l_jk}(θ) T_{l_jk}^{-1}(θ0) p_j.
template <typename T>
Eigen::Matrix<T, 3, 1> SkinVertex(const LimbTransforms<T>& limbs, const Eigen::Vector3f& rest_m,
                                  const VertexWeights& weights) {
  const Eigen::Matrix<T, 3, 1> p = rest_m.cast<double>().template cast<T>();
  Eigen::Matrix<T, 3, 1> out = Eigen::Matrix<T, 3, 1>::Zero();
  for (int k = 0; k < kMaxInfluences; ++k) {
    const int l = weights.joints[static_cast<size_t>(k)];
    if (l < 0) continue;
    const auto sl = static_cast<size_t>(l);
    out += T(static_cast<double>(weights.weights[static_cast<size_t>(k)])) *
           (limbs.linear[sl] * p + limbs.offset[sl]);
  }
  return out;
}

// Posed vertex positions (metres, world frame) of a rest mesh with its rig.
std::vector<Eigen::Vector3f> PoseVertices(const std::vector<Eigen::Vector3f>& rest_positions_m,
                                          const Rig& rig, const PoseVector& theta);
// Posed joint positions (metres, world frame).
std::array<Eigen::Vector3d, kNumJoints> PoseJoints(const Rig& rig, const PoseVector& theta);

}  // namespace posebench::bodymodels
