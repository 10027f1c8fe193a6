// Regularity of skeletons (pose-correction paper, §1 and §5.2: a corrected skeleton should be a
// regular pose, not merely close to the ground truth): bone lengths against the subject's
// ground-truth skeleton and joint flexion angles against anatomical limits. Generic over the
// skeleton: the caller passes each joint's parent and the table of limits.
#pragma once

#include <span>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "metrics/joint_metrics.h"
#include "metrics/statistics.h"

namespace posebench::metrics {

// A limit on the flexion at `joint`: the angle between the bone parent -> joint and the bone
// joint -> child, 0 degrees when the two bones are collinear (a straight elbow), 180 when folded
// back. With `lateral_from` / `lateral_to` set (not -1), the limit also refuses a bend in the wrong
// sense: the joint is flagged when ((joint - parent) x (child - joint)) . (x_lateral_to -
// x_lateral_from), normalised by the three lengths, is below -sin(max_reverse_deg) (a knee
// bending forward bends about the hip axis the other way round).
struct FlexionLimit {
  std::string_view name;
  int parent = 0;
  int joint = 0;
  int child = 0;
  double min_deg = 0.0;
  double max_deg = 180.0;
  int lateral_from = -1;
  int lateral_to = -1;
  double max_reverse_deg = 0.0;
};

struct RegularityOptions {
  std::span<const int> parents;  // Each joint's parent, -1 for the root; one bone per non-root.
  std::span<const FlexionLimit> limits;
  // A skeleton keeps its subject's proportions when the mean over bones of |L - L_gt| / L_gt is at
  // most this: a bound on the mean, not on every bone, because 10% of a 7 cm hand bone is below
  // a joint estimator's centimetre noise and no estimate would ever pass a per-bone bound.
  double bone_length_tolerance = 0.25;
};

// The flexion angle at `joint` in degrees, in [0, 180]; NaN if either bone has zero length.
double FlexionAngleDeg(const Eigen::Vector3d& parent, const Eigen::Vector3d& joint,
                       const Eigen::Vector3d& child);

// Whether `limit` is violated by `skeleton` (a degenerate bone counts as a violation: no regular
// skeleton has one).
bool ViolatesLimit(const JointSet& skeleton, const FlexionLimit& limit);

// One skeleton checked against its subject's ground truth.
struct SkeletonCheck {
  double bone_length_error = 0.0;  // Mean over bones of |L - L_gt| / L_gt.
  int angle_violations = 0;
  std::vector<bool> violated;  // One flag per limit, in table order.
  bool regular = false;        // bone_length_error within the tolerance and no limit violated.
};
SkeletonCheck CheckSkeleton(const JointSet& skeleton, const JointSet& ground_truth,
                            const RegularityOptions& options);

// Per frame, bootstrapped over frames: `regularity` the fraction of regular skeletons (higher is
// better), `bone_length_error` the mean relative bone-length deviation (lower is better),
// `angle_violation_fraction` the fraction of (frame, limit) checks violated (lower is better).
// `violations_per_limit` is the fraction of frames violating each limit.
struct RegularitySummary {
  Estimate regularity;
  Estimate bone_length_error;
  Estimate angle_violation_fraction;
  std::vector<double> violations_per_limit;
};
RegularitySummary ScoreRegularity(std::span<const JointSet> ground_truth,
                                  std::span<const JointSet> predicted,
                                  const RegularityOptions& options,
                                  const BootstrapOptions& bootstrap = {});

// Mean error per joint in metres over frames (+inf where any frame misses the joint).
std::vector<double> PerJointMeanError(const Eigen::MatrixXd& errors_m);

}  // namespace posebench::metrics
