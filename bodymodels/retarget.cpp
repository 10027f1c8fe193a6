#include "bodymodels/retarget.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "core/data_paths.h"
#include "core/error.h"

namespace posebench::bodymodels {
namespace {

// Rotation R minimising sum_i |R u_i - t_i|^2 (Kabsch, with the reflection fixed).
Eigen::Matrix3d Kabsch(const std::vector<Eigen::Vector3d>& u,
                       const std::vector<Eigen::Vector3d>& t) {
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < u.size(); ++i) h += t[i] * u[i].transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

std::vector<int> Children(int joint) {
  std::vector<int> children;
  for (int j = 0; j < kNumJoints; ++j)
    if (JointParent(j) == joint) children.push_back(j);
  return children;
}

}  // namespace

const RetargetMap& CmuRetargetMap() {
  static const RetargetMap map{
      "cmu31", {"Hips",        "Spine",      "Neck",      "Head",      "LeftArm",
                "LeftForeArm", "LeftHand",   "LFingers",  "RightArm",  "RightForeArm",
                "RightHand",   "RFingers",   "LeftUpLeg", "LeftLeg",   "LeftFoot",
                "LeftToeBase", "RightUpLeg", "RightLeg",  "RightFoot", "RightToeBase"}};
  return map;
}

const RetargetMap& BoxingRetargetMap() {
  static const RetargetMap map{
      "boxing21", {"Hips",       "Chest",          "Neck",          "Head",          "LeftShoulder",
                   "LeftElbow",  "LeftWrist",      "LeftWrist_End", "RightShoulder", "RightElbow",
                   "RightWrist", "RightWrist_End", "LeftHip",       "LeftKnee",      "LeftAnkle",
                   "LeftToes",   "RightHip",       "RightKnee",     "RightAnkle",    "RightToes"}};
  return map;
}

const RetargetMap& DetectRetargetMap(const BvhMotion& motion) {
  for (const RetargetMap* map : {&CmuRetargetMap(), &BoxingRetargetMap()}) {
    bool all = true;
    for (const auto& name : map->bvh_joint) all &= motion.FindJoint(name) >= 0;
    if (all) return *map;
  }
  throw core::Error::BadInput(motion.source,
                              "unknown skeleton topology (neither CMU 31-joint nor Boxing 21-joint "
                              "joint names)");
}

MotionClip Retarget(const BvhMotion& motion, const RetargetMap& map, const Rig& rig,
                    const std::string& name) {
  std::array<int, kNumJoints> source;
  for (int j = 0; j < kNumJoints; ++j) {
    source[static_cast<size_t>(j)] = motion.FindJoint(map.bvh_joint[static_cast<size_t>(j)]);
    if (source[static_cast<size_t>(j)] < 0)
      throw core::Error::BadInput(
          motion.source, core::StrCat("no joint named '", map.bvh_joint[static_cast<size_t>(j)],
                                      "' for ", map.topology));
  }
  std::array<Eigen::Vector3d, kNumJoints> rest;
  for (int j = 0; j < kNumJoints; ++j)
    rest[static_cast<size_t>(j)] = rig.joints_m[static_cast<size_t>(j)].cast<double>();
  auto at = [](const auto& a, int j) -> const Eigen::Vector3d& {
    return a[static_cast<size_t>(j)];
  };
  // Units: the ratio of the left leg's length (hip-knee-ankle) in the rig and in the BVH rest pose.
  const std::vector<Eigen::Vector3d> bvh_rest = motion.GlobalPositions(-1);
  auto leg = [&](const auto& p, auto index) {
    return (p[index(Index(Joint::kHipLeft))] - p[index(Index(Joint::kKneeLeft))]).norm() +
           (p[index(Index(Joint::kKneeLeft))] - p[index(Index(Joint::kAnkleLeft))]).norm();
  };
  const double bvh_leg =
      leg(bvh_rest, [&](int j) { return static_cast<size_t>(source[static_cast<size_t>(j)]); });
  const double rig_leg = leg(rest, [](int j) { return static_cast<size_t>(j); });
  if (!(bvh_leg > 0.0)) throw core::Error::BadInput(motion.source, "legs have zero length");
  const double scale = rig_leg / bvh_leg;

  MotionClip clip;
  clip.name = name;
  clip.frame_time_s = motion.frame_time_s;
  clip.poses.reserve(motion.frames.size());
  for (size_t f = 0; f < motion.frames.size(); ++f) {
    const std::vector<Eigen::Vector3d> positions = motion.GlobalPositions(static_cast<int>(f));
    std::array<Eigen::Vector3d, kNumJoints> target;
    for (int j = 0; j < kNumJoints; ++j)
      target[static_cast<size_t>(j)] =
          scale * positions[static_cast<size_t>(source[static_cast<size_t>(j)])];
    PoseVector theta = RestPose();
    std::array<Eigen::Matrix3d, kNumJoints> global;
    for (int j = 0; j < kNumJoints; ++j) {
      const int parent = JointParent(j);
      const Eigen::Matrix3d parent_global =
          parent < 0 ? Eigen::Matrix3d::Identity() : global[static_cast<size_t>(parent)];
      std::vector<int> children = Children(j);
      // The spine's own rotation includes the torso's twist: fit it to the shoulders as well as to
      // ShoulderCenter, so the chest turns with the shoulders instead of shearing against them.
      if (j == Index(Joint::kSpine))
        children = {Index(Joint::kShoulderCenter), Index(Joint::kShoulderLeft),
                    Index(Joint::kShoulderRight)};
      Eigen::Matrix3d g = parent_global;
      if (children.size() == 1) {
        const int c = children[0];
        const Eigen::Vector3d from = parent_global * (at(rest, c) - at(rest, j));
        const Eigen::Vector3d to = at(target, c) - at(target, j);
        if (from.norm() > 1e-9 && to.norm() > 1e-9)
          g = Eigen::Quaterniond::FromTwoVectors(from, to).toRotationMatrix() * parent_global;
      } else if (children.size() > 1) {
        std::vector<Eigen::Vector3d> u, t;
        for (int c : children) {
          const Eigen::Vector3d a = parent_global * (at(rest, c) - at(rest, j));
          const Eigen::Vector3d b = at(target, c) - at(target, j);
          if (a.norm() < 1e-9 || b.norm() < 1e-9) continue;
          u.push_back(a.normalized());
          t.push_back(b.normalized());
        }
        if (u.size() >= 2) g = Kabsch(u, t) * parent_global;
      }
      global[static_cast<size_t>(j)] = g;
      SetJointRotation(theta, j, Eigen::Quaterniond(parent_global.transpose() * g).normalized());
    }
    const Eigen::Vector3d translation = at(target, 0) - at(rest, 0);
    for (int k = 0; k < 3; ++k) theta[kTranslationParameter + k] = translation[k];
    clip.poses.push_back(theta);
    clip.targets_m.push_back(target);
  }
  return clip;
}

const std::vector<std::string>& MocapClipIds() {
  static const std::vector<std::string> ids = {"bvh_01_01", "bvh_01_03", "bvh_boxing_toes"};
  return ids;
}

MotionClip LoadMocapClip(const std::string& id, const Rig& rig) {
  const BvhMotion motion = ReadBvhFile(core::RequireDataFile(id));
  return Retarget(motion, DetectRetargetMap(motion), rig, id);
}

}  // namespace posebench::bodymodels
