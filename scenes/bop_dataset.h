// Reading datasets in the BOP layout (the BOP toolkit's format): ours (object_rgbd) and those
// written by others (bop_toolkit, BlenderProc). What pose metrics (metrics/object_metrics.h) and
// the Hough-forest method need: intrinsics, depth in metres, RGB, ground-truth poses with typed
// units, masks, models_info (diameter, symmetries) and the model meshes. Scene JSON files are read
// when a scene is opened; images only when asked for.
//
//   BopDataset bop = BopDataset::Open("/data/lm");
//   for (int scene_id : bop.SceneIds("test")) {
//     BopScene scene = bop.OpenScene("test", scene_id);
//     for (int im_id : scene.ImageIds()) {
//       core::Image<float> depth_m = scene.ReadDepth_m(im_id);
//       for (const BopGtPose& gt : scene.Gt(im_id)) use(gt.R_m2c, gt.t_m2c_m());
//     }
//   }
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/camera.h"
#include "core/image.h"
#include "core/mesh.h"

namespace posebench::scenes {

// BOP's symmetries_continuous entry.
struct BopContinuousSymmetry {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d offset_mm = Eigen::Vector3d::Zero();
};

// models_info.json entry; the file stores millimetres.
struct BopModelInfo {
  int obj_id = 0;
  double diameter_mm = 0.0;
  Eigen::Vector3d min_mm = Eigen::Vector3d::Zero();   // min_x, min_y, min_z.
  Eigen::Vector3d size_mm = Eigen::Vector3d::Zero();  // size_x, size_y, size_z.
  // Model-frame transforms with translations in millimetres (identity not listed).
  std::vector<Eigen::Isometry3d> symmetries_discrete_mm;
  std::vector<BopContinuousSymmetry> symmetries_continuous;

  double diameter_m() const { return diameter_mm * 1e-3; }
  bool symmetric() const {
    return !symmetries_discrete_mm.empty() || !symmetries_continuous.empty();
  }
  // The discrete symmetries with translations in metres.
  std::vector<Eigen::Isometry3d> SymmetriesDiscrete_m() const;
};

// camera.json (dataset-wide intrinsics; optional in BOP, absent fields stay 0).
struct BopCameraInfo {
  core::PinholeIntrinsics intrinsics;
  double depth_scale = 1.0;  // Depth PNG value * depth_scale = millimetres.
};

// One image's scene_camera.json entry.
struct BopImageCamera {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  double depth_scale = 1.0;
  // World-to-camera pose when the file has cam_R_w2c / cam_t_w2c.
  std::optional<Eigen::Matrix3d> R_w2c;
  std::optional<Eigen::Vector3d> t_w2c_mm;
};

// One scene_gt.json instance: p_camera_mm = R_m2c * p_model_mm + t_m2c_mm.
struct BopGtPose {
  int obj_id = 0;
  Eigen::Matrix3d R_m2c = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_m2c_mm = Eigen::Vector3d::Zero();

  Eigen::Vector3d t_m2c_m() const { return t_m2c_mm * 1e-3; }
  // Camera-from-model with the translation in metres (for models loaded in metres).
  Eigen::Isometry3d T_camera_from_model_m() const;
};

// One scene_gt_info.json instance; boxes are (x, y, w, h) in pixels as bop_toolkit writes them.
struct BopGtInfo {
  std::array<int, 4> bbox_obj = {-1, -1, -1, -1};
  std::array<int, 4> bbox_visib = {-1, -1, -1, -1};
  int64_t px_count_all = 0;
  int64_t px_count_valid = 0;
  int64_t px_count_visib = 0;
  double visib_fract = 0.0;
};

class BopScene {
 public:
  int scene_id() const { return scene_id_; }
  const std::filesystem::path& dir() const { return dir_; }

  // Image ids of scene_camera.json, increasing.
  std::vector<int> ImageIds() const;
  // Throw a bad-input Error naming the file for an image id the scene does not have.
  const BopImageCamera& Camera(int im_id) const;
  // scene_gt.json's instances of the image (gt_id = index); empty when the scene has no GT.
  const std::vector<BopGtPose>& Gt(int im_id) const;
  // scene_gt_info.json's instances; empty when the file is absent.
  const std::vector<BopGtInfo>& GtInfo(int im_id) const;
  bool has_gt_info() const { return !gt_info_.empty(); }

  // rgb/<im_id>.png as 8-bit RGB (or gray/<im_id>.png for grey-only datasets). JPEG images are
  // not read (posebench decodes PNG only); that throws naming the file.
  core::Image<uint8_t> ReadRgb(int im_id) const;
  // depth/<im_id>.png (uint16) * depth_scale / 1000: metres, 0 = invalid.
  core::Image<float> ReadDepth_m(int im_id) const;
  // mask/<im_id>_<gt_id>.png and mask_visib/<im_id>_<gt_id>.png, 8-bit (nonzero = inside).
  core::Image<uint8_t> ReadMask(int im_id, int gt_id) const;
  core::Image<uint8_t> ReadMaskVisib(int im_id, int gt_id) const;

 private:
  friend class BopDataset;
  std::filesystem::path ImagePath(std::string_view folder, int im_id) const;
  std::filesystem::path MaskPath(std::string_view folder, int im_id, int gt_id) const;

  int scene_id_ = 0;
  std::filesystem::path dir_;
  std::map<int, BopImageCamera> cameras_;
  std::map<int, std::vector<BopGtPose>> gt_;
  std::map<int, std::vector<BopGtInfo>> gt_info_;
};

class BopDataset {
 public:
  // Reads DIR/camera.json (if present) and DIR/models/models_info.json (if present; a dataset
  // without models can still be browsed). Throws a bad-input Error naming the file for a file that
  // exists but is malformed, and naming DIR when it is not a folder.
  static BopDataset Open(const std::filesystem::path& dir);

  const std::filesystem::path& dir() const { return dir_; }
  const BopCameraInfo& camera() const { return camera_; }
  const std::map<int, BopModelInfo>& models() const { return models_; }
  // Throws naming models_info.json for an unknown id.
  const BopModelInfo& Model(int obj_id) const;
  // models/obj_<obj_id>.ply loaded with positions in metres (the file's millimetres * 1e-3).
  core::TriangleMesh LoadModelMesh_m(int obj_id) const;

  // Folders holding scene folders (e.g. "test", "train_pbr"), sorted.
  std::vector<std::string> Splits() const;
  // Scene ids of `split` (six-digit folder names), increasing.
  std::vector<int> SceneIds(const std::string& split) const;
  // Reads the scene's scene_camera.json (required), scene_gt.json and scene_gt_info.json (when
  // present); errors name the file and key.
  BopScene OpenScene(const std::string& split, int scene_id) const;

 private:
  std::filesystem::path dir_;
  BopCameraInfo camera_;
  std::map<int, BopModelInfo> models_;
};

}  // namespace posebench::scenes
