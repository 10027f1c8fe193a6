#include "bodymodels/lbs.h"

#include "core/error.h"
#include "core/thread_pool.h"

namespace posebench::bodymodels {

PoseVector RestPose() {
  PoseVector theta = PoseVector::Zero();
  theta[kScaleParameter] = 1.0;
  theta[kGlobalRotationParameter] = 1.0;
  for (int r = 0; r < kNumPoseRotations; ++r) theta[JointRotationParameter(r)] = 1.0;
  return theta;
}

namespace {
void CheckPoseRotation(int rotation) {
  if (rotation < 0 || rotation >= kNumPoseRotations)
    throw core::Error::Internal(core::StrCat("pose rotation index out of range: ", rotation));
}
}  // namespace

std::string_view PoseRotationName(int rotation) {
  CheckPoseRotation(rotation);
  if (rotation == kClavicleLeft) return "ClavicleLeft";
  if (rotation == kClavicleRight) return "ClavicleRight";
  return JointName(rotation);
}

int MirrorPoseRotation(int rotation) {
  CheckPoseRotation(rotation);
  if (rotation == kClavicleLeft) return kClavicleRight;
  if (rotation == kClavicleRight) return kClavicleLeft;
  return MirrorJoint(rotation);
}

namespace {
void SetQuaternion(PoseVector& theta, int offset, const Eigen::Quaterniond& q) {
  theta[offset] = q.w();
  theta[offset + 1] = q.x();
  theta[offset + 2] = q.y();
  theta[offset + 3] = q.z();
}
}  // namespace

void SetJointRotation(PoseVector& theta, int rotation, const Eigen::Quaterniond& q) {
  CheckPoseRotation(rotation);
  SetQuaternion(theta, JointRotationParameter(rotation), q);
}

Eigen::Quaterniond JointRotation(const PoseVector& theta, int rotation) {
  CheckPoseRotation(rotation);
  const int o = JointRotationParameter(rotation);
  return Eigen::Quaterniond(theta[o], theta[o + 1], theta[o + 2], theta[o + 3]).normalized();
}

void SetGlobalRotation(PoseVector& theta, const Eigen::Quaterniond& q) {
  SetQuaternion(theta, kGlobalRotationParameter, q);
}

std::vector<Eigen::Vector3f> PoseVertices(const std::vector<Eigen::Vector3f>& rest_positions_m,
                                          const Rig& rig, const PoseVector& theta) {
  LimbTransforms<double> limbs;
  ForwardKinematics<double>(rig.joints_m, theta.data(), &limbs, nullptr);
  std::vector<Eigen::Vector3f> out(rest_positions_m.size());
  core::ParallelFor(0, static_cast<int64_t>(out.size()), 4096, [&](int64_t b, int64_t e) {
    for (int64_t v = b; v < e; ++v) {
      const auto sv = static_cast<size_t>(v);
      out[sv] = SkinVertex(limbs, rest_positions_m[sv], rig.weights[sv]).cast<float>();
    }
  });
  return out;
}

std::array<Eigen::Vector3d, kNumJoints> PoseJoints(const Rig& rig, const PoseVector& theta) {
  std::array<Eigen::Vector3d, kNumJoints> joints;
  ForwardKinematics<double>(rig.joints_m, theta.data(), nullptr, &joints);
  return joints;
}

}  // namespace posebench::bodymodels
