// The correspondence step of articulated ICP (MSIG paper §4.4.2): θ held fixed, each depth point
// is paired with the closest visible vertex of the posed model, found in a k-d tree (nanoflann)
// over the posed vertices whose normal faces the camera.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "bodymodels/lbs.h"
#include "fitting/fit_body.h"
#include "fitting/fit_pose.h"
#include "fitting/internal/pose_energy.h"

namespace posebench::fitting::internal {

struct ClosestPoints {
  std::vector<DataPoint> points;  // Pairs within options.icp_max_distance_m.
  // Σ w_i ρ(icp_max_distance_m) over the farther (dropped) points, so that the energy of
  // different correspondence sets stays comparable: ρ is in effect truncated at that distance.
  double dropped_energy = 0.0;
};

// Depth points with a non-finite value or z <= 0 are skipped; the rest are subsampled by an even
// stride to options.max_correspondences, weights scaled as MakeDataPoints does.
ClosestPoints ClosestVisibleVertices(const FitBody& body, const bodymodels::PoseVector& theta,
                                     std::span<const Eigen::Vector3d> depth_points_m,
                                     const FitOptions& options);

}  // namespace posebench::fitting::internal
