// Small geometric helpers of the auto-rig and the tests: planar cross-sections of a mesh,
// point-in-mesh by ray parity, point-to-segment distance. Meshes are closed triangle meshes.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/mesh.h"

namespace posebench::bodymodels::internal {

// One closed loop of the intersection of a mesh with a plane.
struct SectionLoop {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // Length-weighted mean of the loop, metres.
  double length_m = 0.0;
  Eigen::Vector3d min = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d max = Eigen::Vector3d::Constant(-1e300);
};

// Loops of the section of `mesh` by the plane through `origin` with normal `normal`, ordered by
// their first triangle index (deterministic). Vertices exactly on the plane count as above it.
std::vector<SectionLoop> CrossSection(const core::TriangleMesh& mesh, const Eigen::Vector3d& origin,
                                      const Eigen::Vector3d& normal);

// True when `point` lies inside the closed mesh: odd number of crossings of three axis-aligned
// rays, majority vote (robust to a ray grazing an edge).
bool PointInsideMesh(const core::TriangleMesh& mesh, const Eigen::Vector3d& point);

// Distance from p to the segment [a, b] and the segment parameter t in [0, 1] of the closest point.
double DistanceToSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b, double* t = nullptr);

// Area-weighted centroid of the triangles whose three vertices satisfy `keep`.
template <typename Keep>
Eigen::Vector3d SurfaceCentroid(const core::TriangleMesh& mesh, const Keep& keep) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double area = 0.0;
  for (const auto& t : mesh.triangles) {
    if (!keep(t[0]) || !keep(t[1]) || !keep(t[2])) continue;
    const Eigen::Vector3d a = mesh.positions[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.positions[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.positions[t[2]].cast<double>();
    const double w = 0.5 * (b - a).cross(c - a).norm();
    sum += w * (a + b + c) / 3.0;
    area += w;
  }
  return area > 0.0 ? Eigen::Vector3d(sum / area) : Eigen::Vector3d::Zero();
}

// Edge adjacency of a mesh: neighbours of each vertex in increasing index order.
std::vector<std::vector<uint32_t>> VertexNeighbours(const core::TriangleMesh& mesh);

}  // namespace posebench::bodymodels::internal
