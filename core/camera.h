// Cameras in OpenCV's convention: camera frame x right, y down, z forward; pixel (u, v) has its
// centre at integer coordinates, so pixel (0, 0) covers [-0.5, 0.5) x [-0.5, 0.5). Distances are in
// metres. Transforms name their frames: T_world_from_camera maps camera coordinates to world ones.
#pragma once

#include <string_view>

#include <Eigen/Geometry>
#include <nlohmann/json_fwd.hpp>

namespace posebench::core {

// Pinhole intrinsics, no distortion: u = fx * x / z + cx, v = fy * y / z + cy.
struct PinholeIntrinsics {
  double fx = 0.0;  // Focal length in pixels.
  double fy = 0.0;
  double cx = 0.0;  // Principal point in pixels (pixel-centre convention).
  double cy = 0.0;
  int width = 0;  // Image size in pixels.
  int height = 0;

  // Square pixels with the given horizontal field of view and the principal point at the image
  // centre ((width - 1) / 2, (height - 1) / 2).
  static PinholeIntrinsics FromHorizontalFov(int width, int height, double horizontal_fov_deg);

  // The 3x3 calibration matrix K.
  Eigen::Matrix3d K() const;

  // Pixel coordinates of a camera-frame point; the point must be in front (z > 0).
  Eigen::Vector2d Project(const Eigen::Vector3d& p_camera) const;
  // The camera-frame point at pixel `pixel` whose z (depth along the optical axis) is depth_m.
  Eigen::Vector3d Unproject(const Eigen::Vector2d& pixel, double depth_m) const;
  // The viewing ray through `pixel`, scaled so that its z component is 1.
  Eigen::Vector3d RayDirection(const Eigen::Vector2d& pixel) const;
  // True when `pixel` falls on the image, i.e. in [-0.5, width - 0.5) x [-0.5, height - 0.5).
  bool InImage(const Eigen::Vector2d& pixel) const;

  // Throws a bad-input Error naming `where` unless sizes and focal lengths are positive and finite.
  void Validate(std::string_view where) const;

  bool operator==(const PinholeIntrinsics&) const = default;
};

// A posed pinhole camera.
struct Camera {
  PinholeIntrinsics intrinsics;
  Eigen::Isometry3d T_world_from_camera = Eigen::Isometry3d::Identity();

  Eigen::Vector3d CameraFromWorld(const Eigen::Vector3d& p_world) const;
  Eigen::Vector3d WorldFromCamera(const Eigen::Vector3d& p_camera) const;
  Eigen::Vector2d ProjectWorld(const Eigen::Vector3d& p_world) const;
};

// A rectified stereo pair: both cameras share intrinsics and orientation; the right camera sits
// baseline_m along the left camera's +x axis. Disparity d = u_left - u_right = fx * baseline / z.
struct StereoRig {
  PinholeIntrinsics intrinsics;
  double baseline_m = 0.0;
  Eigen::Isometry3d T_world_from_left = Eigen::Isometry3d::Identity();

  Eigen::Isometry3d T_world_from_right() const;
  Camera Left() const;
  Camera Right() const;
  // d = fx * b / z, in pixels. depth_m must be positive.
  double DisparityFromDepth(double depth_m) const;
  // z = fx * b / d, in metres. disparity_px must be positive.
  double DepthFromDisparity(double disparity_px) const;

  void Validate(std::string_view where) const;
};

// JSON: {"fx", "fy", "cx", "cy", "width", "height"}.
nlohmann::json IntrinsicsToJson(const PinholeIntrinsics& intrinsics);
// Reads the object written by IntrinsicsToJson; errors name `where` and the key.
PinholeIntrinsics IntrinsicsFromJson(const nlohmann::json& json, std::string_view where);
// A 4x4 row-major matrix as a JSON array of 4 arrays.
nlohmann::json IsometryToJson(const Eigen::Isometry3d& transform);

}  // namespace posebench::core
