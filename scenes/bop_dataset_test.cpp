#include "scenes/bop_dataset.h"

#include <functional>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/file.h"
#include "core/png.h"
#include "core/temp_dir.h"

namespace posebench::scenes {
namespace {

namespace fs = std::filesystem;

// A small BOP dataset as another tool writes it: an "lm"-like layout with a "test" split, ASCII
// PLY, no cam_R_w2c, compact JSON, one scene with two images.
void WriteForeignDataset(const fs::path& dir) {
  core::WriteFileAtomically(dir / "camera.json",
                            R"({"cx": 325.26, "cy": 242.04, "depth_scale": 0.1, "fx": 572.41,)"
                            R"( "fy": 573.57, "height": 480, "width": 640})");
  fs::create_directories(dir / "models");
  core::WriteFileAtomically(
      dir / "models" / "models_info.json",
      R"({"1": {"diameter": 102.1, "min_x": -37.9, "min_y": -38.7, "min_z": -45.9,)"
      R"( "size_x": 75.9, "size_y": 77.6, "size_z": 91.8},)"
      R"( "10": {"diameter": 164.6, "min_x": -50, "min_y": -40, "min_z": -30, "size_x": 100,)"
      R"( "size_y": 80, "size_z": 60, "symmetries_discrete": [[-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1,)"
      R"( 12.5, 0, 0, 0, 1]], "symmetries_continuous": [{"axis": [0, 0, 1], "offset": [0, 0, 5]}]}})");
  // A tetrahedron in millimetres.
  core::WriteFileAtomically(dir / "models" / "obj_000001.ply",
                            "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
                            "property float y\nproperty float z\nelement face 4\n"
                            "property list uchar int vertex_indices\nend_header\n"
                            "0 0 0\n100 0 0\n0 100 0\n0 0 100\n3 0 2 1\n3 0 1 3\n3 0 3 2\n"
                            "3 1 2 3\n");
  const fs::path scene = dir / "test" / "000002";
  fs::create_directories(scene);
  core::WriteFileAtomically(
      scene / "scene_camera.json",
      R"({"0": {"cam_K": [572.41, 0.0, 325.26, 0.0, 573.57, 242.04, 0.0, 0.0, 1.0],)"
      R"( "depth_scale": 0.1}, "3": {"cam_K": [572.41, 0.0, 325.26, 0.0, 573.57, 242.04, 0.0,)"
      R"( 0.0, 1.0], "depth_scale": 1.0, "elev": 30, "mode": 0}})");
  core::WriteFileAtomically(
      scene / "scene_gt.json",
      R"({"0": [{"cam_R_m2c": [1, 0, 0, 0, -1, 0, 0, 0, -1], "cam_t_m2c": [10, -20, 800],)"
      R"( "obj_id": 1}, {"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 1000],)"
      R"( "obj_id": 10}], "3": []})");
  core::WriteFileAtomically(
      scene / "scene_gt_info.json",
      R"({"0": [{"bbox_obj": [1, 2, 3, 4], "bbox_visib": [1, 2, 3, 3], "px_count_all": 12,)"
      R"( "px_count_valid": 11, "px_count_visib": 9, "visib_fract": 0.75}, {"bbox_obj": [-1, -1,)"
      R"( -1, -1], "bbox_visib": [-1, -1, -1, -1], "px_count_all": 0, "px_count_valid": 0,)"
      R"( "px_count_visib": 0, "visib_fract": 0.0}], "3": []})");
  fs::create_directories(scene / "depth");
  core::Image<uint16_t> depth(4, 3, 1, 0);
  depth(1, 1) = 8000;  // 800 mm at depth_scale 0.1.
  core::WritePng(scene / "depth" / "000000.png", depth);
  depth(1, 1) = 650;  // 650 mm at depth_scale 1.
  core::WritePng(scene / "depth" / "000003.png", depth);
  fs::create_directories(scene / "gray");
  core::WritePng(scene / "gray" / "000000.png", core::Image<uint8_t>(4, 3, 1, 7));
  fs::create_directories(scene / "rgb");
  core::WriteFileAtomically(scene / "rgb" / "000003.jpg", "not decoded");
  fs::create_directories(scene / "mask_visib");
  core::Image<uint8_t> mask(4, 3, 1, 0);
  mask(2, 1) = 255;
  core::WritePng(scene / "mask_visib" / "000000_000001.png", mask);
}

TEST(BopDataset, ReadsADatasetWrittenByAnotherTool) {
  core::ScopedTempDir tmp("bop_foreign");
  WriteForeignDataset(tmp.path());
  const BopDataset bop = BopDataset::Open(tmp.path());
  EXPECT_DOUBLE_EQ(bop.camera().intrinsics.fx, 572.41);
  EXPECT_EQ(bop.camera().intrinsics.width, 640);
  EXPECT_DOUBLE_EQ(bop.camera().depth_scale, 0.1);
  ASSERT_EQ(bop.models().size(), 2u);
  EXPECT_DOUBLE_EQ(bop.Model(1).diameter_m(), 0.1021);
  EXPECT_FALSE(bop.Model(1).symmetric());
  const BopModelInfo& sym = bop.Model(10);
  EXPECT_TRUE(sym.symmetric());
  EXPECT_EQ(sym.min_mm, Eigen::Vector3d(-50, -40, -30));
  ASSERT_EQ(sym.symmetries_discrete_mm.size(), 1u);
  EXPECT_DOUBLE_EQ(sym.symmetries_discrete_mm[0].translation().z(), 12.5);
  EXPECT_DOUBLE_EQ(sym.SymmetriesDiscrete_m()[0].translation().z(), 0.0125);
  EXPECT_DOUBLE_EQ(sym.symmetries_discrete_mm[0].linear()(0, 0), -1.0);
  ASSERT_EQ(sym.symmetries_continuous.size(), 1u);
  EXPECT_EQ(sym.symmetries_continuous[0].offset_mm, Eigen::Vector3d(0, 0, 5));

  const core::TriangleMesh tetra = bop.LoadModelMesh_m(1);
  EXPECT_EQ(tetra.num_triangles(), 4u);
  EXPECT_NEAR(tetra.Bounds().sizes().maxCoeff(), 0.1, 1e-6);  // 100 mm.

  EXPECT_EQ(bop.Splits(), std::vector<std::string>{"test"});
  EXPECT_EQ(bop.SceneIds("test"), std::vector<int>{2});
  const BopScene scene = bop.OpenScene("test", 2);
  EXPECT_EQ(scene.ImageIds(), (std::vector<int>{0, 3}));
  EXPECT_FALSE(scene.Camera(0).R_w2c.has_value());
  EXPECT_DOUBLE_EQ(scene.Camera(0).K(1, 2), 242.04);
  ASSERT_EQ(scene.Gt(0).size(), 2u);
  EXPECT_TRUE(scene.Gt(3).empty());
  const BopGtPose& gt = scene.Gt(0)[0];
  EXPECT_EQ(gt.obj_id, 1);
  EXPECT_EQ(gt.t_m2c_mm, Eigen::Vector3d(10, -20, 800));
  EXPECT_TRUE(gt.t_m2c_m().isApprox(Eigen::Vector3d(0.01, -0.02, 0.8)));
  EXPECT_DOUBLE_EQ(gt.R_m2c(1, 1), -1.0);
  // The model's (0, 0, 100 mm) vertex lands at t + R (0, 0, 0.1 m).
  EXPECT_TRUE((gt.T_camera_from_model_m() * Eigen::Vector3d(0, 0, 0.1))
                  .isApprox(Eigen::Vector3d(0.01, -0.02, 0.7)));
  ASSERT_EQ(scene.GtInfo(0).size(), 2u);
  EXPECT_EQ(scene.GtInfo(0)[0].px_count_valid, 11);
  EXPECT_DOUBLE_EQ(scene.GtInfo(0)[0].visib_fract, 0.75);
  EXPECT_EQ(scene.GtInfo(0)[1].bbox_obj[0], -1);

  // Depth PNG * depth_scale (mm) of each image, in metres.
  EXPECT_FLOAT_EQ(scene.ReadDepth_m(0)(1, 1), 0.8f);
  EXPECT_FLOAT_EQ(scene.ReadDepth_m(3)(1, 1), 0.65f);
  EXPECT_EQ(scene.ReadDepth_m(0)(0, 0), 0.0f);
  EXPECT_EQ(scene.ReadRgb(0)(0, 0), 7);  // From gray/.
  EXPECT_EQ(scene.ReadMaskVisib(0, 1)(2, 1), 255);
}

void ExpectBadInput(const std::function<void()>& f, const std::string& where) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one naming " << where;
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput) << e.what();
    EXPECT_THAT(e.what(), testing::HasSubstr(where));
  }
}

TEST(BopDataset, MalformedFilesAreRejectedNamingFileAndKey) {
  core::ScopedTempDir tmp("bop_bad");
  WriteForeignDataset(tmp.path());
  const BopDataset bop = BopDataset::Open(tmp.path());
  const BopScene scene = bop.OpenScene("test", 2);
  ExpectBadInput([&] { scene.ReadRgb(3); }, "000003.jpg");
  ExpectBadInput([&] { scene.Camera(7); }, "scene_camera.json");
  ExpectBadInput([&] { bop.Model(3); }, "models_info.json");
  ExpectBadInput([&] { bop.OpenScene("test", 5); }, "scene_camera.json");
  ExpectBadInput([&] { scene.ReadMask(0, 0); }, "000000_000000.png");

  core::WriteFileAtomically(tmp / "test" / "000002" / "scene_gt.json",
                            R"({"0": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0], "cam_t_m2c": [0,)"
                            R"( 0, 1], "obj_id": 1}]})");
  ExpectBadInput([&] { bop.OpenScene("test", 2); }, "scene_gt.json: 0[0].cam_R_m2c");
  // Ids beyond int (casting them was undefined behaviour, found by bop_json_fuzz) and fractions.
  core::WriteFileAtomically(tmp / "test" / "000002" / "scene_gt.json",
                            R"({"0": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0,)"
                            R"( 0, 1], "obj_id": 1333333333330}]})");
  ExpectBadInput([&] { bop.OpenScene("test", 2); }, "scene_gt.json: 0[0].obj_id");
  core::WriteFileAtomically(tmp / "test" / "000002" / "scene_gt.json",
                            R"({"0": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0,)"
                            R"( 0, 1], "obj_id": 1.5}]})");
  ExpectBadInput([&] { bop.OpenScene("test", 2); }, "scene_gt.json: 0[0].obj_id");
  core::WriteFileAtomically(tmp / "test" / "000002" / "scene_gt.json", R"({"zero": []})");
  ExpectBadInput([&] { bop.OpenScene("test", 2); }, "scene_gt.json: zero");
  core::WriteFileAtomically(tmp / "models" / "models_info.json", R"({"1": {"min_x": 1}})");
  ExpectBadInput([&] { BopDataset::Open(tmp.path()); }, "models_info.json: 1.diameter");
  ExpectBadInput([&] { BopDataset::Open(tmp / "nothing"); }, "is not a folder");
}

}  // namespace
}  // namespace posebench::scenes
