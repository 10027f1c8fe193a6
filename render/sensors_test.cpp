#include "render/sensors.h"

#include <cmath>
#include <cstring>
#include <numbers>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "core/error.h"
#include "core/rng.h"
#include "core/thread_pool.h"
#include "render/shapes.h"

namespace posebench::render {
namespace {

core::Camera AxisCamera(int width, int height, double f) {
  return core::Camera{{f, f, 0.5 * (width - 1), 0.5 * (height - 1), width, height},
                      Eigen::Isometry3d::Identity()};
}

std::unique_ptr<Renderer> RendererFor(std::vector<core::TriangleMesh> meshes) {
  auto renderer = CreateRenderer("embree");
  renderer->SetScene(meshes);
  return renderer;
}

struct Stats {
  double mean = 0;
  double stddev = 0;
  int count = 0;
};

Stats ErrorStats(const core::Image<float>& depth, double truth) {
  double sum = 0;
  double sum2 = 0;
  int n = 0;
  for (float z : depth.pixels()) {
    if (z <= 0) continue;
    sum += z - truth;
    sum2 += (z - truth) * (z - truth);
    ++n;
  }
  const double mean = sum / n;
  return {mean, std::sqrt(sum2 / n - mean * mean), n};
}

bool SameBytes(const core::Image<float>& a, const core::Image<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

TEST(KinectAxialSigma, MatchesNguyenAtKnownPoints) {
  EXPECT_NEAR(KinectAxialSigma(0.4, 0.0), 0.0012, 1e-12);
  EXPECT_NEAR(KinectAxialSigma(2.0, 0.0), 0.0012 + 0.0019 * 1.6 * 1.6, 1e-12);
  EXPECT_GT(KinectAxialSigma(2.0, 1.2), KinectAxialSigma(2.0, 0.0));
  EXPECT_NEAR(KinectLateralSigmaPx(0.0), 0.8, 1e-12);
}

TEST(IdealSensor, ReturnsTheRenderedDepth) {
  auto renderer = RendererFor({MakeRectangle(-9, -9, 9, 9, 2.5)});
  const SensorFrame frame = CreateSensor("ideal")->Capture(*renderer, AxisCamera(32, 24, 30), 1, 0);
  EXPECT_TRUE(SameBytes(frame.depth_m, frame.ideal_depth_m));
  EXPECT_NEAR(frame.depth_m(5, 5), 2.5f, 1e-5f);
}

TEST(KinectV1Sensor, AxialNoiseAtTwoMetresHasNguyensSigma) {
  auto renderer = RendererFor({MakeRectangle(-20, -20, 20, 20, 2.0)});
  KinectV1Options options;
  options.disparity_step_px = 0;  // Quantisation alone would add (f b / 8)^-1 z^2 / sqrt(12).
  const SensorFrame frame =
      MakeKinectV1Sensor(options)->Capture(*renderer, AxisCamera(160, 120, 525), 7, 0);
  const Stats stats = ErrorStats(frame.depth_m, 2.0);
  ASSERT_EQ(stats.count, 160 * 120);
  const double sigma = KinectAxialSigma(2.0, 0.0);  // Incidence below 9 degrees: term < 1e-6 m.
  EXPECT_NEAR(stats.stddev, sigma, 0.1 * sigma);
  EXPECT_NEAR(stats.mean, 0.0, 0.1 * sigma);
}

TEST(KinectV1Sensor, DepthLiesOnTheEighthPixelDisparityGrid) {
  auto renderer = RendererFor({MakeRectangle(-20, -20, 20, 20, 2.0)});
  const core::Camera camera = AxisCamera(64, 48, 525);
  const SensorFrame frame = CreateSensor("kinect_v1")->Capture(*renderer, camera, 7, 0);
  const double fb = 525 * 0.075;
  int valid = 0;
  for (float z : frame.depth_m.pixels()) {
    if (z <= 0) continue;
    ++valid;
    const double steps = fb / z * 8.0;
    ASSERT_NEAR(steps, std::round(steps), 1e-3);
  }
  EXPECT_EQ(valid, 64 * 48);
}

TEST(KinectV1Sensor, ProjectorShadowFallsOnTheSideAwayFromTheProjector) {
  // A box 1 m in front of a wall at 3 m; the projector sits 7.5 cm to the camera's right, so the
  // wall just left of the box is lit by nobody.
  const core::TriangleMesh wall = MakeRectangle(-10, -10, 10, 10, 3.0);
  const core::TriangleMesh box = MakeRectangle(-0.2, -0.2, 0.2, 0.2, 2.0);
  auto renderer = RendererFor({wall, box});
  KinectV1Options options;
  options.lateral_noise = false;
  options.dot_window_px = 0;  // The matcher's window would also clear the box's edges.
  const core::Camera camera = AxisCamera(200, 100, 300);
  const SensorFrame frame = MakeKinectV1Sensor(options)->Capture(*renderer, camera, 3, 0);
  // The box covers u = 99.5 +- 300 * 0.2 / 2, pixels 70..129. The projector's ray past the box's
  // left edge meets the wall at x = 0.075 - 0.275 * 3 / 2 = -0.3375 m, u = 65.75: pixels 66..69
  // of the wall are in shadow (pixel 66, a quarter pixel inside, may pass as lit: the test takes
  // the farthest of the four projector pixels around a point). On the right the shadow hides
  // behind the box.
  const int y = 50;
  for (int x = 55; x < 140; ++x) {
    if (x != 66) {
      EXPECT_EQ(frame.depth_m(x, y) == 0.0f, x >= 67 && x <= 69) << "pixel " << x;
    }
  }
  options.projector_shadow = false;
  const SensorFrame unshadowed = MakeKinectV1Sensor(options)->Capture(*renderer, camera, 3, 0);
  for (int x = 60; x < 75; ++x) EXPECT_GT(unshadowed.depth_m(x, y), 0.0f) << x;
}

TEST(KinectV1Sensor, GrazingSurfacesDropOut) {
  for (const auto& [angle_deg, expect_valid] : {std::pair{60.0, true}, std::pair{85.0, false}}) {
    core::TriangleMesh plane = MakeRectangle(-30, -30, 30, 30, 0.0);
    const Eigen::Matrix3f R =
        Eigen::AngleAxisf(static_cast<float>(angle_deg * std::numbers::pi / 180),
                          Eigen::Vector3f::UnitY())
            .matrix();
    for (auto& p : plane.positions) p = R * p + Eigen::Vector3f(0, 0, 2);
    plane.normals.clear();
    auto renderer = RendererFor({plane});
    const SensorFrame frame =
        CreateSensor("kinect_v1")->Capture(*renderer, AxisCamera(9, 9, 20), 5, 0);
    EXPECT_EQ(frame.depth_m(4, 4) > 0.0f, expect_valid) << angle_deg;
    EXPECT_GT(frame.ideal_depth_m(4, 4), 0.0f);
  }
}

TEST(KinectV1Sensor, DotWindowClearsDepthEdgesAndThinStructures) {
  // A 3-pixel-wide pole and a 40-pixel-wide board 1 m in front of a wall at 3 m.
  const core::Camera camera = AxisCamera(160, 120, 200);
  // Pixel u covers x = (u - 79.5) z / 200 m at depth z = 2 m: 0.01 m per pixel.
  const core::TriangleMesh wall = MakeRectangle(-10, -10, 10, 10, 3.0);
  const core::TriangleMesh pole = MakeRectangle(-0.6, -0.3, -0.57, 0.3, 2.0);  // u 20..22
  const core::TriangleMesh board = MakeRectangle(0.1, -0.3, 0.5, 0.3, 2.0);    // u 90..129
  auto renderer = RendererFor({wall, pole, board});
  KinectV1Options options;
  options.lateral_noise = false;
  options.projector_shadow = false;
  options.dot_window_reference_width_px = 160;  // A 9 x 9 window on this 160-pixel image.
  const SensorFrame windowed = MakeKinectV1Sensor(options)->Capture(*renderer, camera, 3, 0);
  options.dot_window_px = 0;
  const SensorFrame plain = MakeKinectV1Sensor(options)->Capture(*renderer, camera, 3, 0);
  const int y = 60;
  // Without the window every pixel is measured; with it the pole vanishes, the board keeps its
  // interior, and pixels within the window's half width of the board's edges lose their depth.
  for (int x = 0; x < 160; ++x) EXPECT_GT(plain.depth_m(x, y), 0.0f) << x;
  for (int x = 20; x <= 22; ++x) EXPECT_EQ(windowed.depth_m(x, y), 0.0f) << x;
  for (int x = 96; x <= 123; ++x) EXPECT_NEAR(windowed.depth_m(x, y), 2.0f, 0.05f) << x;
  for (int x : {89, 90, 91, 128, 129, 130}) EXPECT_EQ(windowed.depth_m(x, y), 0.0f) << x;
  for (int x = 40; x <= 80; ++x) EXPECT_NEAR(windowed.depth_m(x, y), 3.0f, 0.1f) << x;
}

TEST(KinectV1Sensor, SameSeedSameBytesAnyThreadCount) {
  auto renderer = RendererFor(
      {MakeUvSphere(Eigen::Vector3d(0, 0, 2), 0.5, 32, 64), MakeRectangle(-5, -5, 5, 5, 3.0)});
  const auto sensor = CreateSensor("kinect_v1");
  const core::Camera camera = AxisCamera(80, 60, 80);
  const int default_threads = core::DefaultThreadCount();
  core::SetDefaultThreadCount(1);
  const SensorFrame a = sensor->Capture(*renderer, camera, 11, 4);
  core::SetDefaultThreadCount(2);
  const SensorFrame b = sensor->Capture(*renderer, camera, 11, 4);
  const SensorFrame c = sensor->Capture(*renderer, camera, 12, 4);
  const SensorFrame d = sensor->Capture(*renderer, camera, 11, 5);
  core::SetDefaultThreadCount(default_threads);
  EXPECT_TRUE(SameBytes(a.depth_m, b.depth_m));
  EXPECT_FALSE(SameBytes(a.depth_m, c.depth_m));
  EXPECT_FALSE(SameBytes(a.depth_m, d.depth_m));
}

TEST(Sensor, CaptureFromTheCallersRenderGivesCapturesBytes) {
  // A sphere in front of a wall (projector shadow, grazing normals, edges), seen by a caller that
  // renders RGB and triangle ids besides the sensor's buffers.
  auto renderer = RendererFor(
      {MakeUvSphere(Eigen::Vector3d(0, 0, 2), 0.5, 32, 64), MakeRectangle(-5, -5, 5, 5, 3.0)});
  const core::Camera camera = AxisCamera(96, 72, 90);
  for (const char* name : {"ideal", "kinect_v1", "tof"}) {
    const auto sensor = CreateSensor(name);
    RenderRequest request;
    request.buffers = sensor->IdealBuffers();
    request.buffers.rgb = true;
    request.buffers.triangle_id = true;
    GBuffer g;
    renderer->Render(camera, request, g);
    const SensorFrame own = sensor->Capture(*renderer, camera, 11, 4);
    const SensorFrame from = sensor->CaptureFrom(*renderer, camera, g, 11, 4);
    EXPECT_TRUE(SameBytes(own.depth_m, from.depth_m)) << name;
    EXPECT_TRUE(SameBytes(own.ideal_depth_m, from.ideal_depth_m)) << name;
    int valid = 0;
    for (const float z : from.depth_m.pixels()) valid += z > 0.0f;
    EXPECT_GT(valid, 96 * 72 / 2) << name;
  }
  // kinect_v1 reads normals: a depth-only G-buffer is refused, as is one of another size.
  RenderRequest depth_only;
  depth_only.buffers.triangle_id = false;
  GBuffer g;
  renderer->Render(camera, depth_only, g);
  EXPECT_THROW(CreateSensor("kinect_v1")->CaptureFrom(*renderer, camera, g, 1, 0), core::Error);
  EXPECT_THROW(CreateSensor("tof")->CaptureFrom(*renderer, AxisCamera(48, 36, 45), g, 1, 0),
               core::Error);
}

TEST(TofSensor, NoiseMatchesTheFormulaAndFlyingPixelsVanish) {
  auto renderer = RendererFor({MakeRectangle(-20, -20, 20, 20, 2.0)});
  TofOptions options;
  const SensorFrame frame =
      MakeTofSensor(options)->Capture(*renderer, AxisCamera(160, 120, 300), 9, 0);
  const double sigma = 0.0005 + 0.001 * (2.0 - 0.5);
  const Stats stats = ErrorStats(frame.depth_m, 2.0);
  EXPECT_EQ(stats.count, 160 * 120);
  EXPECT_NEAR(stats.stddev, sigma, 0.1 * sigma);

  // A box 1 m in front of the wall: pixels on its edge see both and are dropped.
  auto edged =
      RendererFor({MakeRectangle(-20, -20, 20, 20, 3.0), MakeRectangle(-0.5, -0.5, 0.5, 0.5, 2.0)});
  const core::Camera camera = AxisCamera(101, 101, 100);
  const SensorFrame boxed = MakeTofSensor(options)->Capture(*edged, camera, 9, 0);
  // Box edge at u = 50 +- 25: its 3x3 neighbourhood spans 1 m > 0.8 m.
  int dropped = 0;
  for (int y = 40; y < 60; ++y) dropped += boxed.depth_m(25, y) == 0.0f;
  EXPECT_GT(dropped, 15);
  EXPECT_GT(boxed.depth_m(50, 50), 0.0f);
  EXPECT_GT(boxed.depth_m(5, 50), 0.0f);
}

// A plane at 2 m with a random-dot texture, seen by a 10 cm stereo pair at f = 500: disparity 25.
TEST(StereoSensor, RecoversATexturedPlaneWithinTwoPercent) {
  core::TriangleMesh plane = MakeRectangle(-2, -1.5, 2, 1.5, 2.0);
  core::Image<uint8_t> texture(400, 300, 3);
  core::Rng rng(42);
  for (auto& value : texture.pixels()) value = static_cast<uint8_t>(rng.UniformInt(256));
  plane.materials.push_back({"dots", Eigen::Vector3f::Ones(),
                             std::make_shared<const core::Image<uint8_t>>(std::move(texture))});
  auto renderer = RendererFor({plane});
  StereoOptions options;
  options.baseline_m = 0.1;
  options.vertex_noise_albedo = false;
  const SensorFrame frame =
      MakeStereoSensor(options)->Capture(*renderer, AxisCamera(320, 240, 500), 0, 0);
  EXPECT_FLOAT_EQ(frame.true_disparity_px(160, 120), 25.0f);
  int valid = 0;
  int within = 0;
  for (int y = 20; y < 220; ++y) {
    for (int x = 100; x < 300; ++x) {
      const float z = frame.depth_m(x, y);
      if (z <= 0) continue;
      ++valid;
      within += std::abs(z - 2.0) < 0.02 * 2.0;
    }
  }
  EXPECT_GT(valid, 0.9 * 200 * 200);
  EXPECT_GT(within, 0.99 * valid);
  EXPECT_EQ(frame.left_rgb.channels(), 3);
  EXPECT_EQ(frame.right_rgb.width(), 320);
}

TEST(StereoSensor, SameBytesForOneAndTwoOpenCvThreads) {
  auto renderer = RendererFor(
      {MakeUvSphere(Eigen::Vector3d(0, 0, 2), 0.5, 64, 128), MakeRectangle(-5, -5, 5, 5, 3.0)});
  const auto sensor = CreateSensor("stereo");
  const core::Camera camera = AxisCamera(160, 120, 150);
  const int cv_threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const SensorFrame a = sensor->Capture(*renderer, camera, 0, 0);
  cv::setNumThreads(2);
  const SensorFrame b = sensor->Capture(*renderer, camera, 0, 0);
  cv::setNumThreads(cv_threads);
  EXPECT_TRUE(SameBytes(a.depth_m, b.depth_m));
}

TEST(CreateSensor, ReadsOptionsAndRefusesUnknownKeysAndNames) {
  const core::ConfigNode config =
      core::ParseYamlConfig("baseline_m: 0.5\nnum_disparities: 32\n", "stereo.yaml");
  EXPECT_EQ(CreateSensor("stereo", &config)->Parameters()["baseline_m"], 0.5);
  const core::ConfigNode typo = core::ParseYamlConfig("baselin_m: 0.5\n", "stereo.yaml");
  EXPECT_THROW(CreateSensor("stereo", &typo), core::Error);
  EXPECT_THROW(CreateSensor("lidar"), core::Error);
}

// Parameters() is recorded in meta.json and dataset manifests: its keys, values and formatting
// are part of every dataset's bytes.
TEST(Sensor, ParametersRecordEveryOptionAsDatasetsDo) {
  EXPECT_EQ(CreateSensor("ideal")->Parameters().dump(), "{}");
  EXPECT_EQ(CreateSensor("kinect_v1")->Parameters().dump(),
            R"({"axial_noise":true,"baseline_m":0.075,"disparity_step_px":0.125,)"
            R"("dot_density":0.25,"dot_max_spread_px":0.35,)"
            R"("dot_min_valid_fraction":0.8333333333333334,"dot_window_px":9,)"
            R"("dot_window_reference_width_px":640,"lateral_noise":true,"max_depth_m":4.5,)"
            R"("max_incidence_deg":80.0,"min_depth_m":0.4,"projector_shadow":true,)"
            R"("shadow_tolerance_m":0.01})");
  EXPECT_EQ(CreateSensor("tof")->Parameters().dump(),
            R"({"flying_pixel_threshold_m":0.8,"noise_base_m":0.0005,"noise_onset_m":0.5,)"
            R"("noise_slope":0.001,"pixel_shift_px":0.25})");
  EXPECT_EQ(CreateSensor("stereo")->Parameters().dump(),
            R"({"baseline_m":0.3,"block_size":5,"disp12_max_diff":1,"mask_background":true,)"
            R"("min_disparity":0,"mode":"MODE_SGBM_3WAY","num_disparities":64,"p1":600,)"
            R"("p2":2400,"speckle_range":2,"speckle_window_size":100,"uniqueness_ratio":15,)"
            R"("vertex_noise_albedo":true})");
  const core::ConfigNode sgbm =
      core::ParseYamlConfig("three_way: false\nblock_size: 7\n", "stereo.yaml");
  EXPECT_EQ(CreateSensor("stereo", &sgbm)->Parameters().dump(),
            R"({"baseline_m":0.3,"block_size":7,"disp12_max_diff":1,"mask_background":true,)"
            R"("min_disparity":0,"mode":"MODE_SGBM","num_disparities":64,"p1":1176,)"
            R"("p2":4704,"speckle_range":2,"speckle_window_size":100,"uniqueness_ratio":15,)"
            R"("vertex_noise_albedo":true})");
}

// Every key that Parameters() records is an option CreateSensor reads: a config of all of them at
// other values gives those values back.
TEST(CreateSensor, ReadsBackEveryRecordedParameter) {
  for (const char* name : {"kinect_v1", "tof"}) {
    core::Json changed = CreateSensor(name)->Parameters();
    ASSERT_FALSE(changed.empty()) << name;
    for (auto& [key, value] : changed.items()) {
      if (value.is_boolean()) value = !value.get<bool>();
      if (value.is_number_integer()) value = value.get<int>() + 2;
      if (value.is_number_float()) value = 0.5 * value.get<double>();
    }
    const core::ConfigNode config = core::ParseYamlConfig(changed.dump(), "sensor.yaml");
    EXPECT_EQ(CreateSensor(name, &config)->Parameters(), changed) << name;
  }
  // stereo records three_way as OpenCV's mode, and the penalties P1 and P2 it derives.
  const core::ConfigNode sgbm = core::ParseYamlConfig("three_way: false\n", "stereo.yaml");
  const core::Json stereo = CreateSensor("stereo", &sgbm)->Parameters();
  EXPECT_EQ(stereo["mode"], "MODE_SGBM");
  EXPECT_FALSE(stereo.contains("three_way"));
}

TEST(CreateSensor, AValueOfTheWrongTypeIsAnErrorNamingItsKey) {
  const core::ConfigNode config = core::ParseYamlConfig("dot_window_px: wide\n", "kinect.yaml");
  try {
    CreateSensor("kinect_v1", &config);
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("kinect.yaml: dot_window_px"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace posebench::render
