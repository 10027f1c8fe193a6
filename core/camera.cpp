#include "core/camera.h"

#include <cmath>
#include <numbers>

#include <nlohmann/json.hpp>

#include "core/error.h"

namespace posebench::core {

PinholeIntrinsics PinholeIntrinsics::FromHorizontalFov(int width, int height,
                                                       double horizontal_fov_deg) {
  PinholeIntrinsics k;
  k.width = width;
  k.height = height;
  const double half_fov_rad = 0.5 * horizontal_fov_deg * std::numbers::pi / 180.0;
  // The image spans width pixels edge to edge, i.e. from u = -0.5 to u = width - 0.5.
  k.fx = 0.5 * width / std::tan(half_fov_rad);
  k.fy = k.fx;
  k.cx = 0.5 * (width - 1);
  k.cy = 0.5 * (height - 1);
  return k;
}

Eigen::Matrix3d PinholeIntrinsics::K() const {
  Eigen::Matrix3d k;
  k << fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0;
  return k;
}

Eigen::Vector2d PinholeIntrinsics::Project(const Eigen::Vector3d& p_camera) const {
  return {fx * p_camera.x() / p_camera.z() + cx, fy * p_camera.y() / p_camera.z() + cy};
}

Eigen::Vector3d PinholeIntrinsics::Unproject(const Eigen::Vector2d& pixel, double depth_m) const {
  return RayDirection(pixel) * depth_m;
}

Eigen::Vector3d PinholeIntrinsics::RayDirection(const Eigen::Vector2d& pixel) const {
  return {(pixel.x() - cx) / fx, (pixel.y() - cy) / fy, 1.0};
}

bool PinholeIntrinsics::InImage(const Eigen::Vector2d& pixel) const {
  return pixel.x() >= -0.5 && pixel.x() < width - 0.5 && pixel.y() >= -0.5 &&
         pixel.y() < height - 0.5;
}

void PinholeIntrinsics::Validate(std::string_view where) const {
  if (width <= 0 || height <= 0) {
    throw Error::BadInput(where, StrCat("image size must be positive, got ", width, "x", height));
  }
  if (!(std::isfinite(fx) && fx > 0.0 && std::isfinite(fy) && fy > 0.0)) {
    throw Error::BadInput(where, StrCat("focal lengths must be positive, got fx=", fx, " fy=", fy));
  }
  if (!(std::isfinite(cx) && std::isfinite(cy))) {
    throw Error::BadInput(where, "principal point must be finite");
  }
}

Eigen::Vector3d Camera::CameraFromWorld(const Eigen::Vector3d& p_world) const {
  return T_world_from_camera.inverse(Eigen::Isometry) * p_world;
}

Eigen::Vector3d Camera::WorldFromCamera(const Eigen::Vector3d& p_camera) const {
  return T_world_from_camera * p_camera;
}

Eigen::Vector2d Camera::ProjectWorld(const Eigen::Vector3d& p_world) const {
  return intrinsics.Project(CameraFromWorld(p_world));
}

Eigen::Isometry3d StereoRig::T_world_from_right() const {
  Eigen::Isometry3d T_left_from_right = Eigen::Isometry3d::Identity();
  T_left_from_right.translation() = Eigen::Vector3d(baseline_m, 0.0, 0.0);
  return T_world_from_left * T_left_from_right;
}

Camera StereoRig::Left() const {
  return Camera{intrinsics, T_world_from_left};
}
Camera StereoRig::Right() const {
  return Camera{intrinsics, T_world_from_right()};
}

double StereoRig::DisparityFromDepth(double depth_m) const {
  return intrinsics.fx * baseline_m / depth_m;
}

double StereoRig::DepthFromDisparity(double disparity_px) const {
  return intrinsics.fx * baseline_m / disparity_px;
}

void StereoRig::Validate(std::string_view where) const {
  intrinsics.Validate(where);
  if (!(std::isfinite(baseline_m) && baseline_m > 0.0)) {
    throw Error::BadInput(where, StrCat("stereo baseline must be positive, got ", baseline_m));
  }
}

nlohmann::json IntrinsicsToJson(const PinholeIntrinsics& k) {
  return {{"fx", k.fx}, {"fy", k.fy},       {"cx", k.cx},
          {"cy", k.cy}, {"width", k.width}, {"height", k.height}};
}

PinholeIntrinsics IntrinsicsFromJson(const nlohmann::json& json, std::string_view where) {
  if (!json.is_object()) throw Error::BadInput(where, "intrinsics must be a JSON object");
  auto number = [&](const char* key) {
    const auto it = json.find(key);
    if (it == json.end() || !it->is_number()) {
      throw Error::BadInput(StrCat(where, ": ", key), "missing or not a number");
    }
    return it->get<double>();
  };
  auto integer = [&](const char* key) {
    const auto it = json.find(key);
    if (it == json.end() || !it->is_number_integer()) {
      throw Error::BadInput(StrCat(where, ": ", key), "missing or not an integer");
    }
    return it->get<int>();
  };
  PinholeIntrinsics k{number("fx"), number("fy"),     number("cx"),
                      number("cy"), integer("width"), integer("height")};
  k.Validate(where);
  return k;
}

nlohmann::json IsometryToJson(const Eigen::Isometry3d& transform) {
  nlohmann::json rows = nlohmann::json::array();
  const Eigen::Matrix4d m = transform.matrix();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

}  // namespace posebench::core
