#include "bodymodels/retarget.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "core/data_paths.h"
#include "core/error.h"

namespace posebench::bodymodels {
namespace {

using Eigen::Matrix3d;
using Eigen::Matrix4d;
using Eigen::Vector3d;
using Eigen::Vector4d;

Matrix3d Skew(const Vector3d& v) {
  Matrix3d k;
  k << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return k;
}

// The smallest rotation taking unit vector a onto unit vector b (Rodrigues). Opposite vectors
// give a half turn about a fixed axis perpendicular to a, so the result is always defined.
Matrix3d SmallestRotation(const Vector3d& a, const Vector3d& b) {
  const double c = a.dot(b);
  if (c < -1.0 + 1e-10) {
    const Vector3d other = std::abs(a.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
    const Vector3d n = a.cross(other).normalized();
    return 2.0 * n * n.transpose() - Matrix3d::Identity();
  }
  const Matrix3d k = Skew(a.cross(b));
  return Matrix3d::Identity() + k + k * k / (1.0 + c);
}

// Eigenvector of the largest eigenvalue of a symmetric 4x4 matrix, by cyclic Jacobi rotations
// (a fixed number of sweeps converges far below double precision for 4x4).
Vector4d LargestEigenvector(Matrix4d a) {
  Matrix4d v = Matrix4d::Identity();
  for (int sweep = 0; sweep < 12; ++sweep) {
    double off = 0.0;
    for (int p = 0; p < 4; ++p)
      for (int q = p + 1; q < 4; ++q) off += a(p, q) * a(p, q);
    if (off < 1e-30) break;
    for (int p = 0; p < 4; ++p)
      for (int q = p + 1; q < 4; ++q) {
        if (std::abs(a(p, q)) < 1e-300) continue;
        const double theta = (a(q, q) - a(p, p)) / (2.0 * a(p, q));
        const double t =
            (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        for (int k = 0; k < 4; ++k) {  // a <- a J (columns p, q).
          const double akp = a(k, p), akq = a(k, q);
          a(k, p) = c * akp - s * akq;
          a(k, q) = s * akp + c * akq;
        }
        for (int k = 0; k < 4; ++k) {  // a <- J^T a (rows p, q).
          const double apk = a(p, k), aqk = a(q, k);
          a(p, k) = c * apk - s * aqk;
          a(q, k) = s * apk + c * aqk;
        }
        for (int k = 0; k < 4; ++k) {  // v <- v J.
          const double vkp = v(k, p), vkq = v(k, q);
          v(k, p) = c * vkp - s * vkq;
          v(k, q) = s * vkp + c * vkq;
        }
      }
  }
  int best = 0;
  for (int k = 1; k < 4; ++k)
    if (a(k, k) > a(best, best)) best = k;
  return v.col(best);
}

// The rotation R minimising sum_i w_i |R u_i - t_i|^2 (Wahba's problem) by Horn's (1987)
// quaternion method: the unit quaternion is the top eigenvector of the 4x4 matrix built from
// S = sum_i w_i u_i t_i^T.
Matrix3d WeightedRotationFit(const std::vector<Vector3d>& u, const std::vector<Vector3d>& t,
                             const std::vector<double>& w) {
  Matrix3d s = Matrix3d::Zero();
  for (size_t i = 0; i < u.size(); ++i) s += w[i] * u[i] * t[i].transpose();
  Matrix4d n;
  n << s(0, 0) + s(1, 1) + s(2, 2), s(1, 2) - s(2, 1), s(2, 0) - s(0, 2), s(0, 1) - s(1, 0),
      s(1, 2) - s(2, 1), s(0, 0) - s(1, 1) - s(2, 2), s(0, 1) + s(1, 0), s(2, 0) + s(0, 2),
      s(2, 0) - s(0, 2), s(0, 1) + s(1, 0), -s(0, 0) + s(1, 1) - s(2, 2), s(1, 2) + s(2, 1),
      s(0, 1) - s(1, 0), s(2, 0) + s(0, 2), s(1, 2) + s(2, 1), -s(0, 0) - s(1, 1) + s(2, 2);
  const Vector4d q = LargestEigenvector(n);
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

// Rotation of `degrees` about coordinate axis `axis` (0 = x, 1 = y, 2 = z).
Matrix3d AxisRotation(int axis, double degrees) {
  const double r = degrees * M_PI / 180.0, c = std::cos(r), s = std::sin(r);
  Matrix3d m = Matrix3d::Identity();
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  m(i, i) = c;
  m(i, j) = -s;
  m(j, i) = s;
  m(j, j) = c;
  return m;
}

std::vector<int> Children(int joint) {
  std::vector<int> children;
  for (int j = 0; j < kNumJoints; ++j)
    if (JointParent(j) == joint) children.push_back(j);
  return children;
}

double AngleBetween(const Vector3d& a, const Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// The rotation minimising the largest angle between R u_i and t_i (unit vectors): Lawson's
// iteratively reweighted least squares on WeightedRotationFit, at most 40 rounds and until the
// worst angle stops changing, keeping the best rotation seen (deterministic).
Matrix3d MinimaxRotationFit(const std::vector<Vector3d>& u, const std::vector<Vector3d>& t) {
  std::vector<double> w(u.size(), 1.0);
  Matrix3d best = Matrix3d::Identity();
  double best_error = 1e300;
  double previous_worst = -1.0;
  for (int round = 0; round < 40; ++round) {
    const Matrix3d r = WeightedRotationFit(u, t, w);
    double worst = 0.0, sum = 0.0;
    std::vector<double> e(u.size());
    for (size_t i = 0; i < u.size(); ++i) {
      e[i] = AngleBetween(r * u[i], t[i]);
      worst = std::max(worst, e[i]);
    }
    if (worst < best_error) best_error = worst, best = r;
    // Converged: the worst angle no longer moves (1e-8 rad). Most frames get here in a few
    // rounds; running all 40 made loading the mocap clips ten times slower.
    if (std::abs(worst - previous_worst) < 1e-8) break;
    previous_worst = worst;
    for (size_t i = 0; i < u.size(); ++i) sum += w[i] * e[i];
    if (!(sum > 1e-15)) break;
    for (size_t i = 0; i < u.size(); ++i) w[i] = std::max(w[i] * e[i] / sum, 1e-12);
  }
  return best;
}

// The rotation R with R u0 = t0 exactly that best fits the other pairs (u_i, t_i): the smallest
// rotation S taking u0 onto t0, then the turn by psi about t0 maximising sum_i t_i . R u_i
// (Wahba's least-squares problem restricted to rotations that fix u0 -> t0). With v_i = S u_i
// and n = t0: t_i . Rot(n, psi) v_i = const + cos(psi) t_i . (v_i - (n . v_i) n) + sin(psi)
// t_i . (n x v_i), so psi = atan2(sum of the sine terms, sum of the cosine terms).
Matrix3d AxisExactRotationFit(const Vector3d& u0, const Vector3d& t0,
                              const std::vector<Vector3d>& u, const std::vector<Vector3d>& t) {
  const Matrix3d s = SmallestRotation(u0, t0);
  double c = 0.0, sn = 0.0;
  for (size_t i = 0; i < u.size(); ++i) {
    const Vector3d v = s * u[i];
    c += t[i].dot(v - t0.dot(v) * t0);
    sn += t[i].dot(t0.cross(v));
  }
  const double psi = (c == 0.0 && sn == 0.0) ? 0.0 : std::atan2(sn, c);
  return Eigen::AngleAxisd(psi, t0).toRotationMatrix() * s;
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

bool IsLateralBone(int joint) {
  return joint == Index(Joint::kHipLeft) || joint == Index(Joint::kHipRight) ||
         joint == Index(Joint::kShoulderLeft) || joint == Index(Joint::kShoulderRight);
}

std::vector<Matrix3d> BvhGlobalRotations(const BvhMotion& motion, int frame) {
  std::vector<Matrix3d> rotations(motion.joints.size(), Matrix3d::Identity());
  const double* values = frame >= 0 ? motion.frames[static_cast<size_t>(frame)].data() : nullptr;
  for (size_t j = 0; j < motion.joints.size(); ++j) {
    const BvhJoint& joint = motion.joints[j];
    Matrix3d r =
        joint.parent < 0 ? Matrix3d::Identity() : rotations[static_cast<size_t>(joint.parent)];
    for (size_t c = 0; c < joint.channels.size(); ++c)
      if (values != nullptr && joint.channels[c] >= 3)
        r = r * AxisRotation(joint.channels[c] - 3,
                             values[static_cast<size_t>(joint.first_channel) + c]);
    rotations[j] = r;
  }
  return rotations;
}

int BvhBoneFrameJoint(const BvhMotion& motion, int ancestor, int child) {
  int k = child;
  while (k != ancestor && motion.joints[static_cast<size_t>(k)].parent >= 0 &&
         motion.joints[static_cast<size_t>(k)].offset.squaredNorm() == 0.0)
    k = motion.joints[static_cast<size_t>(k)].parent;
  const int parent = k == ancestor ? -1 : motion.joints[static_cast<size_t>(k)].parent;
  if (parent < 0)
    throw core::Error::BadInput(
        motion.source, core::StrCat("joint '", motion.joints[static_cast<size_t>(child)].name,
                                    "' does not descend from '",
                                    motion.joints[static_cast<size_t>(ancestor)].name, "'"));
  return parent;
}

MotionClip Retarget(const BvhMotion& motion, const RetargetMap& map, const Rig& rig,
                    const std::string& name) {
  auto u = [](int j) { return static_cast<size_t>(j); };
  std::array<int, kNumJoints> source;
  for (int j = 0; j < kNumJoints; ++j) {
    source[u(j)] = motion.FindJoint(map.bvh_joint[u(j)]);
    if (source[u(j)] < 0)
      throw core::Error::BadInput(
          motion.source,
          core::StrCat("no joint named '", map.bvh_joint[u(j)], "' for ", map.topology));
  }
  std::array<Vector3d, kNumJoints> rest;
  for (int j = 0; j < kNumJoints; ++j) rest[u(j)] = rig.joints_m[u(j)].cast<double>();
  const std::vector<Vector3d> bvh_rest = motion.GlobalPositions(-1);
  auto bvh_at = [&](const std::vector<Vector3d>& p, int j) -> const Vector3d& {
    return p[static_cast<size_t>(source[u(j)])];
  };
  // Units: the ratio of the left leg's length (hip-knee-ankle) in the rig and in the BVH rest pose.
  auto leg = [](const Vector3d& hip, const Vector3d& knee, const Vector3d& ankle) {
    return (hip - knee).norm() + (knee - ankle).norm();
  };
  const double bvh_leg =
      leg(bvh_at(bvh_rest, Index(Joint::kHipLeft)), bvh_at(bvh_rest, Index(Joint::kKneeLeft)),
          bvh_at(bvh_rest, Index(Joint::kAnkleLeft)));
  const double rig_leg = leg(rest[u(Index(Joint::kHipLeft))], rest[u(Index(Joint::kKneeLeft))],
                             rest[u(Index(Joint::kAnkleLeft))]);
  if (!(bvh_leg > 0.0)) throw core::Error::BadInput(motion.source, "legs have zero length");
  const double scale = rig_leg / bvh_leg;

  // Per bone (indexed by its child joint c): our rest direction a, the BVH's rest direction, the
  // rest-pose alignment Q (smallest rotation from ours to the BVH's) and the BVH frame carrying it.
  std::array<Vector3d, kNumJoints> rest_direction, bvh_rest_direction;
  std::array<Matrix3d, kNumJoints> alignment;
  std::array<int, kNumJoints> frame_joint;
  for (int c = 1; c < kNumJoints; ++c) {
    const int p = JointParent(c);
    const Vector3d a = rest[u(c)] - rest[u(p)];
    const Vector3d b = bvh_at(bvh_rest, c) - bvh_at(bvh_rest, p);
    if (a.norm() < 1e-9 || b.norm() < 1e-9)
      throw core::Error::BadInput(motion.source,
                                  core::StrCat("zero-length bone ending at ", JointName(c)));
    rest_direction[u(c)] = a.normalized();
    bvh_rest_direction[u(c)] = b.normalized();
    alignment[u(c)] = SmallestRotation(rest_direction[u(c)], bvh_rest_direction[u(c)]);
    frame_joint[u(c)] = BvhBoneFrameJoint(motion, source[u(p)], source[u(c)]);
  }

  MotionClip clip;
  clip.name = name;
  clip.frame_time_s = motion.frame_time_s;
  clip.poses.reserve(motion.frames.size());
  clip.targets_m.reserve(motion.frames.size());
  for (size_t f = 0; f < motion.frames.size(); ++f) {
    const std::vector<Vector3d> positions = motion.GlobalPositions(static_cast<int>(f));
    const std::vector<Matrix3d> frames = BvhGlobalRotations(motion, static_cast<int>(f));
    std::array<Vector3d, kNumJoints> target;
    for (int j = 0; j < kNumJoints; ++j) target[u(j)] = scale * bvh_at(positions, j);
    auto bone_direction = [&](int c) -> Vector3d {
      const Vector3d d = target[u(c)] - target[u(JointParent(c))];
      return d.norm() > 1e-12 ? Vector3d(d.normalized()) : bvh_rest_direction[u(c)];
    };
    auto carrier = [&](int c) -> const Matrix3d& { return frames[u(frame_joint[u(c)])]; };

    std::array<Matrix3d, kNumJoints> global;       // World rotation of each limb's frame.
    std::array<Vector3d, kNumJoints> bone_target;  // Targets of the bones of multi-child joints.
    for (int j = 0; j < kNumJoints; ++j) {
      const std::vector<int> children = Children(j);
      if (children.size() == 1) {
        // Direction matching with the twist of the BVH joint mapped to j (CMU's finger and neck
        // joints between the two mapped joints only bend the bone; S absorbs that).
        const int c = children[0];
        const Matrix3d fq = frames[u(source[u(j)])] * alignment[u(c)];
        global[u(j)] =
            SmallestRotation((fq * rest_direction[u(c)]).normalized(), bone_direction(c)) * fq;
      } else if (children.size() > 1) {
        // Lateral bones keep our shape relative to the joint's axial bone (Spine, Head): our rest
        // bone, turned as our axial bone must turn to meet the BVH's at rest, then moved by the
        // BVH frame that carries the bone.
        int axial = -1;
        for (int c : children)
          if (!IsLateralBone(c)) axial = c;
        POSEBENCH_CHECK(axial >= 0);
        std::vector<Vector3d> from, to, lateral_from, lateral_to;
        for (int c : children) {
          from.push_back(rest_direction[u(c)]);
          to.push_back(IsLateralBone(c)
                           ? Vector3d(carrier(c) * alignment[u(axial)] * rest_direction[u(c)])
                           : bone_direction(c));
          bone_target[u(c)] = to.back();
          if (IsLateralBone(c))
            lateral_from.push_back(from.back()), lateral_to.push_back(to.back());
        }
        if (j == Index(Joint::kShoulderCenter)) {
          // The neck exactly, turned about it to fit the collarbones best; the clavicle rotations
          // (below) then put each collarbone on its target exactly.
          global[u(j)] = AxisExactRotationFit(rest_direction[u(axial)], bone_direction(axial),
                                              lateral_from, lateral_to);
        } else {
          // HipCenter: one rigid pelvis carries the Spine and both hip bones; the minimax fit.
          global[u(j)] = MinimaxRotationFit(from, to);
        }
      } else {
        // A leaf turns relative to its parent as the BVH joint does relative to the BVH joint of
        // the parent, seen through the parent bone's rest alignment.
        const Matrix3d& q = alignment[u(j)];
        const Matrix3d relative =
            frames[u(source[u(JointParent(j))])].transpose() * frames[u(source[u(j)])];
        global[u(j)] = global[u(JointParent(j))] * q.transpose() * relative * q;
      }
    }
    PoseVector theta = RestPose();
    for (int j = 0; j < kNumJoints; ++j) {
      const int parent = JointParent(j);
      Matrix3d carried = parent < 0 ? Matrix3d::Identity() : global[u(parent)];
      if (const int clavicle = ClavicleRotation(j); clavicle >= 0) {
        // The clavicle: the smallest rotation (no twist about the collarbone) that turns our
        // rest collarbone, seen in ShoulderCenter's frame, onto its target.
        const Matrix3d c = SmallestRotation(rest_direction[u(j)],
                                            global[u(parent)].transpose() * bone_target[u(j)]);
        SetJointRotation(theta, clavicle, Eigen::Quaterniond(c).normalized());
        carried = carried * c;
      }
      SetJointRotation(theta, j,
                       Eigen::Quaterniond(carried.transpose() * global[u(j)]).normalized());
    }
    const Vector3d translation = target[0] - rest[0];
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
