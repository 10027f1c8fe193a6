// What the two human dataset kinds (human_depth, human_stereo) share: the body (MakeHuman or the
// capsule body) in its 15 shapes with per-vertex part labels and MSIG discretisation, a pose
// library from bodymodels' sampler over the BVH clips (and procedural poses), and the per-frame
// scene draw (shape, pose, camera distance, height, 360-degree yaw, small roll and pitch,
// cropping, floor, clutter boxes) as a pure function of (seed, frame). Rendering uses one renderer
// per pool thread whose body vertices are updated in place (BVH refit) each frame.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "bodymodels/body_model.h"
#include "bodymodels/lbs.h"
#include "bodymodels/pose_sampler.h"
#include "bodymodels/skeleton.h"
#include "core/camera.h"
#include "core/exr.h"
#include "core/image.h"
#include "core/json.h"
#include "core/mesh.h"
#include "render/renderer.h"
#include "scenes/generator_config.h"
#include "scenes/generators.h"

namespace posebench::scenes {

// Every parameter of the shared scene; the YAML keys are the dotted member paths
// (docs/datasets.md).
struct HumanSceneOptions {
  // body.*
  std::string body_model = "makehuman";  // "makehuman" or "capsule" (tests).
  std::vector<int> shapes;               // Indices into StandardBodyShapes(); empty = all 15.
  int kernel_points = 3000;              // MSIG discretisation size V' (geodesics.h).
  // pose.*
  std::vector<std::string> clips;  // BVH clip ids (MocapClipIds()); empty = all three.
  double min_mean_joint_distance_m = 0.05;
  double perturbation_deg = 8.0;
  int perturbations_per_pose = 1;
  bool mirror = true;
  // pose.frame_range: [frame_begin, frame_end), fractions of each clip's length; only the frames f
  // with frame_begin <= f / num_frames < frame_end are selected from (bodymodels::InFrameRange), so
  // [0, 0.8] and [0.8, 1] of one clip share no mocap frame. The perturbation limits come from those
  // frames too.
  double frame_begin = 0.0;
  double frame_end = 1.0;
  // pose.procedural_fraction: the fraction of the pose library drawn by
  // bodymodels::SampleProceduralPoses (anatomical limits, self-intersection rejected) instead of
  // taken from the clips. 0: mocap only; 1: procedural only, pose.procedural_poses of them (the
  // clips are not used); in between, P = round(f M / (1 - f)) procedural poses join the M mocap
  // samples, so that P / (P + M) = f up to rounding (pose.procedural_poses is then refused).
  double procedural_fraction = 0.0;
  int procedural_poses = 2000;
  // camera.*
  int width = 320;
  int height = 240;
  double horizontal_fov_deg = 58.5;
  double distance_min_m = 1.5;  // Horizontal distance from the camera to the body's hip.
  double distance_max_m = 4.0;
  double height_min_m = 0.8;  // Camera height above the floor.
  double height_max_m = 1.8;
  double yaw_min_deg = 0.0;  // Direction of the camera around the body (0 = in front).
  double yaw_max_deg = 360.0;
  double roll_max_deg = 5.0;  // Uniform in [-max, max].
  double pitch_max_deg = 5.0;
  // crop.*: with this probability the view is turned away from the body by up to
  // max_offset_fraction of the half field of view, so the body leaves the frame partly.
  double crop_probability = 0.2;
  double crop_max_offset_fraction = 0.9;
  // floor.* and clutter.*
  bool floor = true;
  int clutter_max_boxes = 3;
  double clutter_probability = 0.5;  // Per box.
  double clutter_size_min_m = 0.2;
  double clutter_size_max_m = 0.8;
  double clutter_distance_min_m = 0.6;  // From the body's hip, horizontally.
  double clutter_distance_max_m = 2.0;
  // joints.*: a joint is visible when it projects into the image onto a body pixel whose rendered
  // depth is no nearer than the joint's depth minus this (joints lie inside the body).
  double occlusion_tolerance_m = 0.12;
  // output.*
  bool correspondences = true;
  core::ExrCompression exr_compression = core::ExrCompression::kRle;
  int png_compression_level = 1;
  std::string backend = "embree";  // render.backend
};

// Reads the shared keys through `config` (recording each; absent keys take `defaults`) and
// validates them.
HumanSceneOptions ReadHumanSceneOptions(GeneratorConfig& config,
                                        const HumanSceneOptions& defaults = {});

// One clutter box: centre on the floor, size and yaw.
struct ClutterBox {
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();  // World; y is half the height.
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
};

// Everything drawn for one frame.
struct HumanFrameDraw {
  int shape_id = 0;
  size_t pose_index = 0;
  bodymodels::PoseVector theta;  // As posed in the world (feet on the floor at y = 0).
  double camera_yaw_deg = 0.0;
  double camera_distance_m = 0.0;
  double camera_height_m = 0.0;
  bool cropped = false;
  core::Camera camera;
  std::vector<ClutterBox> boxes;
  std::vector<Eigen::Vector3f> vertices_world;  // Posed body, world frame.
  std::array<Eigen::Vector3d, bodymodels::kNumJoints> joints_world;
  double torso_yaw_deg = 0.0;
};

// Per-pixel labels of the body from one render.
struct HumanLabels {
  core::Image<float> gt_depth_m;
  core::Image<uint8_t> parts;          // kBackgroundPart off the body.
  core::Image<uint8_t> mask;           // 255 on the body (PNG), 0 elsewhere.
  core::Image<float> canonical;        // 3 channels, Vitruvian xyz (m), 0 off the body.
  core::Image<uint32_t> vertex_index;  // kNoCorrespondence off the body.
  core::Image<uint32_t> region_index;  // kNoCorrespondence off the body.
  std::vector<Eigen::Vector3d> joints_camera_m;
  std::vector<Eigen::Vector2d> joints_px;
  std::vector<uint8_t> joint_visible;
};

class HumanScene {
 public:
  HumanScene(const HumanSceneOptions& options, uint64_t seed);

  const HumanSceneOptions& options() const { return options_; }
  uint64_t seed() const { return seed_; }
  const bodymodels::BodyModel& base() const { return base_; }
  size_t num_poses() const { return poses_.size(); }
  size_t num_body_vertices() const { return base_.rest_mesh.num_vertices(); }
  core::PinholeIntrinsics intrinsics() const;

  // The frame's draw from Rng::ForItem(seed, kSceneFrame, frame); pure.
  HumanFrameDraw Draw(int64_t frame) const;
  const bodymodels::PoseSample& pose(size_t index) const { return poses_[index]; }

  // The meshes of the scene in render order: body (mesh 0, base topology, with the canonical
  // attribute), then the floor (if any), then clutter_max_boxes boxes.
  std::vector<core::TriangleMesh> SceneMeshes() const;
  // Vertex positions of box mesh `k` for the draw (hidden below the floor when absent).
  std::vector<Eigen::Vector3f> BoxPositions(const HumanFrameDraw& draw, int k) const;
  size_t first_box_mesh() const { return options_.floor ? 2 : 1; }

  // Labels from a render whose mesh 0 is the body and which has the nearest-vertex buffer (and the
  // "canonical" attribute when correspondences are on); joints and visibility from the draw.
  HumanLabels Label(const HumanFrameDraw& draw, render::GBuffer& gbuffer) const;

  // The frame's JSON (camera, joints, labels); `extra` entries are added.
  core::Json FrameJson(int64_t frame, const HumanFrameDraw& draw, const HumanLabels& labels) const;
  // dataset.json contents shared by both kinds.
  core::Json DatasetJson(const std::string& kind) const;

  // Renderer of the calling pool thread with this scene's meshes set (created on first use). The
  // returned lock keeps it for the caller.
  struct ThreadRenderer {
    std::mutex mutex;
    std::unique_ptr<render::Renderer> renderer;
    render::GBuffer gbuffer;
  };
  ThreadRenderer& RendererForThisThread(bool set_scene) const;

  // The request for the label render (depth, nearest vertex, canonical attribute).
  render::RenderRequest LabelRequest() const;

  // Encoding helpers with the configured compression.
  std::string EncodeFloatExr(const core::Image<float>& image, const std::string& channel) const;
  std::string EncodeCorrespondenceExr(const HumanLabels& labels) const;
  std::string EncodePng8(const core::Image<uint8_t>& image) const;
  // PNG choices measured on rendered frames (core/png.h): images and depth use the Sub filter on
  // every row (as small as libpng's adaptive choice, about half the cost); part labels and masks
  // are unfiltered with zlib's run-length strategy (smaller and 4x cheaper than adaptive).
  std::string EncodeLabelPng(const core::Image<uint8_t>& image) const;
  std::string EncodeDepthPngMm(const core::Image<float>& depth_m) const;

 private:
  HumanSceneOptions options_;
  uint64_t seed_;
  bodymodels::BodyModel base_;
  std::vector<bodymodels::BodyModel> shaped_;  // One per entry of options_.shapes.
  std::vector<int> shape_ids_;
  std::vector<uint8_t> vertex_parts_;
  std::vector<uint32_t> vertex_regions_;
  std::vector<bodymodels::PoseSample> poses_;
  mutable std::mutex renderers_mutex_;
  mutable std::vector<std::unique_ptr<ThreadRenderer>> renderers_;
};

// Torso yaw label (stereo paper's orientation): the angle in degrees, in (-180, 180], about the
// world up axis (+y, right-handed) from the horizontal direction hip -> camera to the torso's
// facing direction (shoulder_left - shoulder_right) x up. 0 = facing the camera, 180 = back to it.
double TorsoYawDeg(const std::array<Eigen::Vector3d, bodymodels::kNumJoints>& joints_world,
                   const Eigen::Vector3d& camera_position_world);

}  // namespace posebench::scenes
