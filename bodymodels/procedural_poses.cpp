#include "bodymodels/procedural_poses.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/rng.h"
#include "core/strings.h"
#include "core/thread_pool.h"

namespace posebench::bodymodels {
namespace {

// One angle of range [lo, hi] (see ProceduralPoseOptions).
double DrawAngle(core::Rng& rng, double lo, double hi, double amplitude, double exponent) {
  const double u = rng.Uniform(-1.0, 1.0);
  const double w = amplitude * std::pow(std::abs(u), exponent);
  return u >= 0.0 ? w * std::max(hi, 0.0) : w * std::min(lo, 0.0);
}

// The scale of a rotation's angles (see ProceduralPoseOptions).
double RotationScale(int rotation, const ProceduralPoseOptions& options) {
  const int left = std::min(rotation, MirrorPoseRotation(rotation));
  if (left == Index(Joint::kWristLeft) || left == Index(Joint::kHandLeft) ||
      left == Index(Joint::kAnkleLeft) || left == Index(Joint::kFootLeft))
    return options.extremity_scale;
  if (left == Index(Joint::kSpine) || left == Index(Joint::kShoulderCenter) ||
      left == Index(Joint::kHead) || left == kClavicleLeft)
    return options.trunk_scale;
  return 1.0;
}

// The draw for one attempt: every rotation but HipCenter within `limits` (a composed rotation
// whose swing exceeds 180 degrees decomposes differently and is drawn again).
PoseVector DrawPose(core::Rng& rng, const JointLimits& limits,
                    const ProceduralPoseOptions& options) {
  PoseVector theta = RestPose();
  const double amplitude = rng.Uniform(options.min_amplitude, 1.0);
  for (int r = 1; r < kNumPoseRotations; ++r) {
    const JointRange& range = limits[static_cast<size_t>(r)];
    const double scale = RotationScale(r, options);
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    for (int attempt = 0; attempt < 100; ++attempt) {
      JointAngles a;
      a.flex_deg = DrawAngle(rng, range.min.flex_deg, range.max.flex_deg, amplitude * scale,
                             options.exponent);
      a.abduct_deg = DrawAngle(rng, range.min.abduct_deg, range.max.abduct_deg, amplitude * scale,
                               options.exponent);
      a.twist_deg = DrawAngle(rng, range.min.twist_deg, range.max.twist_deg,
                              amplitude * scale * options.twist_scale, options.exponent);
      const Eigen::Quaterniond candidate = ComposeJointRotation(r, a);
      if (WithinJointLimits(limits, r, candidate, 1e-6)) {
        q = candidate;
        break;
      }
    }
    SetJointRotation(theta, r, q);
  }
  return theta;
}

// Distance between segments [p0, p1] and [q0, q1] (closest points by clamped parameters).
double SegmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                       const Eigen::Vector3d& q0, const Eigen::Vector3d& q1) {
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  if (a <= 1e-18 && e <= 1e-18) return r.norm();
  if (a <= 1e-18) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 1e-18) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 1e-18 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p0 + s * d1) - (q0 + t * d2)).norm();
}

bool Accepted(const Rig& rig, const PoseVector& theta, const ProceduralPoseOptions& options) {
  return !LegSpheresIntersect(rig, options.leg_spheres, theta) &&
         !LimbsIntersectTorso(rig, theta, options);
}

}  // namespace

bool LegSpheresIntersect(const Rig& rig, const std::vector<IntersectionSphere>& spheres,
                         const PoseVector& theta) {
  if (spheres.empty()) return false;
  LimbTransforms<double> limbs;
  ForwardKinematics<double>(rig.joints_m, theta.data(), &limbs, nullptr);
  std::vector<Eigen::Vector3d> centres;
  centres.reserve(spheres.size());
  for (const auto& s : spheres) {
    const auto l = static_cast<size_t>(s.limb);
    centres.push_back(limbs.linear[l] * s.center_m.cast<double>() + limbs.offset[l]);
  }
  for (size_t i = 0; i < spheres.size(); ++i) {
    if (spheres[i].leg != 0) continue;
    for (size_t k = 0; k < spheres.size(); ++k) {
      if (spheres[k].leg == 0) continue;
      const double reach = static_cast<double>(spheres[i].radius_m + spheres[k].radius_m);
      if ((centres[i] - centres[k]).squaredNorm() < reach * reach) return true;
    }
  }
  return false;
}

bool LimbsIntersectTorso(const Rig& rig, const PoseVector& theta,
                         const ProceduralPoseOptions& options) {
  LimbTransforms<double> limbs;
  std::array<Eigen::Vector3d, kNumJoints> p;
  ForwardKinematics<double>(rig.joints_m, theta.data(), &limbs, &p);
  auto at = [&](Joint j) { return p[static_cast<size_t>(Index(j))]; };
  const auto head = static_cast<size_t>(Index(Joint::kHead));
  const Eigen::Vector3d head_tip =
      limbs.linear[head] * rig.tips_m[head].cast<double>() + limbs.offset[head];
  const Eigen::Vector3d head_centre = 0.5 * (at(Joint::kHead) + head_tip);
  const double torso_reach = options.torso_radius_m + options.limb_radius_m;
  const double head_reach = options.head_radius_m + options.limb_radius_m;
  auto hits_torso = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return SegmentDistance(a, b, at(Joint::kHipCenter), at(Joint::kSpine)) < torso_reach ||
           SegmentDistance(a, b, at(Joint::kSpine), at(Joint::kShoulderCenter)) < torso_reach;
  };
  const Joint arms[2][3] = {{Joint::kElbowLeft, Joint::kWristLeft, Joint::kHandLeft},
                            {Joint::kElbowRight, Joint::kWristRight, Joint::kHandRight}};
  for (const auto& arm : arms) {
    for (int s = 0; s < 2; ++s) {
      const Eigen::Vector3d a = at(arm[s]), b = at(arm[s + 1]);
      if (hits_torso(a, b) || SegmentDistance(a, b, head_centre, head_centre) < head_reach)
        return true;
    }
  }
  if (hits_torso(at(Joint::kKneeLeft), at(Joint::kAnkleLeft)) ||
      hits_torso(at(Joint::kKneeRight), at(Joint::kAnkleRight)))
    return true;
  return false;
}

PoseVector SampleProceduralPose(const Rig& rig, const JointLimits& limits,
                                const ProceduralPoseOptions& options, int64_t item) {
  core::Rng rng = core::Rng::ForItem(options.seed, core::RngStream::kProceduralPose,
                                     static_cast<uint64_t>(item));
  for (int attempt = 0; attempt < options.max_attempts; ++attempt) {
    PoseVector theta = DrawPose(rng, limits, options);
    if (Accepted(rig, theta, options)) return theta;
  }
  throw core::Error::BadInput(
      "procedural poses",
      core::StrCat("no pose without self-intersection in ", options.max_attempts, " draws"));
}

std::vector<PoseSample> SampleProceduralPoses(const Rig& rig, const JointLimits& limits,
                                              const ProceduralPoseOptions& options) {
  std::vector<PoseSample> samples(static_cast<size_t>(std::max(options.num_poses, 0)));
  core::ParallelFor(0, static_cast<int64_t>(samples.size()), 16, [&](int64_t b, int64_t e) {
    for (int64_t k = b; k < e; ++k) {
      const int64_t item = options.first_item + k;
      PoseSample& s = samples[static_cast<size_t>(k)];
      s.clip = kProceduralClip;
      s.frame = static_cast<int>(item);
      s.theta = SampleProceduralPose(rig, limits, options, item);
    }
  });
  return samples;
}

}  // namespace posebench::bodymodels
