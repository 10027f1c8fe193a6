#include "scenes/human_depth.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/file.h"
#include "core/png.h"
#include "core/temp_dir.h"
#include "core/thread_pool.h"
#include "render/renderer.h"
#include "scenes/dataset.h"
#include "scenes/generators.h"
#include "scenes/human_dataset.h"
#include "scenes/human_scene.h"

namespace posebench::scenes {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A tiny, fast configuration: the capsule body, one clip, 64x48 images, clutter and cropping on.
constexpr std::string_view kTinyConfig = R"(kind: human_depth
seed: 11
frames: 4
body: {model: capsule, kernel_points: 64, shapes: [3, 7, 12]}
pose: {clips: [bvh_01_01], perturbations_per_pose: 0, min_mean_joint_distance_m: 0.3}
camera: {width: 64, height: 48, distance_min_m: 2.0, distance_max_m: 3.0}
crop: {probability: 0.3}
clutter: {max_boxes: 2, probability: 0.7}
)";

const FrameGenerator& TinyGenerator() {
  static const LoadedGenerator loaded = LoadGeneratorFromText(kTinyConfig, "tiny.yaml");
  return *loaded.generator;
}

GenerateOptions Options(int64_t frames, Shard shard = {}) {
  GenerateOptions options;
  options.frames = frames;
  options.shard = shard;
  options.progress.mode = core::ProgressMode::kSilent;
  return options;
}

std::string BadInputMessage(std::string_view yaml) {
  try {
    LoadGeneratorFromText(yaml, "bad.yaml");
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << yaml;
  return "";
}

TEST(HumanDepth, TorsoYawIsZeroFacingTheCameraAndSignedAboutUp) {
  std::array<Eigen::Vector3d, bodymodels::kNumJoints> joints;
  joints.fill(Eigen::Vector3d::Zero());
  // Facing +z: the body's left (+x) minus its right.
  joints[bodymodels::Index(bodymodels::Joint::kShoulderLeft)] = Eigen::Vector3d(0.2, 1.4, 0);
  joints[bodymodels::Index(bodymodels::Joint::kShoulderRight)] = Eigen::Vector3d(-0.2, 1.4, 0);
  EXPECT_NEAR(TorsoYawDeg(joints, Eigen::Vector3d(0, 1.5, 3)), 0.0, 1e-9);
  EXPECT_NEAR(TorsoYawDeg(joints, Eigen::Vector3d(0, 1.5, -3)), 180.0, 1e-9);
  EXPECT_NEAR(TorsoYawDeg(joints, Eigen::Vector3d(3, 1.5, 0)), -90.0, 1e-9);
  EXPECT_NEAR(TorsoYawDeg(joints, Eigen::Vector3d(-3, 1.5, 0)), 90.0, 1e-9);
}

TEST(HumanDepth, IdenticalBytesForOneAndTwoThreadsAndForMergedShards) {
  core::ScopedTempDir dir;
  core::SetDefaultThreadCount(1);
  GenerateDataset(TinyGenerator(), dir / "one", Options(4));
  core::SetDefaultThreadCount(2);
  GenerateDataset(TinyGenerator(), dir / "two", Options(4));
  std::vector<fs::path> shards;
  for (int i = 0; i < 3; ++i) {
    shards.push_back(dir / core::StrCat("shard", i));
    GenerateDataset(TinyGenerator(), shards.back(), Options(4, Shard{i, 3}));
  }
  MergeDatasets(shards, dir / "merged");
  const std::string one = core::ReadFileToString(dir / "one/manifest.json");
  EXPECT_EQ(one, core::ReadFileToString(dir / "two/manifest.json"));
  EXPECT_EQ(one, core::ReadFileToString(dir / "merged/manifest.json"));
  EXPECT_TRUE(VerifyDataset(dir / "merged").ok());
  // Frames differ from each other (the draw depends on the frame).
  EXPECT_NE(core::ReadFileToString(dir / "one/frames/000000/depth.exr"),
            core::ReadFileToString(dir / "one/frames/000001/depth.exr"));
}

TEST(HumanDepth, ReaderReturnsWhatWasRendered) {
  core::ScopedTempDir dir;
  GenerateDataset(TinyGenerator(), dir / "d", Options(3));
  const HumanDataset data = HumanDataset::Open(dir / "d");
  EXPECT_EQ(data.frames(), 3);
  EXPECT_EQ(data.width(), 64);
  EXPECT_EQ(data.height(), 48);
  EXPECT_EQ(data.joint_names().size(), 20u);
  EXPECT_EQ(data.part_names().size(), 31u);

  // Render the same frames independently from the same options and compare.
  GeneratorConfig config(core::ParseYamlConfig(kTinyConfig, "tiny.yaml"));
  const HumanScene scene(ReadHumanSceneOptions(config), 11);
  auto renderer = render::CreateRenderer("embree");
  renderer->SetScene(scene.SceneMeshes());
  for (int64_t k = 0; k < 3; ++k) {
    const HumanFrameDraw draw = scene.Draw(k);
    renderer->UpdatePositions(0, draw.vertices_world);
    for (int b = 0; b < scene.options().clutter_max_boxes; ++b)
      renderer->UpdatePositions(scene.first_box_mesh() + b, scene.BoxPositions(draw, b));
    render::GBuffer g;
    renderer->Render(draw.camera, scene.LabelRequest(), g);
    const HumanLabels labels = scene.Label(draw, g);

    HumanFrameBuffers all;
    all.correspondences = true;
    const HumanFrame f = data.Read(k, all);
    EXPECT_TRUE(core::SameContents<float>(f.depth_m, labels.gt_depth_m)) << k;
    EXPECT_TRUE(core::SameContents<float>(f.gt_depth_m, labels.gt_depth_m)) << k;
    EXPECT_TRUE(core::SameContents<uint8_t>(f.parts, labels.parts)) << k;
    EXPECT_TRUE(core::SameContents<uint32_t>(f.vertex_index, labels.vertex_index)) << k;
    EXPECT_TRUE(core::SameContents<uint32_t>(f.region_index, labels.region_index)) << k;
    EXPECT_TRUE(core::SameContents<float>(f.correspondence, labels.canonical)) << k;
    ASSERT_EQ(f.joints_camera_m.size(), 20u);
    for (int j = 0; j < 20; ++j) {
      EXPECT_EQ(f.joints_camera_m[j], labels.joints_camera_m[j]);
      EXPECT_EQ(f.joint_visible[j], labels.joint_visible[j]);
      EXPECT_LT((f.camera.intrinsics.Project(f.joints_camera_m[j]) - f.joints_px[j]).norm(), 1e-9);
      // Camera frame joints are the world joints seen through the stored extrinsics.
      EXPECT_LT((f.camera.CameraFromWorld(draw.joints_world[j]) - f.joints_camera_m[j]).norm(),
                1e-9);
    }
    EXPECT_EQ(f.shape_id, draw.shape_id);
    EXPECT_EQ(f.theta.size(), static_cast<size_t>(bodymodels::kNumPoseParameters));
    EXPECT_EQ(f.mocap_source, "bvh_01_01");
    EXPECT_EQ(f.mocap_frame, scene.pose(draw.pose_index).frame);
    EXPECT_DOUBLE_EQ(f.torso_yaw_deg, draw.torso_yaw_deg);
    // Depth PNG in millimetres agrees with the EXR.
    const core::Image<uint16_t> mm =
        core::ReadPng16(data.dataset().Path(HumanFramePath(k, "depth.png")));
    for (int y = 0; y < 48; ++y) {
      for (int x = 0; x < 64; ++x)
        EXPECT_NEAR(mm(x, y), std::min(std::round(f.depth_m(x, y) * 1000.0), 65535.0), 0.5);
    }
  }
  // Lazy loading: only what is asked for.
  const HumanFrame f = data.Read(0, {.depth = false, .parts = false, .mask = true});
  EXPECT_TRUE(f.depth_m.empty());
  EXPECT_TRUE(f.parts.empty());
  EXPECT_FALSE(f.mask.empty());
  EXPECT_TRUE(f.vertex_index.empty());
  EXPECT_THAT(
      [&] {
        try {
          data.Read(3);
        } catch (const core::Error& e) {
          return std::string(e.what());
        }
        return std::string();
      }(),
      HasSubstr("frame 3 outside [0, 3)"));
}

TEST(HumanDepth, LabelsAndVisibleJointsLieOnTheForegroundMask) {
  core::ScopedTempDir dir;
  GenerateDataset(TinyGenerator(), dir / "d", Options(4));
  const HumanDataset data = HumanDataset::Open(dir / "d");
  int visible = 0;
  int body_pixels = 0;
  for (int64_t k = 0; k < 4; ++k) {
    HumanFrameBuffers all;
    all.correspondences = true;
    const HumanFrame f = data.Read(k, all);
    for (int y = 0; y < f.mask.height(); ++y) {
      for (int x = 0; x < f.mask.width(); ++x) {
        const bool on = f.mask(x, y) == 1;
        body_pixels += on;
        ASSERT_EQ(f.parts(x, y) != kBackgroundPart, on) << x << "," << y;
        if (on) {
          EXPECT_LT(f.parts(x, y), 31);
          EXPECT_GT(f.depth_m(x, y), 0.0f);
          EXPECT_LT(f.region_index(x, y), 64u);
          EXPECT_NE(f.vertex_index(x, y), kNoCorrespondence);
          EXPECT_GT(f.correspondence(x, y, 1), 0.0f);  // Canonical y: above the rest pose's feet.
        } else {
          EXPECT_EQ(f.vertex_index(x, y), kNoCorrespondence);
          EXPECT_EQ(f.correspondence(x, y, 0), 0.0f);
        }
      }
    }
    for (int j = 0; j < 20; ++j) {
      if (!f.joint_visible[j]) continue;
      ++visible;
      const int u = static_cast<int>(std::lround(f.joints_px[j].x()));
      const int v = static_cast<int>(std::lround(f.joints_px[j].y()));
      ASSERT_TRUE(f.camera.intrinsics.InImage(f.joints_px[j]));
      EXPECT_EQ(f.mask(u, v), 1) << "frame " << k << " joint " << j;
    }
    // Sampled pixels are deterministic and on the mask.
    const auto pixels = data.SamplePixels(k, 50);
    EXPECT_EQ(pixels, data.SamplePixels(k, 50));
    for (const auto& p : pixels) EXPECT_EQ(f.mask(p.x, p.y), 1);
  }
  EXPECT_GT(body_pixels, 200);
  EXPECT_GT(visible, 20);
}

TEST(HumanDepth, NoisySensorsKeepTheIdealRenderAsGroundTruth) {
  core::ScopedTempDir dir;
  const std::string yaml =
      core::StrCat(kTinyConfig, "sensor: {model: kinect_v1, parameters: {max_depth_m: 2.6}}\n");
  const LoadedGenerator loaded = LoadGeneratorFromText(yaml, "kinect.yaml", 2);
  GenerateDataset(*loaded.generator, dir / "d", Options(2));
  const HumanDataset data = HumanDataset::Open(dir / "d");
  const HumanFrame f = data.Read(1);
  int differ = 0;
  for (size_t i = 0; i < f.depth_m.size(); ++i)
    differ += f.depth_m.data()[i] != f.gt_depth_m.data()[i];
  EXPECT_GT(differ, 100);
  const std::string config = core::ReadFileToString(dir / "d/config.yaml");
  EXPECT_THAT(config, HasSubstr("\"max_depth_m\":2.6"));
  EXPECT_THAT(config, HasSubstr("\"axial_noise\":true"));  // Defaults are recorded too.
}

TEST(HumanDepth, BadConfigsAreRefusedNamingTheKey) {
  const std::string base = "kind: human_depth\nbody: {model: capsule}\n";
  EXPECT_THAT(BadInputMessage(base + "camera: {widht: 64}\n"), HasSubstr("camera.widht"));
  EXPECT_THAT(BadInputMessage(base + "camera: {width: 4}\n"), HasSubstr("camera.width"));
  EXPECT_THAT(BadInputMessage(base + "camera: {distance_min_m: 5, distance_max_m: 2}\n"),
              HasSubstr("camera.distance_max_m"));
  EXPECT_THAT(BadInputMessage("kind: human_depth\nbody: {model: capsule, shapes: [2, 15]}\n"),
              HasSubstr("body.shapes"));
  EXPECT_THAT(BadInputMessage(base + "pose: {clips: [bvh_99]}\n"), HasSubstr("pose.clips"));
  EXPECT_THAT(BadInputMessage(base + "sensor: {model: lidar}\n"), HasSubstr("sensor.model"));
  EXPECT_THAT(BadInputMessage(base + "sensor: {model: tof, parameters: {noise: 1}}\n"),
              HasSubstr("noise"));
  EXPECT_THAT(BadInputMessage(base + "output: {exr_compression: lz4}\n"),
              HasSubstr("output.exr_compression"));
}

}  // namespace
}  // namespace posebench::scenes
