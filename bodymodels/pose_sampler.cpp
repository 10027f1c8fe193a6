#include "bodymodels/pose_sampler.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "bodymodels/cache.h"
#include "core/rng.h"
#include "core/thread_pool.h"

namespace posebench::bodymodels {

double MeanJointDistance(const std::array<Eigen::Vector3d, kNumJoints>& a,
                         const std::array<Eigen::Vector3d, kNumJoints>& b) {
  double sum = 0.0;
  for (int j = 0; j < kNumJoints; ++j) {
    const auto sj = static_cast<size_t>(j);
    sum += ((a[sj] - a[0]) - (b[sj] - b[0])).norm();
  }
  return sum / kNumJoints;
}

bool InFrameRange(int frame, size_t num_frames, double begin_fraction, double end_fraction) {
  if (frame < 0 || static_cast<size_t>(frame) >= num_frames) return false;
  const double t = static_cast<double>(frame) / static_cast<double>(num_frames);
  return t >= begin_fraction && t < end_fraction;
}

std::vector<int> SelectDistinctFrames(const Rig& rig, const MotionClip& clip, double min_distance_m,
                                      double begin_fraction, double end_fraction) {
  std::vector<int> candidates;
  for (size_t f = 0; f < clip.poses.size(); ++f) {
    if (InFrameRange(static_cast<int>(f), clip.poses.size(), begin_fraction, end_fraction))
      candidates.push_back(static_cast<int>(f));
  }
  const auto n = static_cast<int64_t>(candidates.size());
  if (n == 0) return {};
  std::vector<std::array<Eigen::Vector3d, kNumJoints>> joints(static_cast<size_t>(n));
  core::ParallelFor(0, n, 256, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) {
      joints[static_cast<size_t>(i)] =
          PoseJoints(rig, clip.poses[static_cast<size_t>(candidates[static_cast<size_t>(i)])]);
    }
  });
  std::vector<double> nearest(static_cast<size_t>(n), std::numeric_limits<double>::infinity());
  std::vector<int> kept_slots = {0};
  for (;;) {
    const auto& last = joints[static_cast<size_t>(kept_slots.back())];
    int best = -1;
    double best_distance = -1.0;
    for (int64_t i = 0; i < n; ++i) {
      double& d = nearest[static_cast<size_t>(i)];
      d = std::min(d, MeanJointDistance(joints[static_cast<size_t>(i)], last));
      if (d > best_distance) {
        best_distance = d;
        best = static_cast<int>(i);
      }
    }
    if (best < 0 || best_distance < min_distance_m) break;
    kept_slots.push_back(best);
  }
  std::vector<int> kept;
  kept.reserve(kept_slots.size());
  for (const int slot : kept_slots) kept.push_back(candidates[static_cast<size_t>(slot)]);
  return kept;
}

PoseVector MirrorPose(const PoseVector& theta) {
  PoseVector out = theta;
  auto mirror_quaternion = [&](int source, int target) {
    out[target] = theta[source];
    out[target + 1] = theta[source + 1];
    out[target + 2] = -theta[source + 2];
    out[target + 3] = -theta[source + 3];
  };
  mirror_quaternion(kGlobalRotationParameter, kGlobalRotationParameter);
  for (int r = 0; r < kNumPoseRotations; ++r)
    mirror_quaternion(JointRotationParameter(MirrorPoseRotation(r)), JointRotationParameter(r));
  out[kTranslationParameter] = -theta[kTranslationParameter];
  return out;
}

namespace {

bool IsRightRotation(int rotation) {
  return MirrorPoseRotation(rotation) < rotation;
}

int LeftRotation(int rotation) {
  return IsRightRotation(rotation) ? MirrorPoseRotation(rotation) : rotation;
}

Eigen::Quaterniond MirrorQuaternion(const Eigen::Quaterniond& q) {
  return Eigen::Quaterniond(q.w(), q.x(), -q.y(), -q.z());
}

constexpr double kDeg = M_PI / 180.0;

// Anatomical ranges (degrees) of the left and midline joints, {flex, abduct, twist} minima then
// maxima, in the convention of pose_sampler.h, relative to the A-pose rest. Own estimates after
// standard clinical range-of-motion values (American Academy of Orthopaedic Surgeons: hip flexion
// 120 / extension 30 / abduction 45 / adduction 30 / rotation 40-45; knee flexion 140; ankle
// dorsiflexion 20 / plantar flexion 50, inversion 35 / eversion 20; shoulder flexion 180 /
// extension 60 / abduction 180 / rotation 70-90; elbow flexion 150; pronation / supination 85;
// wrist flexion 80 / extension 70; thoracolumbar flexion 80 / extension 25 / lateral bending 35 /
// rotation 45; cervical flexion 50 / extension 60 / lateral bending 45 / rotation 80), shifted by
// the rest pose's own joint angles (A-pose shoulders abducted 40, elbows flexed about 40, the neck
// leaning forward) and widened where a rest bone is off the canonical axis, so that a hinge's
// flexion shows partly as abduction (elbow, knee when deeply flexed). Checked against the three
// mocap clips: at least 90% of their frames lie inside for every joint, 99-100% for most, the knees
// 93.5-94.6% (Boxing's deepest knee bends) (mocap_test.cpp). Clavicles: own estimates after
// textbook sternoclavicular ranges (elevation 45 / depression 10, protraction 20 / retraction 30,
// axial rotation 30), the elevation range widened by the neck's lateral bend (45): ShoulderCenter's
// frame follows the neck (retarget.h), so a collarbone that stays put while the neck bends
// sideways turns the opposite way relative to it.
constexpr std::array<std::array<double, 6>, kNumPoseRotations> kAnatomicalDeg = {{
    {-180, -180, -180, 180, 180, 180},  // HipCenter: unlimited.
    {-25, -35, -45, 80, 35, 45},        // Spine: chest relative to the pelvis.
    {-60, -45, -50, 50, 45, 50},        // ShoulderCenter: neck (and collarbones, via clavicles).
    {-75, -40, -70, 50, 40, 70},        // Head.
    {-170, -75, -90, 75, 140, 90},      // ShoulderLeft: upper arm.
    {-150, -30, -85, 45, 90, 85},       // ElbowLeft: forearm.
    {-80, -80, -60, 70, 80, 45},        // WristLeft: hand.
    {-90, -30, -45, 60, 60, 30},        // HandLeft: fingers.
    {},
    {},
    {},
    {},                            // Right arm: the mirror of the left.
    {-125, -40, -45, 30, 45, 45},  // HipLeft: thigh.
    {-5, -15, -35, 150, 15, 20},   // KneeLeft: shin.
    {-65, -35, -35, 50, 40, 20},   // AnkleLeft: foot.
    {-75, -25, -15, 60, 25, 15},   // FootLeft: toes.
    {},
    {},
    {},
    {},                           // Right leg: the mirror of the left.
    {-20, -55, -30, 30, 90, 30},  // ClavicleLeft: collarbone.
    {},                           // ClavicleRight: the mirror of the left.
}};

double Clamp(double v, double lo, double hi) {
  return std::min(std::max(v, lo), hi);
}

}  // namespace

Eigen::Vector3d LimitedBoneAxis(int rotation) {
  const int left = LeftRotation(rotation);
  Eigen::Vector3d d = Eigen::Vector3d::UnitY();
  if (left == kClavicleLeft) d = Eigen::Vector3d::UnitX();
  switch (static_cast<Joint>(left)) {
    case Joint::kShoulderLeft:
    case Joint::kElbowLeft:
    case Joint::kWristLeft:
    case Joint::kHandLeft:
      d = Eigen::Vector3d(std::sin(40.0 * kDeg), -std::cos(40.0 * kDeg), 0.0);
      break;
    case Joint::kHipLeft:
    case Joint::kKneeLeft:
      d = -Eigen::Vector3d::UnitY();
      break;
    case Joint::kAnkleLeft:
    case Joint::kFootLeft:
      d = Eigen::Vector3d::UnitZ();
      break;
    default:
      break;
  }
  if (IsRightRotation(rotation)) d.x() = -d.x();
  return d;
}

namespace {

// The swing axes e_x (x made perpendicular to d; y for a bone along x, the collarbone) and
// e_z = d x e_x.
void SwingAxes(const Eigen::Vector3d& d, Eigen::Vector3d* ex, Eigen::Vector3d* ez) {
  const Eigen::Vector3d reference =
      std::abs(d.x()) > 0.9 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX();
  *ex = (reference - reference.dot(d) * d).normalized();
  *ez = d.cross(*ex);
}

}  // namespace

JointAngles DecomposeJointRotation(int rotation, const Eigen::Quaterniond& quaternion) {
  const bool right = IsRightRotation(rotation);
  Eigen::Quaterniond q = (right ? MirrorQuaternion(quaternion) : quaternion).normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d d = LimitedBoneAxis(LeftRotation(rotation));
  // Swing-twist: the twist keeps the part of q's vector along d.
  const double along = q.vec().dot(d);
  const double twist_norm = std::sqrt(q.w() * q.w() + along * along);
  const Eigen::Quaterniond twist =
      twist_norm > 1e-12
          ? Eigen::Quaterniond(q.w() / twist_norm, along / twist_norm * d.x(),
                               along / twist_norm * d.y(), along / twist_norm * d.z())
          : Eigen::Quaterniond::Identity();
  Eigen::Quaterniond swing = q * twist.conjugate();
  if (swing.w() < 0.0) swing.coeffs() = -swing.coeffs();
  const double sin_half = swing.vec().norm();
  const Eigen::Vector3d swing_vector =
      sin_half > 1e-15
          ? Eigen::Vector3d(swing.vec() / sin_half * 2.0 * std::atan2(sin_half, swing.w()))
          : Eigen::Vector3d(2.0 * swing.vec());
  Eigen::Vector3d ex, ez;
  SwingAxes(d, &ex, &ez);
  JointAngles angles;
  angles.flex_deg = swing_vector.dot(ex) / kDeg;
  angles.abduct_deg = swing_vector.dot(ez) / kDeg;
  angles.twist_deg = 2.0 * std::atan2(twist.vec().dot(d), twist.w()) / kDeg;
  return angles;
}

Eigen::Quaterniond ComposeJointRotation(int rotation, const JointAngles& angles) {
  const bool right = IsRightRotation(rotation);
  const Eigen::Vector3d d = LimitedBoneAxis(LeftRotation(rotation));
  Eigen::Vector3d ex, ez;
  SwingAxes(d, &ex, &ez);
  const Eigen::Vector3d swing_vector = (angles.flex_deg * ex + angles.abduct_deg * ez) * kDeg;
  const double swing_angle = swing_vector.norm();
  const Eigen::Quaterniond swing =
      swing_angle > 0.0
          ? Eigen::Quaterniond(Eigen::AngleAxisd(swing_angle, swing_vector / swing_angle))
          : Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond twist(Eigen::AngleAxisd(angles.twist_deg * kDeg, d));
  const Eigen::Quaterniond q = (swing * twist).normalized();
  return right ? MirrorQuaternion(q) : q;
}

Eigen::Quaterniond ClampJointRotation(const JointLimits& limits, int rotation,
                                      const Eigen::Quaterniond& q) {
  if (rotation == Index(Joint::kHipCenter)) return q;
  const JointRange& r = limits[static_cast<size_t>(rotation)];
  JointAngles a = DecomposeJointRotation(rotation, q);
  a.flex_deg = Clamp(a.flex_deg, r.min.flex_deg, r.max.flex_deg);
  a.abduct_deg = Clamp(a.abduct_deg, r.min.abduct_deg, r.max.abduct_deg);
  a.twist_deg = Clamp(a.twist_deg, r.min.twist_deg, r.max.twist_deg);
  return ComposeJointRotation(rotation, a);
}

bool WithinJointLimits(const JointLimits& limits, int rotation, const Eigen::Quaterniond& q,
                       double tolerance_deg) {
  if (rotation == Index(Joint::kHipCenter)) return true;
  const JointRange& r = limits[static_cast<size_t>(rotation)];
  const JointAngles a = DecomposeJointRotation(rotation, q);
  auto in = [&](double v, double lo, double hi) {
    return v >= lo - tolerance_deg && v <= hi + tolerance_deg;
  };
  return in(a.flex_deg, r.min.flex_deg, r.max.flex_deg) &&
         in(a.abduct_deg, r.min.abduct_deg, r.max.abduct_deg) &&
         in(a.twist_deg, r.min.twist_deg, r.max.twist_deg);
}

const JointLimits& AnatomicalJointLimits() {
  static const JointLimits limits = [] {
    JointLimits out{};
    for (int j = 0; j < kNumPoseRotations; ++j) {
      const auto& t = kAnatomicalDeg[static_cast<size_t>(LeftRotation(j))];
      out[static_cast<size_t>(j)] = {{t[0], t[1], t[2]}, {t[3], t[4], t[5]}};
    }
    return out;
  }();
  return limits;
}

JointLimits JointLimitsFromClips(const std::vector<const MotionClip*>& clips) {
  constexpr double kBig = 1e300;
  JointLimits seen;
  for (auto& r : seen) r = {{kBig, kBig, kBig}, {-kBig, -kBig, -kBig}};
  for (const MotionClip* clip : clips)
    for (const auto& theta : clip->poses)
      for (int j = 1; j < kNumPoseRotations; ++j) {
        // Pooled per left/midline rotation: right ones are measured mirrored already.
        const int slot = LeftRotation(j);
        const JointAngles a = DecomposeJointRotation(j, JointRotation(theta, j));
        JointRange& r = seen[static_cast<size_t>(slot)];
        r.min = {std::min(r.min.flex_deg, a.flex_deg), std::min(r.min.abduct_deg, a.abduct_deg),
                 std::min(r.min.twist_deg, a.twist_deg)};
        r.max = {std::max(r.max.flex_deg, a.flex_deg), std::max(r.max.abduct_deg, a.abduct_deg),
                 std::max(r.max.twist_deg, a.twist_deg)};
      }
  const JointLimits& anatomical = AnatomicalJointLimits();
  JointLimits limits = anatomical;
  for (int j = 1; j < kNumPoseRotations; ++j) {
    const int slot = LeftRotation(j);
    JointRange r = seen[static_cast<size_t>(slot)];
    if (MirrorPoseRotation(j) == j) {  // Midline: mirroring flips abduction and twist.
      const double abduct = std::max(std::abs(r.min.abduct_deg), std::abs(r.max.abduct_deg));
      const double twist = std::max(std::abs(r.min.twist_deg), std::abs(r.max.twist_deg));
      r.min.abduct_deg = -abduct, r.max.abduct_deg = abduct;
      r.min.twist_deg = -twist, r.max.twist_deg = twist;
    }
    const JointRange& a = anatomical[static_cast<size_t>(j)];
    auto intersect = [](double seen_lo, double seen_hi, double lo, double hi, double* out_lo,
                        double* out_hi) {
      // An empty intersection (no frame inside the anatomical range) keeps the anatomical range.
      if (seen_lo > hi || seen_hi < lo) return;
      *out_lo = std::max(seen_lo, lo);
      *out_hi = std::min(seen_hi, hi);
    };
    JointRange& out = limits[static_cast<size_t>(j)];
    intersect(r.min.flex_deg, r.max.flex_deg, a.min.flex_deg, a.max.flex_deg, &out.min.flex_deg,
              &out.max.flex_deg);
    intersect(r.min.abduct_deg, r.max.abduct_deg, a.min.abduct_deg, a.max.abduct_deg,
              &out.min.abduct_deg, &out.max.abduct_deg);
    intersect(r.min.twist_deg, r.max.twist_deg, a.min.twist_deg, a.max.twist_deg,
              &out.min.twist_deg, &out.max.twist_deg);
  }
  return limits;
}

namespace {

Eigen::Quaterniond RandomRotation(core::Rng& rng, double max_angle_rad) {
  Eigen::Vector3d axis;
  do {
    axis = Eigen::Vector3d(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
  } while (axis.squaredNorm() > 1.0 || axis.squaredNorm() < 1e-6);
  return Eigen::Quaterniond(Eigen::AngleAxisd(rng.Uniform(0.0, max_angle_rad), axis.normalized()));
}

}  // namespace

std::vector<PoseSample> SamplePoses(const Rig& rig, const MotionClip& clip,
                                    const JointLimits& limits, const PoseSamplerOptions& options,
                                    PoseSamplerSummary* summary) {
  const std::vector<int> frames = SelectDistinctFrames(rig, clip, options.min_mean_joint_distance_m,
                                                       options.frame_begin, options.frame_end);
  const uint64_t clip_key = HashBytes(clip.name);
  const double max_angle = options.perturbation_deg * M_PI / 180.0;
  std::vector<PoseSample> samples;
  for (int f : frames) {
    std::vector<PoseSample> group;
    group.push_back({clip.name, f, false, -1, clip.poses[static_cast<size_t>(f)]});
    for (int k = 0; k < options.perturbations_per_pose; ++k) {
      core::Rng rng = core::Rng::ForItem(
          options.seed, core::RngStream::kPoseSampler,
          core::HashCombine(core::HashCombine(clip_key, static_cast<uint64_t>(f)),
                            static_cast<uint64_t>(k)));
      PoseVector theta = clip.poses[static_cast<size_t>(f)];
      // Each pose rotation but the root (joints, then clavicles) turns by a random rotation of up
      // to perturbation_deg about a random axis, then is clamped into its limits.
      for (int j = 1; j < kNumPoseRotations; ++j) {
        const Eigen::Quaterniond q = JointRotation(theta, j);
        SetJointRotation(
            theta, j,
            ClampJointRotation(limits, j, (q * RandomRotation(rng, max_angle)).normalized()));
      }
      group.push_back({clip.name, f, false, k, theta});
    }
    if (options.mirror) {
      const size_t n = group.size();
      for (size_t i = 0; i < n; ++i) {
        PoseSample m = group[i];
        m.mirrored = true;
        m.theta = MirrorPose(m.theta);
        group.push_back(m);
      }
    }
    samples.insert(samples.end(), group.begin(), group.end());
  }
  if (summary != nullptr) *summary = {clip.poses.size(), frames.size(), samples.size()};
  return samples;
}

}  // namespace posebench::bodymodels
