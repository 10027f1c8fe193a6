#include "scenes/human_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "bodymodels/capsule_body.h"
#include "bodymodels/geodesics.h"
#include "bodymodels/parts.h"
#include "bodymodels/procedural_poses.h"
#include "bodymodels/retarget.h"
#include "bodymodels/shapes.h"
#include "core/error.h"
#include "core/png.h"
#include "core/rng.h"
#include "core/strings.h"
#include "core/thread_pool.h"
#include "scenes/human_dataset.h"
#include "scenes/internal/human_pose_library.h"

namespace posebench::scenes {
namespace {

using bodymodels::Index;
using bodymodels::Joint;
constexpr double kDegToRad = std::numbers::pi / 180.0;

// Throws a bad-input Error naming the key of the first of `values` outside [lo, hi].
void CheckEach(const GeneratorConfig& config, std::string_view key, const std::vector<int>& values,
               int lo, int hi) {
  for (const int v : values) {
    if (v < lo || v > hi) {
      throw core::Error::BadInput(config.Where(key),
                                  core::StrCat("value ", v, " outside [", lo, ", ", hi, "]"));
    }
  }
}

void CheckOrdered(const GeneratorConfig& config, std::string_view min_key, double min_value,
                  std::string_view max_key, double max_value) {
  if (min_value > max_value) {
    throw core::Error::BadInput(config.Where(max_key),
                                core::StrCat("must be >= ", min_key, " (", min_value, ")"));
  }
}

// A horizontal direction (y = 0), normalised; +z when degenerate.
Eigen::Vector3d Horizontal(const Eigen::Vector3d& v) {
  Eigen::Vector3d h(v.x(), 0.0, v.z());
  const double n = h.norm();
  return n > 1e-9 ? Eigen::Vector3d(h / n) : Eigen::Vector3d::UnitZ();
}

// R_world_from_camera of an OpenCV camera looking along `forward` with world up +y.
Eigen::Matrix3d LookRotation(const Eigen::Vector3d& forward) {
  const Eigen::Vector3d z = forward.normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitY());
  if (x.norm() < 1e-9) x = Eigen::Vector3d::UnitX();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = z;
  return r;
}

// Unit cube [-0.5, 0.5]^3 with 4 vertices per face (flat normals), counter-clockwise outside.
core::TriangleMesh UnitBox() {
  core::TriangleMesh mesh;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      const int u = (axis + 1) % 3;
      const int v = (axis + 2) % 3;
      const auto base = static_cast<uint32_t>(mesh.positions.size());
      const double corners[4][2] = {{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}};
      for (const auto& c : corners) {
        Eigen::Vector3f p = Eigen::Vector3f::Zero();
        p[axis] = 0.5f * static_cast<float>(sign);
        p[u] = static_cast<float>(c[0]);
        p[v] = static_cast<float>(c[1]);
        mesh.positions.push_back(p);
      }
      if (sign > 0) {
        mesh.triangles.push_back({base, base + 1, base + 2});
        mesh.triangles.push_back({base, base + 2, base + 3});
      } else {
        mesh.triangles.push_back({base, base + 2, base + 1});
        mesh.triangles.push_back({base, base + 3, base + 2});
      }
    }
  }
  return mesh;
}

// A square floor at y = 0 of half-size `half_m`, facing up, with UVs in metres.
core::TriangleMesh FloorMesh(double half_m) {
  core::TriangleMesh mesh;
  const auto h = static_cast<float>(half_m);
  mesh.positions = {{-h, 0, -h}, {h, 0, -h}, {h, 0, h}, {-h, 0, h}};
  mesh.uvs = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  mesh.triangles = {{0, 2, 1}, {0, 3, 2}};  // Counter-clockwise seen from above (+y).
  mesh.normals.assign(4, Eigen::Vector3f::UnitY());
  return mesh;
}

}  // namespace

std::string HumanFramePath(int64_t frame, std::string_view file) {
  char folder[40];
  std::snprintf(folder, sizeof(folder), "frames/%06lld/", static_cast<long long>(frame));
  return core::StrCat(folder, file);
}

double TorsoYawDeg(const std::array<Eigen::Vector3d, bodymodels::kNumJoints>& joints_world,
                   const Eigen::Vector3d& camera_position_world) {
  const Eigen::Vector3d across =
      joints_world[Index(Joint::kShoulderLeft)] - joints_world[Index(Joint::kShoulderRight)];
  const Eigen::Vector3d facing = Horizontal(across.cross(Eigen::Vector3d::UnitY()));
  const Eigen::Vector3d to_camera =
      Horizontal(camera_position_world - joints_world[Index(Joint::kHipCenter)]);
  const double s = to_camera.cross(facing).y();
  const double c = to_camera.dot(facing);
  double yaw = std::atan2(s, c) / kDegToRad;
  if (yaw <= -180.0) yaw += 360.0;
  return yaw;
}

HumanSceneOptions ReadHumanSceneOptions(GeneratorConfig& config,
                                        const HumanSceneOptions& defaults) {
  HumanSceneOptions o = defaults;
  o.body_model = config.GetChoice("body.model", o.body_model, {"makehuman", "capsule"});
  const int num_shapes = static_cast<int>(bodymodels::StandardBodyShapes().size());
  std::vector<int> all_shapes;
  for (int i = 0; i < num_shapes; ++i) all_shapes.push_back(i);
  o.shapes = config.Get<std::vector<int>>("body.shapes", all_shapes);
  if (o.shapes.empty()) throw core::Error::BadInput(config.Where("body.shapes"), "is empty");
  CheckEach(config, "body.shapes", o.shapes, 0, num_shapes - 1);
  o.kernel_points = config.GetInRange("body.kernel_points", o.kernel_points, 16, 20000);

  o.clips = config.Get<std::vector<std::string>>("pose.clips", bodymodels::MocapClipIds());
  if (o.clips.empty()) throw core::Error::BadInput(config.Where("pose.clips"), "is empty");
  for (const auto& clip : o.clips) {
    const auto& ids = bodymodels::MocapClipIds();
    if (std::find(ids.begin(), ids.end(), clip) == ids.end()) {
      throw core::Error::BadInput(
          config.Where("pose.clips"),
          core::StrCat("unknown clip '", clip, "'; one of: ", core::StrJoin(ids, ", ")));
    }
  }
  o.min_mean_joint_distance_m =
      config.GetInRange("pose.min_mean_joint_distance_m", o.min_mean_joint_distance_m, 0.0, 1.0);
  o.perturbation_deg = config.GetInRange("pose.perturbation_deg", o.perturbation_deg, 0.0, 45.0);
  o.perturbations_per_pose =
      config.GetInRange("pose.perturbations_per_pose", o.perturbations_per_pose, 0, 100);
  o.mirror = config.Get("pose.mirror", o.mirror);
  internal::ReadPoseSourceKeys(config, &o);

  o.width = config.GetInRange("camera.width", o.width, 16, 8192);
  o.height = config.GetInRange("camera.height", o.height, 16, 8192);
  o.horizontal_fov_deg =
      config.GetInRange("camera.horizontal_fov_deg", o.horizontal_fov_deg, 5.0, 150.0);
  o.distance_min_m = config.GetInRange("camera.distance_min_m", o.distance_min_m, 1.2, 100.0);
  o.distance_max_m = config.GetInRange("camera.distance_max_m", o.distance_max_m, 1.2, 100.0);
  CheckOrdered(config, "camera.distance_min_m", o.distance_min_m, "camera.distance_max_m",
               o.distance_max_m);
  o.height_min_m = config.GetInRange("camera.height_min_m", o.height_min_m, 0.1, 10.0);
  o.height_max_m = config.GetInRange("camera.height_max_m", o.height_max_m, 0.1, 10.0);
  CheckOrdered(config, "camera.height_min_m", o.height_min_m, "camera.height_max_m",
               o.height_max_m);
  o.yaw_min_deg = config.GetInRange("camera.yaw_min_deg", o.yaw_min_deg, -360.0, 360.0);
  o.yaw_max_deg = config.GetInRange("camera.yaw_max_deg", o.yaw_max_deg, -360.0, 360.0);
  CheckOrdered(config, "camera.yaw_min_deg", o.yaw_min_deg, "camera.yaw_max_deg", o.yaw_max_deg);
  o.roll_max_deg = config.GetInRange("camera.roll_max_deg", o.roll_max_deg, 0.0, 45.0);
  o.pitch_max_deg = config.GetInRange("camera.pitch_max_deg", o.pitch_max_deg, 0.0, 45.0);

  o.crop_probability = config.GetInRange("crop.probability", o.crop_probability, 0.0, 1.0);
  o.crop_max_offset_fraction =
      config.GetInRange("crop.max_offset_fraction", o.crop_max_offset_fraction, 0.0, 2.0);

  o.floor = config.Get("floor.enabled", o.floor);
  o.clutter_max_boxes = config.GetInRange("clutter.max_boxes", o.clutter_max_boxes, 0, 32);
  o.clutter_probability = config.GetInRange("clutter.probability", o.clutter_probability, 0.0, 1.0);
  o.clutter_size_min_m = config.GetInRange("clutter.size_min_m", o.clutter_size_min_m, 0.01, 5.0);
  o.clutter_size_max_m = config.GetInRange("clutter.size_max_m", o.clutter_size_max_m, 0.01, 5.0);
  CheckOrdered(config, "clutter.size_min_m", o.clutter_size_min_m, "clutter.size_max_m",
               o.clutter_size_max_m);
  o.clutter_distance_min_m =
      config.GetInRange("clutter.distance_min_m", o.clutter_distance_min_m, 0.0, 50.0);
  o.clutter_distance_max_m =
      config.GetInRange("clutter.distance_max_m", o.clutter_distance_max_m, 0.0, 50.0);
  CheckOrdered(config, "clutter.distance_min_m", o.clutter_distance_min_m, "clutter.distance_max_m",
               o.clutter_distance_max_m);

  o.occlusion_tolerance_m =
      config.GetInRange("joints.occlusion_tolerance_m", o.occlusion_tolerance_m, 0.0, 1.0);

  o.correspondences = config.Get("output.correspondences", o.correspondences);
  static const std::vector<std::pair<std::string, core::ExrCompression>> kCompressions = {
      {"none", core::ExrCompression::kNone},
      {"rle", core::ExrCompression::kRle},
      {"zip_fast", core::ExrCompression::kZipFast},
      {"zip", core::ExrCompression::kZip},
      {"piz", core::ExrCompression::kPiz}};
  std::string compression_default;
  std::vector<std::string> compression_names;
  for (const auto& [name, value] : kCompressions) {
    compression_names.push_back(name);
    if (value == o.exr_compression) compression_default = name;
  }
  const std::string compression =
      config.GetChoice("output.exr_compression", compression_default, compression_names);
  for (const auto& [name, value] : kCompressions) {
    if (name == compression) o.exr_compression = value;
  }
  o.png_compression_level =
      config.GetInRange("output.png_compression_level", o.png_compression_level, 0, 9);
  o.backend = config.GetChoice("render.backend", o.backend, render::KnownBackends());
  return o;
}

HumanScene::HumanScene(const HumanSceneOptions& options, uint64_t seed)
    : options_(options), seed_(seed) {
  base_ = options_.body_model == "capsule" ? bodymodels::MakeCapsuleBody()
                                           : bodymodels::LoadMakeHumanBody();
  for (const int id : options_.shapes) {
    shaped_.push_back(bodymodels::ApplyBodyShape(base_, bodymodels::StandardBodyShapes()[id]));
    shape_ids_.push_back(id);
  }
  const std::vector<int32_t> parts = bodymodels::LabelBodyParts(base_.rest_mesh, base_.rig);
  vertex_parts_.assign(parts.begin(), parts.end());
  if (options_.correspondences) {
    bodymodels::GeodesicKernelOptions kernel_options;
    kernel_options.num_points = options_.kernel_points;
    const bodymodels::GeodesicKernel kernel = bodymodels::LoadOrBuildGeodesicKernel(
        base_.rest_mesh, base_.name, kernel_options, /*rebuild=*/false);
    vertex_regions_ = kernel.alpha;
  }

  poses_ = internal::BuildPoseLibrary(options_, base_, seed_);
}

core::PinholeIntrinsics HumanScene::intrinsics() const {
  return core::PinholeIntrinsics::FromHorizontalFov(options_.width, options_.height,
                                                    options_.horizontal_fov_deg);
}

HumanFrameDraw HumanScene::Draw(int64_t frame) const {
  const HumanSceneOptions& o = options_;
  core::Rng rng =
      core::Rng::ForItem(seed_, core::RngStream::kSceneFrame, static_cast<uint64_t>(frame));
  HumanFrameDraw d;
  const uint32_t shape_slot = rng.UniformInt(static_cast<uint32_t>(shaped_.size()));
  d.shape_id = shape_ids_[shape_slot];
  d.pose_index = rng.UniformInt(static_cast<uint32_t>(poses_.size()));
  const bodymodels::BodyModel& body = shaped_[shape_slot];

  // Pose in place: the mocap's horizontal root trajectory is dropped, then the body is lifted so
  // that its lowest vertex touches the floor (y = 0).
  d.theta = poses_[d.pose_index].theta;
  d.theta[bodymodels::kTranslationParameter] = 0.0;
  d.theta[bodymodels::kTranslationParameter + 2] = 0.0;
  d.vertices_world = bodymodels::PoseVertices(body.rest_mesh.positions, body.rig, d.theta);
  float min_y = std::numeric_limits<float>::max();
  float max_y = std::numeric_limits<float>::lowest();
  for (const auto& p : d.vertices_world) {
    min_y = std::min(min_y, p.y());
    max_y = std::max(max_y, p.y());
  }
  d.theta[bodymodels::kTranslationParameter + 1] -= min_y;
  for (auto& p : d.vertices_world) p.y() -= min_y;
  d.joints_world = bodymodels::PoseJoints(body.rig, d.theta);

  // Camera on a circle around the hip: yaw 0 is in front of the torso.
  const Eigen::Vector3d hip = d.joints_world[Index(Joint::kHipCenter)];
  const Eigen::Vector3d across =
      d.joints_world[Index(Joint::kShoulderLeft)] - d.joints_world[Index(Joint::kShoulderRight)];
  const Eigen::Vector3d facing = Horizontal(across.cross(Eigen::Vector3d::UnitY()));
  d.camera_yaw_deg = rng.Uniform(o.yaw_min_deg, o.yaw_max_deg);
  d.camera_distance_m = rng.Uniform(o.distance_min_m, o.distance_max_m);
  d.camera_height_m = rng.Uniform(o.height_min_m, o.height_max_m);
  const Eigen::Vector3d direction =
      Eigen::AngleAxisd(d.camera_yaw_deg * kDegToRad, Eigen::Vector3d::UnitY()) * facing;
  const Eigen::Vector3d position(hip.x() + d.camera_distance_m * direction.x(), d.camera_height_m,
                                 hip.z() + d.camera_distance_m * direction.z());
  const Eigen::Vector3d target(hip.x(), 0.5 * static_cast<double>(max_y - min_y), hip.z());
  const double roll = rng.Uniform(-o.roll_max_deg, o.roll_max_deg) * kDegToRad;
  const double pitch = rng.Uniform(-o.pitch_max_deg, o.pitch_max_deg) * kDegToRad;
  d.cropped = rng.Bernoulli(o.crop_probability);
  const core::PinholeIntrinsics k = intrinsics();
  const double half_hfov = std::atan(0.5 * k.width / k.fx);
  const double half_vfov = std::atan(0.5 * k.height / k.fy);
  const double crop_yaw = rng.Uniform(-1.0, 1.0) * o.crop_max_offset_fraction * half_hfov;
  const double crop_pitch = rng.Uniform(-1.0, 1.0) * o.crop_max_offset_fraction * half_vfov;
  Eigen::Matrix3d rotation = LookRotation(target - position) *
                             Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()).matrix() *
                             Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).matrix();
  if (d.cropped) {
    rotation = rotation * Eigen::AngleAxisd(crop_yaw, Eigen::Vector3d::UnitY()).matrix() *
               Eigen::AngleAxisd(crop_pitch, Eigen::Vector3d::UnitX()).matrix();
  }
  d.camera.intrinsics = k;
  d.camera.T_world_from_camera = Eigen::Isometry3d::Identity();
  d.camera.T_world_from_camera.linear() = rotation;
  d.camera.T_world_from_camera.translation() = position;
  d.torso_yaw_deg = TorsoYawDeg(d.joints_world, position);

  // Clutter boxes on the floor around the body, never overlapping the hip's 0.3 m column.
  for (int b = 0; b < o.clutter_max_boxes; ++b) {
    const bool present = rng.Bernoulli(o.clutter_probability);
    const double angle = rng.Uniform(0.0, 2.0 * std::numbers::pi);
    const double distance = rng.Uniform(o.clutter_distance_min_m, o.clutter_distance_max_m);
    ClutterBox box;
    for (int a = 0; a < 3; ++a)
      box.size_m[a] = rng.Uniform(o.clutter_size_min_m, o.clutter_size_max_m);
    box.yaw_rad = rng.Uniform(0.0, std::numbers::pi);
    if (!present) continue;
    const double reach = 0.3 + 0.5 * std::hypot(box.size_m.x(), box.size_m.z()) + distance;
    box.centre_m = Eigen::Vector3d(hip.x() + reach * std::cos(angle), 0.5 * box.size_m.y(),
                                   hip.z() + reach * std::sin(angle));
    d.boxes.push_back(box);
  }
  return d;
}

std::vector<core::TriangleMesh> HumanScene::SceneMeshes() const {
  std::vector<core::TriangleMesh> meshes;
  core::TriangleMesh body;
  body.positions = base_.rest_mesh.positions;
  body.triangles = base_.rest_mesh.triangles;
  if (options_.correspondences) {
    core::VertexFloatAttribute canonical;
    canonical.dimension = 3;
    for (const auto& p : base_.rest_mesh.positions)
      canonical.values.insert(canonical.values.end(), {p.x(), p.y(), p.z()});
    body.vertex_float_attributes.emplace("canonical", std::move(canonical));
  }
  meshes.push_back(std::move(body));
  if (options_.floor) meshes.push_back(FloorMesh(60.0));
  for (int b = 0; b < options_.clutter_max_boxes; ++b) meshes.push_back(UnitBox());
  return meshes;
}

std::vector<Eigen::Vector3f> HumanScene::BoxPositions(const HumanFrameDraw& draw, int k) const {
  static const core::TriangleMesh unit = UnitBox();
  std::vector<Eigen::Vector3f> positions;
  positions.reserve(unit.positions.size());
  if (k >= static_cast<int>(draw.boxes.size())) {
    // Absent: a tiny box far below the floor, outside every view.
    for (const auto& p : unit.positions)
      positions.push_back(1e-3f * p + Eigen::Vector3f(0.0f, -500.0f, 0.0f));
    return positions;
  }
  const ClutterBox& box = draw.boxes[static_cast<size_t>(k)];
  const Eigen::Matrix3d r = Eigen::AngleAxisd(box.yaw_rad, Eigen::Vector3d::UnitY()).matrix();
  for (const auto& p : unit.positions) {
    const Eigen::Vector3d q = r * p.cast<double>().cwiseProduct(box.size_m) + box.centre_m;
    positions.push_back(q.cast<float>());
  }
  return positions;
}

render::RenderRequest HumanScene::LabelRequest() const {
  render::RenderRequest request;
  request.buffers.depth = true;
  request.buffers.triangle_id = false;
  request.buffers.nearest_vertex = true;
  if (options_.correspondences) request.buffers.float_attributes = {"canonical"};
  return request;
}

HumanLabels HumanScene::Label(const HumanFrameDraw& draw, render::GBuffer& gbuffer) const {
  const int w = options_.width;
  const int h = options_.height;
  HumanLabels labels;
  labels.gt_depth_m = std::move(gbuffer.depth_m);
  labels.parts = core::Image<uint8_t>(w, h, 1, kBackgroundPart);
  labels.mask = core::Image<uint8_t>(w, h, 1, 0);
  const size_t body_vertices = num_body_vertices();
  const core::Image<uint32_t>& nearest = gbuffer.nearest_vertex;
  if (options_.correspondences) {
    labels.canonical = core::Image<float>(w, h, 3, 0.0f);
    labels.vertex_index = core::Image<uint32_t>(w, h, 1, kNoCorrespondence);
    labels.region_index = core::Image<uint32_t>(w, h, 1, kNoCorrespondence);
  }
  const auto canonical_it = gbuffer.float_attributes.find("canonical");
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const uint32_t v = nearest(x, y);
      if (v == render::kNoVertex || v >= body_vertices) continue;
      labels.parts(x, y) = vertex_parts_[v];
      labels.mask(x, y) = 255;
      if (options_.correspondences) {
        labels.vertex_index(x, y) = v;
        labels.region_index(x, y) = vertex_regions_[v];
        for (int c = 0; c < 3; ++c) labels.canonical(x, y, c) = canonical_it->second(x, y, c);
      }
    }
  }

  const core::PinholeIntrinsics& k = draw.camera.intrinsics;
  for (const auto& joint : draw.joints_world) {
    const Eigen::Vector3d p = draw.camera.CameraFromWorld(joint);
    labels.joints_camera_m.push_back(p);
    const Eigen::Vector2d px = p.z() > 1e-6 ? k.Project(p) : Eigen::Vector2d(-1e6, -1e6);
    labels.joints_px.push_back(px);
    bool visible = p.z() > 1e-6 && k.InImage(px);
    if (visible) {
      const int u = static_cast<int>(std::lround(px.x()));
      const int v = static_cast<int>(std::lround(px.y()));
      visible = labels.mask(u, v) != 0 &&
                labels.gt_depth_m(u, v) >= p.z() - options_.occlusion_tolerance_m;
    }
    labels.joint_visible.push_back(visible ? 1 : 0);
  }
  return labels;
}

core::Json HumanScene::FrameJson(int64_t frame, const HumanFrameDraw& draw,
                                 const HumanLabels& labels) const {
  core::Json j;
  j["frame"] = frame;
  j["intrinsics"] = core::IntrinsicsToJson(draw.camera.intrinsics);
  j["T_world_from_camera"] = core::IsometryToJson(draw.camera.T_world_from_camera);
  core::Json joints_camera = core::Json::array();
  core::Json joints_px = core::Json::array();
  for (size_t i = 0; i < labels.joints_camera_m.size(); ++i) {
    const auto& p = labels.joints_camera_m[i];
    joints_camera.push_back({p.x(), p.y(), p.z()});
    joints_px.push_back({labels.joints_px[i].x(), labels.joints_px[i].y()});
  }
  j["joints_camera_m"] = std::move(joints_camera);
  j["joints_px"] = std::move(joints_px);
  j["joint_visible"] = labels.joint_visible;
  j["shape_id"] = draw.shape_id;
  j["shape_name"] = bodymodels::StandardBodyShapes()[draw.shape_id].name;
  j["theta"] = std::vector<double>(draw.theta.data(), draw.theta.data() + draw.theta.size());
  const bodymodels::PoseSample& sample = poses_[draw.pose_index];
  j["mocap_source"] = sample.clip;
  j["mocap_frame"] = sample.frame;
  j["mirrored"] = sample.mirrored;
  j["perturbation"] = sample.perturbation;
  j["torso_yaw_deg"] = draw.torso_yaw_deg;
  j["camera_yaw_deg"] = draw.camera_yaw_deg;
  j["camera_distance_m"] = draw.camera_distance_m;
  j["camera_height_m"] = draw.camera_height_m;
  j["cropped"] = draw.cropped;
  j["clutter_boxes"] = static_cast<int>(draw.boxes.size());
  return j;
}

core::Json HumanScene::DatasetJson(const std::string& kind) const {
  core::Json j;
  j["kind"] = kind;
  j["width"] = options_.width;
  j["height"] = options_.height;
  j["intrinsics"] = core::IntrinsicsToJson(intrinsics());
  std::vector<std::string> joints;
  for (int i = 0; i < bodymodels::kNumJoints; ++i) joints.emplace_back(bodymodels::JointName(i));
  std::vector<std::string> parts;
  for (int i = 0; i < bodymodels::kNumBodyParts; ++i)
    parts.emplace_back(bodymodels::BodyPartName(i));
  j["joint_names"] = joints;
  j["part_names"] = parts;
  j["body"] = base_.name;
  j["body_vertices"] = num_body_vertices();
  j["discretisation_points"] = options_.correspondences ? options_.kernel_points : 0;
  j["correspondences"] = options_.correspondences;
  j["poses"] = poses_.size();
  // Only when not the default, so that datasets made without the key stay byte-identical.
  if (options_.frame_begin != 0.0 || options_.frame_end != 1.0)
    j["pose_frame_range"] = {options_.frame_begin, options_.frame_end};
  if (options_.procedural_fraction > 0.0) {
    j["procedural_poses"] = static_cast<int64_t>(std::count_if(
        poses_.begin(), poses_.end(),
        [](const bodymodels::PoseSample& p) { return p.clip == bodymodels::kProceduralClip; }));
  }
  return j;
}

HumanScene::ThreadRenderer& HumanScene::RendererForThisThread(bool set_scene) const {
  const auto index = static_cast<size_t>(core::ThreadPool::CurrentThreadIndex());
  ThreadRenderer* slot = nullptr;
  {
    std::lock_guard lock(renderers_mutex_);
    if (renderers_.size() <= index) {
      renderers_.resize(
          std::max<size_t>(index + 1, static_cast<size_t>(core::DefaultThreadCount())));
    }
    if (renderers_[index] == nullptr) renderers_[index] = std::make_unique<ThreadRenderer>();
    slot = renderers_[index].get();
  }
  if (slot->renderer == nullptr) {
    std::lock_guard lock(slot->mutex);
    slot->renderer = render::CreateRenderer(options_.backend);
    if (set_scene) slot->renderer->SetScene(SceneMeshes());
  }
  return *slot;
}

std::string HumanScene::EncodeFloatExr(const core::Image<float>& image,
                                       const std::string& channel) const {
  const core::ExrChannelView view{channel, core::ExrPixelType::kFloat, image.view(), {}};
  return core::EncodeExr(image.width(), image.height(), std::span(&view, 1),
                         options_.exr_compression);
}

std::string HumanScene::EncodeCorrespondenceExr(const HumanLabels& labels) const {
  const int w = options_.width;
  const int h = options_.height;
  std::array<core::Image<float>, 3> xyz;
  for (int c = 0; c < 3; ++c) {
    xyz[c] = core::Image<float>(w, h);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) xyz[c](x, y) = labels.canonical(x, y, c);
    }
  }
  const std::vector<core::ExrChannelView> channels = {
      {"canonical.X", core::ExrPixelType::kFloat, xyz[0].view(), {}},
      {"canonical.Y", core::ExrPixelType::kFloat, xyz[1].view(), {}},
      {"canonical.Z", core::ExrPixelType::kFloat, xyz[2].view(), {}},
      {"region_index", core::ExrPixelType::kUint, {}, labels.region_index.view()},
      {"vertex_index", core::ExrPixelType::kUint, {}, labels.vertex_index.view()},
  };
  return core::EncodeExr(w, h, channels, options_.exr_compression);
}

std::string HumanScene::EncodePng8(const core::Image<uint8_t>& image) const {
  return core::EncodePng(
      image.view(), {.compression_level = options_.png_compression_level, .sub_filter_only = true});
}

std::string HumanScene::EncodeLabelPng(const core::Image<uint8_t>& image) const {
  return core::EncodePng(image.view(), {.compression_level = options_.png_compression_level,
                                        .row_filters = false,
                                        .run_length = true});
}

std::string HumanScene::EncodeDepthPngMm(const core::Image<float>& depth_m) const {
  core::Image<uint16_t> mm(depth_m.width(), depth_m.height());
  for (size_t i = 0; i < depth_m.size(); ++i) {
    const double v = std::round(static_cast<double>(depth_m.data()[i]) * 1000.0);
    mm.data()[i] = static_cast<uint16_t>(std::clamp(v, 0.0, 65535.0));
  }
  return core::EncodePng(
      mm.view(), {.compression_level = options_.png_compression_level, .sub_filter_only = true});
}

}  // namespace posebench::scenes
