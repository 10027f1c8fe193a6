#include "core/camera.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/rng.h"

namespace posebench::core {
namespace {

PinholeIntrinsics Kinect() {
  return {525.0, 525.0, 319.5, 239.5, 640, 480};
}

TEST(PinholeIntrinsics, ProjectUnprojectRoundTrip) {
  const PinholeIntrinsics k = Kinect();
  Rng rng(42);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector2d pixel(rng.Uniform(-0.5, 639.5), rng.Uniform(-0.5, 479.5));
    const double depth_m = rng.Uniform(0.3, 50.0);
    const Eigen::Vector3d p = k.Unproject(pixel, depth_m);
    EXPECT_NEAR(p.z(), depth_m, 1e-12);
    EXPECT_LT((k.Project(p) - pixel).norm(), 1e-9);
  }
}

TEST(PinholeIntrinsics, PixelCentresAreAtIntegerCoordinates) {
  // With cx = (width - 1) / 2 the optical axis hits the centre between the two middle pixels, and
  // the image spans u in [-0.5, width - 0.5).
  const PinholeIntrinsics k = PinholeIntrinsics::FromHorizontalFov(640, 480, 90.0);
  EXPECT_DOUBLE_EQ(k.cx, 319.5);
  EXPECT_DOUBLE_EQ(k.cy, 239.5);
  EXPECT_EQ(k.Project({0.0, 0.0, 2.0}), Eigen::Vector2d(319.5, 239.5));
  // A 90 degree field of view: the left image edge (u = -0.5) is at 45 degrees.
  const Eigen::Vector3d left_edge = k.RayDirection({-0.5, 239.5});
  EXPECT_NEAR(std::atan2(-left_edge.x(), left_edge.z()), std::numbers::pi / 4, 1e-12);
  EXPECT_TRUE(k.InImage({-0.5, -0.5}));
  EXPECT_FALSE(k.InImage({639.5, 0.0}));
  EXPECT_TRUE(k.InImage({639.49, 479.49}));
  // The centre of pixel (0, 0) lies half a pixel inside the edge.
  EXPECT_NEAR(k.Project(k.Unproject({0.0, 0.0}, 1.0)).x(), 0.0, 1e-12);
}

TEST(Camera, WorldPointsRoundTripThroughPose) {
  Camera camera{Kinect(), Eigen::Isometry3d::Identity()};
  camera.T_world_from_camera.linear() =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  camera.T_world_from_camera.translation() = Eigen::Vector3d(0.1, -1.2, 3.0);
  const Eigen::Vector3d p_world(0.4, 0.5, 6.0);
  EXPECT_LT((camera.WorldFromCamera(camera.CameraFromWorld(p_world)) - p_world).norm(), 1e-12);
  // The camera centre maps to the camera-frame origin.
  EXPECT_LT(camera.CameraFromWorld(camera.T_world_from_camera.translation()).norm(), 1e-12);
}

TEST(StereoRig, DisparityMatchesProjectionInBothCameras) {
  StereoRig rig{Kinect(), 0.3, Eigen::Isometry3d::Identity()};
  const Eigen::Vector3d p_world(1.0, 0.5, 12.0);
  const double u_left = rig.Left().ProjectWorld(p_world).x();
  const double u_right = rig.Right().ProjectWorld(p_world).x();
  EXPECT_NEAR(u_left - u_right, rig.DisparityFromDepth(12.0), 1e-9);
  EXPECT_NEAR(rig.DepthFromDisparity(rig.DisparityFromDepth(12.0)), 12.0, 1e-12);
}

TEST(PinholeIntrinsics, JsonRoundTripAndBadInput) {
  const PinholeIntrinsics k = Kinect();
  EXPECT_EQ(IntrinsicsFromJson(IntrinsicsToJson(k), "test"), k);
  nlohmann::json broken = IntrinsicsToJson(k);
  broken.erase("fy");
  try {
    IntrinsicsFromJson(broken, "camera.json");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    EXPECT_NE(std::string(e.what()).find("camera.json: fy"), std::string::npos) << e.what();
  }
  PinholeIntrinsics negative = k;
  negative.fx = -1.0;
  EXPECT_THROW(negative.Validate("camera"), Error);
}

}  // namespace
}  // namespace posebench::core
