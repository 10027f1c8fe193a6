// Intersection spheres of MSIG §4.2.3: a coarse interior of each leg, 15 spheres equally spaced
// from hip to ankle, each attached to one limb (the thigh's spheres to the hip joint, the shin's to
// the knee), with radii small enough that every sphere lies inside the rest mesh.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "bodymodels/rig.h"
#include "core/mesh.h"

namespace posebench::bodymodels {

struct IntersectionSphere {
  Eigen::Vector3f center_m;  // Rest pose, body frame.
  float radius_m = 0.0f;
  int limb = 0;  // The joint whose transform moves the sphere.
  int leg = 0;   // 0 left, 1 right.
};

inline constexpr int kSpheresPerLeg = 15;

struct SphereOptions {
  double radius_fraction =
      0.8;  // Radius = this x the distance from the centre to the nearest vertex.
};

// 2 x 15 spheres: left leg first, each from hip (index 0) to ankle (index 14).
std::vector<IntersectionSphere> LegIntersectionSpheres(const core::TriangleMesh& mesh,
                                                       const Rig& rig,
                                                       const SphereOptions& options = {});

}  // namespace posebench::bodymodels
