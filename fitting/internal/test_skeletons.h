// Synthetic 20-joint skeletons for the skeleton-prior tests and benchmarks: a standing body with
// the arms down or raised, bones rotated at random around it, and skeletons built from given bone
// offsets; plus the message of the bad-input Error a call throws.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/error.h"
#include "core/rng.h"
#include "fitting/skeleton_feature.h"

namespace posebench::fitting::internal {

// Each joint's offset from its parent (metres, y up, the body facing -z), arms down or raised.
inline std::array<Eigen::Vector3d, bodymodels::kNumJoints> TestBoneOffsets(bool arms_raised) {
  const double arm = arms_raised ? 1.0 : -1.0;
  return {Eigen::Vector3d(0.0, 0.0, 0.0),        Eigen::Vector3d(0.0, 0.10, 0.0),
          Eigen::Vector3d(0.0, 0.30, 0.0),       Eigen::Vector3d(0.0, 0.20, 0.0),
          Eigen::Vector3d(-0.18, -0.03, 0.0),    Eigen::Vector3d(-0.05, arm * 0.28, 0.0),
          Eigen::Vector3d(0.0, arm * 0.25, 0.0), Eigen::Vector3d(0.0, arm * 0.08, 0.0),
          Eigen::Vector3d(0.18, -0.03, 0.0),     Eigen::Vector3d(0.05, arm * 0.28, 0.0),
          Eigen::Vector3d(0.0, arm * 0.25, 0.0), Eigen::Vector3d(0.0, arm * 0.08, 0.0),
          Eigen::Vector3d(-0.09, -0.05, 0.0),    Eigen::Vector3d(0.0, -0.42, 0.0),
          Eigen::Vector3d(0.0, -0.40, 0.0),      Eigen::Vector3d(0.0, -0.03, -0.12),
          Eigen::Vector3d(0.09, -0.05, 0.0),     Eigen::Vector3d(0.0, -0.42, 0.0),
          Eigen::Vector3d(0.0, -0.40, 0.0),      Eigen::Vector3d(0.0, -0.03, -0.12)};
}

// The skeleton whose joint j sits at its parent's position plus offsets[j], the root at `root`.
inline JointPositions SkeletonFromOffsets(
    const std::array<Eigen::Vector3d, bodymodels::kNumJoints>& offsets,
    const Eigen::Vector3d& root) {
  JointPositions s;
  s.row(0) = root.transpose();
  for (int j = 1; j < bodymodels::kNumJoints; ++j)
    s.row(j) = s.row(bodymodels::JointParent(j)) + offsets[static_cast<size_t>(j)].transpose();
  return s;
}

// The standing skeleton with every bone rotated by a random angle in [0, max_angle_rad) about a
// random axis, scaled by `scale` and placed at a random root about 3 m in front of the camera.
inline JointPositions RandomTestSkeleton(bool arms_raised, double max_angle_rad, double scale,
                                         core::Rng& rng) {
  std::array<Eigen::Vector3d, bodymodels::kNumJoints> offsets = TestBoneOffsets(arms_raised);
  for (Eigen::Vector3d& offset : offsets) {
    const Eigen::Vector3d axis =
        Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
    offset = scale * (Eigen::AngleAxisd(rng.Uniform(0.0, max_angle_rad), axis) * offset);
  }
  const Eigen::Vector3d root(rng.Uniform(-0.5, 0.5), rng.Uniform(-0.2, 0.2), rng.Uniform(2.5, 3.5));
  return SkeletonFromOffsets(offsets, root);
}

// n skeletons, skeleton i drawn from the stream (seed, kTest, i): RandomTestSkeleton at a scale in
// [0.8, 1.2), arms raised when raised_period > 0 and i % raised_period == raised_period - 1.
inline std::vector<JointPositions> RandomTestSkeletons(int n, uint64_t seed, double max_angle_rad,
                                                       int raised_period) {
  std::vector<JointPositions> skeletons;
  for (int i = 0; i < n; ++i) {
    core::Rng rng = core::Rng::ForItem(seed, core::RngStream::kTest, static_cast<uint64_t>(i));
    const bool raised = raised_period > 0 && i % raised_period == raised_period - 1;
    skeletons.push_back(RandomTestSkeleton(raised, max_angle_rad, rng.Uniform(0.8, 1.2), rng));
  }
  return skeletons;
}

// The message of the bad-input Error that f throws; "no error", or "internal: <message>" for an
// internal Error.
inline std::string BadInputMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::Error& e) {
    return e.kind() == core::ErrorKind::kBadInput ? e.what() : std::string("internal: ") + e.what();
  }
  return "no error";
}

}  // namespace posebench::fitting::internal
