// Meshes with closed-form images, for tests, benchmarks and examples (a plane, a UV sphere, a
// cube), and a look-at camera. Positions in metres.
#pragma once

#include <Eigen/Core>

#include "core/camera.h"
#include "core/mesh.h"

namespace posebench::render {

// The rectangle [x0, x1] x [y0, y1] at z = z (two triangles, normal -z, UVs spanning [0, 1]).
core::TriangleMesh MakeRectangle(double x0, double y0, double x1, double y1, double z);
// A UV sphere: `rings` latitude bands and `segments` longitudes, poles on the z axis, vertices on
// the sphere, outward normals, UVs (u = longitude, v = latitude).
core::TriangleMesh MakeUvSphere(const Eigen::Vector3d& centre, double radius, int rings,
                                int segments);
// The axis-aligned cube of edge `size` centred at `centre`: 8 vertices, 12 triangles, two per face
// in the order -z, +z, -y, +y, -x, +x (triangle ids 1-2, 3-4, ...), counter-clockwise from outside.
core::TriangleMesh MakeCube(const Eigen::Vector3d& centre, double size);

// A camera at `eye` whose optical axis (+z) points at `target`, with image "up" (-y) as close to
// `up_world` as possible. eye != target and up_world not parallel to the axis.
core::Camera LookAt(const core::PinholeIntrinsics& intrinsics, const Eigen::Vector3d& eye,
                    const Eigen::Vector3d& target,
                    const Eigen::Vector3d& up_world = Eigen::Vector3d::UnitY());

// A camera `distance_m` from `target`, level with it, looking at it with world +y up: yaw 0 sits on
// the +z side (facing a body that faces +z), positive yaw turns it counter-clockwise seen from
// above (towards +x).
core::Camera OrbitCamera(const core::PinholeIntrinsics& intrinsics, const Eigen::Vector3d& target,
                         double distance_m, double yaw_deg);

}  // namespace posebench::render
