#include "scenes/bop_writer.h"

#include <cstring>

#include <gtest/gtest.h>

#include "core/file.h"
#include "core/temp_dir.h"

namespace posebench::scenes {
namespace {

namespace fs = std::filesystem;

Eigen::Matrix3d Rotation(double angle_rad, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix();
}

TEST(BopWriter, NamesFollowTheBopLayout) {
  EXPECT_EQ(BopSceneDir("train", 3), "train/000003");
  EXPECT_EQ(BopSceneDir("test", 1234567), "test/1234567");
  EXPECT_EQ(BopImageFileName(12), "000012.png");
  EXPECT_EQ(BopMaskFileName(1, 12), "000001_000012.png");
  EXPECT_EQ(BopModelPath(7), "models/obj_000007.ply");
}

// bop_toolkit's layout: one line per image id, each list item on a line of its own.
TEST(BopWriter, PerImageFilesPutOneInstancePerLine) {
  std::map<int, std::vector<BopGtPose>> gt;
  gt[0] = {{.obj_id = 2, .t_m2c_mm = {1.5, -2, 800}}, {.obj_id = 5}};
  gt[7] = {};
  EXPECT_EQ(BopSceneGtJson(gt),
            "{\n"
            "  \"0\": [\n"
            "    {\"cam_R_m2c\":[1.0,0.0,0.0,0.0,1.0,0.0,0.0,0.0,1.0],"
            "\"cam_t_m2c\":[1.5,-2.0,800.0],\"obj_id\":2},\n"
            "    {\"cam_R_m2c\":[1.0,0.0,0.0,0.0,1.0,0.0,0.0,0.0,1.0],"
            "\"cam_t_m2c\":[0.0,0.0,0.0],\"obj_id\":5}\n"
            "  ],\n"
            "  \"7\": [\n"
            "  ]\n"
            "}\n");
  const std::pair<int, std::string> names[] = {{1, "duck"}, {2, "can"}};
  EXPECT_EQ(BopModelsNamesJson(names), "{\n  \"1\": \"duck\",\n  \"2\": \"can\"\n}\n");
}

TEST(BopWriter, CameraJsonIsIndentedWithSortedKeys) {
  const BopCameraInfo camera{{500.0, 501.5, 319.5, 239.5, 640, 480}, 0.1};
  EXPECT_EQ(BopCameraJson(camera),
            "{\n  \"cx\": 319.5,\n  \"cy\": 239.5,\n  \"depth_scale\": 0.1,\n  \"fx\": 500.0,\n"
            "  \"fy\": 501.5,\n  \"height\": 480,\n  \"width\": 640\n}\n");
}

// Every value written comes back bit for bit through BopDataset.
TEST(BopWriter, FilesReadBackThroughBopDataset) {
  core::ScopedTempDir tmp("bop_writer");
  const fs::path dir = tmp / "bop";
  fs::create_directories(dir / "models");
  const BopCameraInfo camera{{572.41, 573.57, 325.26, 242.04, 640, 480}, 0.1};
  core::WriteFileAtomically(dir / "camera.json", BopCameraJson(camera));

  std::vector<BopModelInfo> models(2);
  models[0].obj_id = 1;
  models[0].diameter_mm = 102.1;
  models[0].min_mm = {-37.9, -38.7, -45.9};
  models[0].size_mm = {75.9, 77.6, 91.8};
  models[1].obj_id = 3;
  models[1].diameter_mm = 164.6;
  models[1].min_mm = {-50, -40, -30};
  models[1].size_mm = {100, 80, 60};
  Eigen::Isometry3d flip = Eigen::Isometry3d::Identity();
  flip.linear() = Eigen::Vector3d(-1, -1, 1).asDiagonal();
  flip.translation() = Eigen::Vector3d(0, 0, 12.5);
  models[1].symmetries_discrete_mm = {flip};
  models[1].symmetries_continuous = {{Eigen::Vector3d::UnitZ(), Eigen::Vector3d(0, 0, 5)}};
  core::WriteFileAtomically(dir / "models" / "models_info.json", BopModelsInfoJson(models));

  std::map<int, BopImageCamera> cameras;
  cameras[0] = {.K = camera.intrinsics.K(),
                .depth_scale = 0.1,
                .R_w2c = Rotation(0.3, {1, 2, 3}),
                .t_w2c_mm = Eigen::Vector3d(10.25, -20, 1234.5)};
  cameras[2] = {.K = camera.intrinsics.K(),
                .depth_scale = 1.0,
                .R_w2c = std::nullopt,
                .t_w2c_mm = std::nullopt};
  std::map<int, std::vector<BopGtPose>> gt;
  gt[0] = {{.obj_id = 1, .R_m2c = Rotation(1.1, {0, 1, 1}), .t_m2c_mm = {10, -20, 800}},
           {.obj_id = 3, .R_m2c = Rotation(-2.5, {1, 0, 0}), .t_m2c_mm = {0.1, 0.2, 1000.3}}};
  gt[2] = {};
  std::map<int, std::vector<BopGtInfo>> gt_info;
  gt_info[0] = {{.bbox_obj = {1, 2, 3, 4},
                 .bbox_visib = {1, 2, 3, 3},
                 .px_count_all = 12,
                 .px_count_valid = 11,
                 .px_count_visib = 9,
                 .visib_fract = 0.75},
                {}};
  gt_info[2] = {};
  const fs::path scene_dir = dir / BopSceneDir("test", 2);
  fs::create_directories(scene_dir);
  core::WriteFileAtomically(scene_dir / "scene_camera.json", BopSceneCameraJson(cameras));
  core::WriteFileAtomically(scene_dir / "scene_gt.json", BopSceneGtJson(gt));
  core::WriteFileAtomically(scene_dir / "scene_gt_info.json", BopSceneGtInfoJson(gt_info));

  const BopDataset bop = BopDataset::Open(dir);
  EXPECT_EQ(bop.camera().intrinsics, camera.intrinsics);
  EXPECT_EQ(bop.camera().depth_scale, 0.1);
  ASSERT_EQ(bop.models().size(), 2u);
  for (const BopModelInfo& written : models) {
    const BopModelInfo& read = bop.Model(written.obj_id);
    EXPECT_EQ(read.diameter_mm, written.diameter_mm);
    EXPECT_EQ(read.min_mm, written.min_mm);
    EXPECT_EQ(read.size_mm, written.size_mm);
    ASSERT_EQ(read.symmetries_discrete_mm.size(), written.symmetries_discrete_mm.size());
    for (size_t i = 0; i < read.symmetries_discrete_mm.size(); ++i)
      EXPECT_EQ(read.symmetries_discrete_mm[i].matrix(),
                written.symmetries_discrete_mm[i].matrix());
    ASSERT_EQ(read.symmetries_continuous.size(), written.symmetries_continuous.size());
    for (size_t i = 0; i < read.symmetries_continuous.size(); ++i) {
      EXPECT_EQ(read.symmetries_continuous[i].axis, written.symmetries_continuous[i].axis);
      EXPECT_EQ(read.symmetries_continuous[i].offset_mm,
                written.symmetries_continuous[i].offset_mm);
    }
  }

  EXPECT_EQ(bop.SceneIds("test"), std::vector<int>{2});
  const BopScene scene = bop.OpenScene("test", 2);
  EXPECT_EQ(scene.ImageIds(), (std::vector<int>{0, 2}));
  for (const auto& [im_id, written] : cameras) {
    const BopImageCamera& read = scene.Camera(im_id);
    EXPECT_EQ(read.K, written.K);
    EXPECT_EQ(read.depth_scale, written.depth_scale);
    EXPECT_EQ(read.R_w2c, written.R_w2c);
    EXPECT_EQ(read.t_w2c_mm, written.t_w2c_mm);
  }
  for (const auto& [im_id, written] : gt) {
    const std::vector<BopGtPose>& read = scene.Gt(im_id);
    ASSERT_EQ(read.size(), written.size());
    for (size_t i = 0; i < read.size(); ++i) {
      EXPECT_EQ(read[i].obj_id, written[i].obj_id);
      EXPECT_EQ(read[i].R_m2c, written[i].R_m2c);
      EXPECT_EQ(read[i].t_m2c_mm, written[i].t_m2c_mm);
    }
  }
  ASSERT_TRUE(scene.has_gt_info());
  for (const auto& [im_id, written] : gt_info) {
    const std::vector<BopGtInfo>& read = scene.GtInfo(im_id);
    ASSERT_EQ(read.size(), written.size());
    for (size_t i = 0; i < read.size(); ++i) {
      EXPECT_EQ(read[i].bbox_obj, written[i].bbox_obj);
      EXPECT_EQ(read[i].bbox_visib, written[i].bbox_visib);
      EXPECT_EQ(read[i].px_count_all, written[i].px_count_all);
      EXPECT_EQ(read[i].px_count_valid, written[i].px_count_valid);
      EXPECT_EQ(read[i].px_count_visib, written[i].px_count_visib);
      EXPECT_EQ(read[i].visib_fract, written[i].visib_fract);
    }
  }
}

// Two triangles in metres: vertices 0-2 take the first triangle's red material, vertex 3 the
// second's blue; positions in millimetres, UVs not stored.
TEST(BopWriter, ModelPlyIsMillimetresWithVertexColours) {
  core::TriangleMesh mesh;
  mesh.positions = {{0.1f, 0, 0}, {0, 0.2f, 0}, {0, 0, 0.3f}, {1, 1, 1}};
  mesh.normals.assign(4, Eigen::Vector3f::UnitZ());
  mesh.uvs.assign(4, Eigen::Vector2f::Zero());
  mesh.triangles = {{0, 1, 2}, {1, 3, 2}};
  mesh.triangle_materials = {0, 1};
  mesh.materials.resize(2);
  mesh.materials[0].diffuse_rgb = {1.0f, 0.5f, 0.0f};
  mesh.materials[1].diffuse_rgb = {0.0f, 0.0f, 1.0f};
  const std::string ply = BopModelPly(mesh, "a test model");
  const std::string header =
      "ply\nformat binary_little_endian 1.0\ncomment a test model\nelement vertex 4\n"
      "property float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
  ASSERT_EQ(ply.substr(0, header.size()), header);
  const size_t vertex_bytes = 6 * 4 + 3;
  ASSERT_EQ(ply.size(), header.size() + 4 * vertex_bytes + 2 * 13);
  auto position = [&](int v, int k) {
    float value;
    std::memcpy(&value, ply.data() + header.size() + v * vertex_bytes + 4 * k, 4);
    return value;
  };
  EXPECT_EQ(position(0, 0), static_cast<float>(0.1f * 1000.0));
  EXPECT_EQ(position(2, 2), static_cast<float>(0.3f * 1000.0));
  EXPECT_EQ(position(3, 1), 1000.0f);
  auto rgb = [&](int v) {
    const size_t at = header.size() + v * vertex_bytes + 24;
    return std::array<int, 3>{static_cast<uint8_t>(ply[at]), static_cast<uint8_t>(ply[at + 1]),
                              static_cast<uint8_t>(ply[at + 2])};
  };
  EXPECT_EQ(rgb(0), (std::array<int, 3>{255, 128, 0}));
  EXPECT_EQ(rgb(2), (std::array<int, 3>{255, 128, 0}));
  EXPECT_EQ(rgb(3), (std::array<int, 3>{0, 0, 255}));
}

}  // namespace
}  // namespace posebench::scenes
