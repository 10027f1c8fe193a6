// Reading the human datasets (kinds human_depth and human_stereo, scenes/human_depth.h and
// scenes/human_stereo.h): random access to a frame's depth, part labels, masks, correspondences,
// joints and labels, loading only the files asked for, and the deterministic foreground pixels
// that forest training draws (Shotton et al. 2011 use 2,000 per image). This is what forest
// training, the methods and the metrics read; docs/datasets.md lists every file.
//
//   const auto data = scenes::HumanDataset::Open("/data/human_depth");
//   const scenes::HumanFrame f = data.Read(7, {.depth = true, .parts = true, .mask = true});
//   for (const auto& p : data.SamplePixels(7, 2000)) Use(f.depth_m(p.x, p.y), f.parts(p.x, p.y));
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/image.h"
#include "scenes/dataset.h"
#include "scenes/pixel_sampling.h"

namespace posebench::scenes {

inline constexpr uint8_t kBackgroundPart = 255;             // parts image value off the body
inline constexpr uint32_t kNoCorrespondence = 0xFFFFFFFFu;  // vertex/region index off the body

// What Read loads (lazy loading: only these files are read).
struct HumanFrameBuffers {
  bool depth = true;  // depth_m and gt_depth_m
  bool parts = true;
  bool mask = true;              // mask and gt_mask
  bool correspondences = false;  // canonical xyz + vertex index + discretisation index
  bool stereo = false;           // human_stereo only: left/right RGB, disparities, GT depth
};

struct HumanFrame {
  int64_t frame = 0;
  core::Camera camera;         // Intrinsics + pose (world<->camera) of the (left) camera.
  core::Image<float> depth_m;  // What the sensor reports (human_stereo: SGBM depth), 0 = invalid.
  core::Image<float> gt_depth_m;  // Noiseless render, 0 = nothing hit.
  core::Image<uint8_t> parts;  // 0..30 (bodymodels' 31 Shotton parts), kBackgroundPart elsewhere.
  core::Image<uint8_t> mask;   // 1 = body foreground (human_stereo: from the stereo depth), else 0.
  core::Image<uint8_t> gt_mask;       // 1 = GT silhouette.
  core::Image<float> correspondence;  // 3 channels: canonical (Vitruvian) xyz in m, 0 off the body.
  core::Image<uint32_t> vertex_index;  // Nearest base-mesh vertex, kNoCorrespondence off the body.
  core::Image<uint32_t> region_index;  // Discretisation (3000-point kernel) index, or
                                       // kNoCorrespondence off the body.
  std::vector<Eigen::Vector3d> joints_camera_m;  // 20, canonical order (bodymodels/skeleton.h).
  std::vector<Eigen::Vector2d> joints_px;        // 20, projected.
  std::vector<uint8_t> joint_visible;            // 20, 1 = in the image and not self-occluded.
  int shape_id = 0;
  std::vector<double> theta;  // The pose vector of bodymodels/lbs.h.
  std::string mocap_source;
  int64_t mocap_frame = 0;
  double torso_yaw_deg = 0.0;  // Orientation label (stereo paper): 0 = facing the camera.
  // human_stereo only (when buffers.stereo): rectified pair (3-channel uint8), SGBM disparity and
  // GT disparity in pixels (0 = invalid / no surface).
  core::Image<uint8_t> left_rgb, right_rgb;
  core::Image<float> disparity_px, gt_disparity_px;
  double baseline_m = 0.0;  // human_stereo only: the rig's baseline.
};

class HumanDataset {
 public:
  // Kind human_depth or human_stereo; bad-input Error naming the folder or file otherwise.
  static HumanDataset Open(const std::filesystem::path& dir);

  const Dataset& dataset() const { return dataset_; }  // scenes/dataset.h (manifest, files)
  int64_t frames() const { return dataset_.frames(); }
  int width() const { return width_; }
  int height() const { return height_; }
  bool stereo() const { return dataset_.kind() == "human_stereo"; }
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  const std::vector<std::string>& part_names() const { return part_names_; }

  // Thread-safe. Throws a bad-input Error naming the file when one is missing or malformed, or
  // the frame is out of range.
  HumanFrame Read(int64_t frame, const HumanFrameBuffers& buffers = {}) const;

  // Deterministic foreground sampling (scenes/pixel_sampling.h SampleForegroundPixels on the
  // frame's mask with the dataset's seed): the pixels forest training uses.
  std::vector<PixelCoord> SamplePixels(int64_t frame, int count) const;

 private:
  explicit HumanDataset(Dataset dataset) : dataset_(std::move(dataset)) {}

  Dataset dataset_;
  int width_ = 0;
  int height_ = 0;
  std::vector<std::string> joint_names_;
  std::vector<std::string> part_names_;
};

// Relative paths of the files of one frame, shared by the writers and the reader.
std::string HumanFramePath(int64_t frame, std::string_view file);
// The dataset-level file written by both kinds: image size, joint and part names, rig.
inline constexpr std::string_view kHumanDatasetJson = "dataset.json";

}  // namespace posebench::scenes
