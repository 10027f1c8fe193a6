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

std::vector<int> SelectDistinctFrames(const Rig& rig, const MotionClip& clip,
                                      double min_distance_m) {
  const auto n = static_cast<int64_t>(clip.poses.size());
  if (n == 0) return {};
  std::vector<std::array<Eigen::Vector3d, kNumJoints>> joints(static_cast<size_t>(n));
  core::ParallelFor(0, n, 256, [&](int64_t b, int64_t e) {
    for (int64_t f = b; f < e; ++f)
      joints[static_cast<size_t>(f)] = PoseJoints(rig, clip.poses[static_cast<size_t>(f)]);
  });
  std::vector<double> nearest(static_cast<size_t>(n), std::numeric_limits<double>::infinity());
  std::vector<int> kept = {0};
  for (;;) {
    const auto& last = joints[static_cast<size_t>(kept.back())];
    int best = -1;
    double best_distance = -1.0;
    for (int64_t f = 0; f < n; ++f) {
      double& d = nearest[static_cast<size_t>(f)];
      d = std::min(d, MeanJointDistance(joints[static_cast<size_t>(f)], last));
      if (d > best_distance) {
        best_distance = d;
        best = static_cast<int>(f);
      }
    }
    if (best < 0 || best_distance < min_distance_m) break;
    kept.push_back(best);
  }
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
  for (int j = 0; j < kNumJoints; ++j)
    mirror_quaternion(JointRotationParameter(MirrorJoint(j)), JointRotationParameter(j));
  out[kTranslationParameter] = -theta[kTranslationParameter];
  return out;
}

JointLimits JointLimitsFromClips(const std::vector<const MotionClip*>& clips) {
  JointLimits limits{};
  for (const MotionClip* clip : clips)
    for (const auto& theta : clip->poses)
      for (int j = 1; j < kNumJoints; ++j)
        limits[static_cast<size_t>(j)] = std::max(
            limits[static_cast<size_t>(j)], Eigen::AngleAxisd(JointRotation(theta, j)).angle());
  limits[0] = M_PI;  // The root's orientation is free.
  // Symmetric limits, so that mirrored poses respect them too.
  for (int j = 0; j < kNumJoints; ++j)
    limits[static_cast<size_t>(j)] =
        std::max(limits[static_cast<size_t>(j)], limits[static_cast<size_t>(MirrorJoint(j))]);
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
  const std::vector<int> frames =
      SelectDistinctFrames(rig, clip, options.min_mean_joint_distance_m);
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
      for (int j = 1; j < kNumJoints; ++j) {
        const Eigen::Quaterniond q = JointRotation(theta, j);
        // Up to 8 draws; a draw leaving the joint's limit is rejected, else the joint is unchanged.
        for (int attempt = 0; attempt < 8; ++attempt) {
          const Eigen::Quaterniond p = (q * RandomRotation(rng, max_angle)).normalized();
          if (Eigen::AngleAxisd(p).angle() <= limits[static_cast<size_t>(j)]) {
            SetJointRotation(theta, j, p);
            break;
          }
        }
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
