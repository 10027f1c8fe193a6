#include "metrics/skeleton_metrics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "core/error.h"

namespace posebench::metrics {
namespace {

constexpr double kDegenerateBone_m = 1e-9;

Eigen::Vector3d Row(const JointSet& s, int joint) {
  return s.row(joint).transpose();
}

}  // namespace

double FlexionAngleDeg(const Eigen::Vector3d& parent, const Eigen::Vector3d& joint,
                       const Eigen::Vector3d& child) {
  const Eigen::Vector3d a = joint - parent;
  const Eigen::Vector3d b = child - joint;
  if (a.norm() < kDegenerateBone_m || b.norm() < kDegenerateBone_m) return std::nan("");
  // atan2 of |a x b| and a . b stays accurate near 0 and 180 degrees, where acos does not.
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
}

bool ViolatesLimit(const JointSet& skeleton, const FlexionLimit& limit) {
  const Eigen::Vector3d p = Row(skeleton, limit.parent);
  const Eigen::Vector3d j = Row(skeleton, limit.joint);
  const Eigen::Vector3d c = Row(skeleton, limit.child);
  const double angle = FlexionAngleDeg(p, j, c);
  if (!(angle >= limit.min_deg && angle <= limit.max_deg)) return true;  // NaN included.
  if (limit.lateral_from < 0 || limit.lateral_to < 0) return false;
  const Eigen::Vector3d a = j - p;
  const Eigen::Vector3d b = c - j;
  const Eigen::Vector3d lateral =
      Row(skeleton, limit.lateral_to) - Row(skeleton, limit.lateral_from);
  if (lateral.norm() < kDegenerateBone_m) return true;
  const double sense = a.cross(b).dot(lateral) / (a.norm() * b.norm() * lateral.norm());
  return sense < -std::sin(limit.max_reverse_deg * std::numbers::pi / 180.0);
}

SkeletonCheck CheckSkeleton(const JointSet& skeleton, const JointSet& ground_truth,
                            const RegularityOptions& options) {
  const auto joints = static_cast<Eigen::Index>(options.parents.size());
  if (skeleton.rows() != joints || ground_truth.rows() != joints)
    throw core::Error::Internal(core::StrCat("CheckSkeleton: ", skeleton.rows(), " and ",
                                             ground_truth.rows(), " joints, expected ", joints));
  SkeletonCheck check;
  int bones = 0;
  for (int j = 0; j < static_cast<int>(joints); ++j) {
    const int parent = options.parents[static_cast<size_t>(j)];
    if (parent < 0) continue;
    const double gt = (Row(ground_truth, j) - Row(ground_truth, parent)).norm();
    if (gt < kDegenerateBone_m) continue;  // No length to compare against.
    const double length = (Row(skeleton, j) - Row(skeleton, parent)).norm();
    // A NaN length (a missing joint) is as far from the ground truth as possible.
    const double deviation = std::isfinite(length) ? std::abs(length - gt) / gt : 1.0;
    check.bone_length_error += deviation;
    ++bones;
  }
  if (bones > 0) check.bone_length_error /= bones;
  check.violated.reserve(options.limits.size());
  for (const FlexionLimit& limit : options.limits) {
    const bool violated = ViolatesLimit(skeleton, limit);
    check.violated.push_back(violated);
    check.angle_violations += violated;
  }
  check.regular =
      check.bone_length_error <= options.bone_length_tolerance && check.angle_violations == 0;
  return check;
}

RegularitySummary ScoreRegularity(std::span<const JointSet> ground_truth,
                                  std::span<const JointSet> predicted,
                                  const RegularityOptions& options,
                                  const BootstrapOptions& bootstrap) {
  if (ground_truth.size() != predicted.size())
    throw core::Error::Internal(core::StrCat("ScoreRegularity: ", predicted.size(),
                                             " frames predicted, ", ground_truth.size(),
                                             " in the ground truth"));
  const size_t frames = ground_truth.size();
  const size_t limits = options.limits.size();
  std::vector<double> regular(frames), bone_error(frames), violations(frames);
  RegularitySummary summary;
  summary.violations_per_limit.assign(limits, 0.0);
  for (size_t f = 0; f < frames; ++f) {
    const SkeletonCheck check = CheckSkeleton(predicted[f], ground_truth[f], options);
    regular[f] = check.regular;
    bone_error[f] = check.bone_length_error;
    violations[f] = limits == 0 ? 0.0 : static_cast<double>(check.angle_violations) / limits;
    for (size_t l = 0; l < limits; ++l) summary.violations_per_limit[l] += check.violated[l];
  }
  if (frames > 0)
    for (double& v : summary.violations_per_limit) v /= static_cast<double>(frames);
  summary.regularity = BootstrapMean(regular, bootstrap);
  summary.bone_length_error = BootstrapMean(bone_error, bootstrap);
  summary.angle_violation_fraction = BootstrapMean(violations, bootstrap);
  return summary;
}

std::vector<double> PerJointMeanError(const Eigen::MatrixXd& errors_m) {
  std::vector<double> mean(static_cast<size_t>(errors_m.cols()), std::nan(""));
  if (errors_m.rows() == 0) return mean;
  for (Eigen::Index j = 0; j < errors_m.cols(); ++j)
    mean[static_cast<size_t>(j)] = errors_m.col(j).mean();
  return mean;
}

}  // namespace posebench::metrics
