#include "render/shapes.h"

#include <cmath>
#include <numbers>

namespace posebench::render {

core::TriangleMesh MakeRectangle(double x0, double y0, double x1, double y1, double z) {
  core::TriangleMesh mesh;
  const auto zf = static_cast<float>(z);
  mesh.positions = {{static_cast<float>(x0), static_cast<float>(y0), zf},
                    {static_cast<float>(x1), static_cast<float>(y0), zf},
                    {static_cast<float>(x1), static_cast<float>(y1), zf},
                    {static_cast<float>(x0), static_cast<float>(y1), zf}};
  mesh.normals.assign(4, -Eigen::Vector3f::UnitZ());
  mesh.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  mesh.triangles = {{0, 2, 1}, {0, 3, 2}};
  return mesh;
}

core::TriangleMesh MakeUvSphere(const Eigen::Vector3d& centre, double radius, int rings,
                                int segments) {
  core::TriangleMesh mesh;
  for (int r = 0; r <= rings; ++r) {
    const double theta = std::numbers::pi * r / rings;  // From the -z pole.
    for (int s = 0; s <= segments; ++s) {
      const double phi = 2.0 * std::numbers::pi * s / segments;
      const Eigen::Vector3d n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                              -std::cos(theta));
      mesh.positions.push_back((centre + radius * n).cast<float>());
      mesh.normals.push_back(n.cast<float>());
      mesh.uvs.emplace_back(static_cast<float>(s) / segments, static_cast<float>(r) / rings);
    }
  }
  const auto index = [&](int r, int s) { return static_cast<uint32_t>(r * (segments + 1) + s); };
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      if (r > 0) mesh.triangles.push_back({index(r, s), index(r, s + 1), index(r + 1, s)});
      if (r + 1 < rings)
        mesh.triangles.push_back({index(r, s + 1), index(r + 1, s + 1), index(r + 1, s)});
    }
  }
  return mesh;
}

core::TriangleMesh MakeCube(const Eigen::Vector3d& centre, double size) {
  core::TriangleMesh mesh;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner((i & 1) - 0.5, ((i >> 1) & 1) - 0.5, ((i >> 2) & 1) - 0.5);
    mesh.positions.push_back((centre + size * corner).cast<float>());
  }
  mesh.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return mesh;
}

core::Camera LookAt(const core::PinholeIntrinsics& intrinsics, const Eigen::Vector3d& eye,
                    const Eigen::Vector3d& target, const Eigen::Vector3d& up_world) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(up_world).normalized();  // Image right; y = z x x is down.
  const Eigen::Vector3d y = z.cross(x);
  core::Camera camera;
  camera.intrinsics = intrinsics;
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  camera.T_world_from_camera.linear() = R;
  camera.T_world_from_camera.translation() = eye;
  return camera;
}

core::Camera OrbitCamera(const core::PinholeIntrinsics& intrinsics, const Eigen::Vector3d& target,
                         double distance_m, double yaw_deg) {
  const double yaw = yaw_deg * std::numbers::pi / 180.0;
  const Eigen::Vector3d eye =
      target + distance_m * Eigen::Vector3d(std::sin(yaw), 0, std::cos(yaw));
  return LookAt(intrinsics, eye, target, Eigen::Vector3d::UnitY());
}

}  // namespace posebench::render
