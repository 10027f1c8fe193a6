#include "scenes/object_rgbd.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <span>

#include "core/error.h"
#include "core/json.h"
#include "core/png.h"
#include "core/rng.h"
#include "core/thread_pool.h"
#include "render/renderer.h"
#include "render/sensors.h"
#include "render/shapes.h"
#include "render/silhouette.h"
#include "scenes/bop_writer.h"
#include "scenes/internal/table.h"
#include "scenes/object_zoo.h"

namespace posebench::scenes {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::Vector3f;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr int kPlacementAttempts = 100;
constexpr int kCameraAttempts = 32;
constexpr double kCameraClearance_m = 0.05;  // Of every bounding sphere in front of the camera.

struct Options {
  std::vector<std::string> object_names;  // obj_id = 1 + index.
  int objects_min = 3;
  int objects_max = 8;
  bool repeats = true;
  double lying_probability = 0.2;
  double colour_jitter = 0.15;
  int distractors_min = 0;
  int distractors_max = 3;
  double distractor_size_min_m = 0.03;
  double distractor_size_max_m = 0.12;
  double table_size_m = 2.0;
  double placement_radius_m = 0.35;
  double min_gap_m = 0.005;
  int texture_px = 256;
  double texture_period_m = 0.3;
  int width = 640;
  int height = 480;
  double horizontal_fov_deg = 58.0;
  int views_per_scene = 4;
  double distance_min_m = 0.5;
  double distance_max_m = 1.5;
  double elevation_min_deg = 30.0;
  double elevation_max_deg = 80.0;
  double target_jitter_m = 0.05;
  double ambient_min = 0.2;
  double ambient_max = 0.5;
  double light_elevation_min_deg = 30.0;
  std::string sensor_model = "kinect_v1";
  std::string split = "train";
  double depth_scale_mm = 0.1;
  int png_compression = 1;
  // libdeflate: RGB and depth through libdeflate, masks through core/png's run-length deflate;
  // zlib: all through libpng and zlib.
  std::string png_encoder = "libdeflate";
  std::string backend = "embree";
};

Options ReadOptions(GeneratorConfig& c) {
  Options o;
  const std::vector<std::string> all = ZooObjectNames();
  o.object_names = c.Get<std::vector<std::string>>("objects.names", all);
  if (o.object_names.empty())
    throw core::Error::BadInput(c.Where("objects.names"), "must name at least one object");
  for (size_t i = 0; i < o.object_names.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (o.object_names[i] == o.object_names[j]) {
        throw core::Error::BadInput(c.Where("objects.names"),
                                    core::StrCat("'", o.object_names[i], "' is listed twice"));
      }
    }
  }
  o.objects_min = c.GetInRange("objects.count_min", o.objects_min, 1, 16);
  o.objects_max = c.GetInRange("objects.count_max", o.objects_max, o.objects_min, 16);
  o.repeats = c.Get("objects.repeats", o.repeats);
  if (!o.repeats && o.objects_max > static_cast<int>(o.object_names.size())) {
    throw core::Error::BadInput(
        c.Where("objects.count_max"),
        core::StrCat("is ", o.objects_max, " but objects.repeats is false and only ",
                     o.object_names.size(), " objects are named"));
  }
  o.lying_probability = c.GetInRange("objects.lying_probability", o.lying_probability, 0.0, 1.0);
  o.colour_jitter = c.GetInRange("objects.colour_jitter", o.colour_jitter, 0.0, 0.5);
  o.distractors_min = c.GetInRange("distractors.count_min", o.distractors_min, 0, 16);
  o.distractors_max =
      c.GetInRange("distractors.count_max", o.distractors_max, o.distractors_min, 16);
  o.distractor_size_min_m =
      c.GetInRange("distractors.size_min_m", o.distractor_size_min_m, 0.01, 0.3);
  o.distractor_size_max_m =
      c.GetInRange("distractors.size_max_m", o.distractor_size_max_m, o.distractor_size_min_m, 0.3);
  o.table_size_m = c.GetInRange("table.size_m", o.table_size_m, 0.3, 20.0);
  o.placement_radius_m =
      c.GetInRange("table.placement_radius_m", o.placement_radius_m, 0.05, 0.5 * o.table_size_m);
  o.min_gap_m = c.GetInRange("table.min_gap_m", o.min_gap_m, 0.0, 0.1);
  o.texture_px = c.GetInRange("table.texture_px", o.texture_px, 16, 2048);
  o.texture_period_m = c.GetInRange("table.texture_period_m", o.texture_period_m, 0.01, 10.0);
  o.width = c.GetInRange("camera.width", o.width, 16, 8192);
  o.height = c.GetInRange("camera.height", o.height, 16, 8192);
  o.horizontal_fov_deg =
      c.GetInRange("camera.horizontal_fov_deg", o.horizontal_fov_deg, 10.0, 150.0);
  o.views_per_scene = c.GetInRange("camera.views_per_scene", o.views_per_scene, 1, 1000);
  o.distance_min_m = c.GetInRange("camera.distance_min_m", o.distance_min_m, 0.2, 10.0);
  o.distance_max_m =
      c.GetInRange("camera.distance_max_m", o.distance_max_m, o.distance_min_m, 10.0);
  o.elevation_min_deg = c.GetInRange("camera.elevation_min_deg", o.elevation_min_deg, 5.0, 85.0);
  o.elevation_max_deg =
      c.GetInRange("camera.elevation_max_deg", o.elevation_max_deg, o.elevation_min_deg, 85.0);
  o.target_jitter_m = c.GetInRange("camera.target_jitter_m", o.target_jitter_m, 0.0, 1.0);
  o.ambient_min = c.GetInRange("lighting.ambient_min", o.ambient_min, 0.0, 1.0);
  o.ambient_max = c.GetInRange("lighting.ambient_max", o.ambient_max, o.ambient_min, 1.0);
  o.light_elevation_min_deg =
      c.GetInRange("lighting.elevation_min_deg", o.light_elevation_min_deg, 0.0, 90.0);
  o.sensor_model = c.GetChoice("sensor.model", o.sensor_model, {"ideal", "kinect_v1", "tof"});
  o.split = c.Get<std::string>("output.split", o.split);
  const bool split_ok =
      !o.split.empty() && std::all_of(o.split.begin(), o.split.end(), [](char ch) {
        return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-';
      });
  if (!split_ok) {
    throw core::Error::BadInput(c.Where("output.split"),
                                "must be a folder name of letters, digits, '_' or '-'");
  }
  o.depth_scale_mm = c.GetInRange("output.depth_scale_mm", o.depth_scale_mm, 0.001, 10.0);
  o.png_encoder = c.GetChoice("output.png_encoder", o.png_encoder, {"libdeflate", "zlib"});
  o.png_compression = c.GetInRange("output.png_compression_level", o.png_compression,
                                   o.png_encoder == "libdeflate" ? 1 : 0, 9);
  o.backend = c.GetChoice("render.backend", o.backend, render::KnownBackends());
  return o;
}

// An object placed in a scene: annotated (obj_id >= 1) or a distractor (obj_id 0).
struct Instance {
  std::shared_ptr<const ZooObject> object;
  int obj_id = 0;
  Eigen::Isometry3d T_world_from_model = Eigen::Isometry3d::Identity();
  Vector3f colour_scale = Vector3f::Ones();
  double bounding_radius_m = 0.0;  // Of the vertices about the model origin.
};

struct View {
  core::Camera camera;
  render::Light light;
};

struct SceneLayout {
  std::vector<Instance> instances;  // Annotated objects first (in gt_id order), then distractors.
  std::vector<View> views;
  Vector3f background_rgb = Vector3f::Zero();
};

double BoundingRadius(const core::TriangleMesh& mesh) {
  double r = 0.0;
  for (const auto& p : mesh.positions) r = std::max(r, static_cast<double>(p.norm()));
  return r;
}

// Zeroes rows [row_begin, row_end) x columns [col_begin, col_end) of `mask`.
void ClearBox(core::Image<uint8_t>& mask, int row_begin, int row_end, int col_begin, int col_end) {
  for (int y = row_begin; y < row_end; ++y)
    for (int x = col_begin; x < col_end; ++x) mask(x, y) = 0;
}

// Bounding box of a set of pixels, grown pixel by pixel; x, y, w, h as bop_toolkit
// (w = x_max - x_min), [-1, -1, -1, -1] when empty.
struct PixelBox {
  int x0 = std::numeric_limits<int>::max(), y0 = std::numeric_limits<int>::max(), x1 = -1, y1 = -1;
  void Add(int x, int y) {
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  std::array<int, 4> Bop() const {
    if (x1 < 0) return {-1, -1, -1, -1};
    return {x0, y0, x1 - x0, y1 - y0};
  }
};

// std::lround for 0 <= v < 2^31 without the libm call (v - trunc(v) is exact).
inline int64_t RoundNonNegative(double v) {
  const auto t = static_cast<int64_t>(v);
  return t + (v - static_cast<double>(t) >= 0.5);
}

class ObjectRgbdGenerator final : public KindGenerator {
 public:
  ObjectRgbdGenerator(Options options, uint64_t seed,
                      std::vector<std::shared_ptr<const ZooObject>> objects,
                      std::unique_ptr<render::Sensor> sensor,
                      std::unique_ptr<render::Renderer> first_renderer)
      : o_(std::move(options)),
        seed_(seed),
        objects_(std::move(objects)),
        sensor_(std::move(sensor)) {
    intrinsics_ =
        core::PinholeIntrinsics::FromHorizontalFov(o_.width, o_.height, o_.horizontal_fov_deg);
    renderers_.push_back(std::move(first_renderer));
  }

  std::vector<OutputFile> DatasetFiles() const override {
    std::vector<OutputFile> files;
    files.push_back({"camera.json", BopCameraJson({intrinsics_, o_.depth_scale_mm})});
    std::vector<BopModelInfo> info;
    std::vector<std::pair<int, std::string>> names;
    for (size_t i = 0; i < objects_.size(); ++i) {
      const ZooObject& object = *objects_[i];
      const int obj_id = static_cast<int>(i) + 1;
      files.push_back({BopModelPath(obj_id),
                       BopModelPly(object.mesh, core::StrCat("posebench object_rgbd model ",
                                                             object.name, ", millimetres"))});
      const Eigen::AlignedBox3f box = object.mesh.Bounds();
      BopModelInfo& model = info.emplace_back();
      model.obj_id = obj_id;
      model.diameter_mm = object.diameter_m * 1000.0;
      model.min_mm = box.min().cast<double>() * 1000.0;
      model.size_mm = box.sizes().cast<double>() * 1000.0;
      for (Eigen::Isometry3d t : object.symmetries_discrete) {
        t.translation() *= 1000.0;
        model.symmetries_discrete_mm.push_back(t);
      }
      for (const ContinuousSymmetry& s : object.symmetries_continuous)
        model.symmetries_continuous.push_back({s.axis, s.offset_m * 1000.0});
      names.emplace_back(obj_id, object.name);
    }
    files.push_back({"models/models_info.json", BopModelsInfoJson(info)});
    files.push_back({"models/models_names.json", BopModelsNamesJson(names)});
    return files;
  }

  std::vector<OutputFile> GenerateFrame(int64_t frame) const override {
    const SceneLayout layout = Layout(frame);
    const auto texture = internal::MakeTableTexture(seed_, frame, o_.texture_px);

    // The render scene: every instance posed in the world, then the table. The meshes are kept
    // per thread from frame to frame, so their arrays are refilled rather than allocated afresh.
    thread_local std::vector<core::TriangleMesh> meshes;
    if (meshes.size() < layout.instances.size() + 1) meshes.resize(layout.instances.size() + 1);
    std::vector<uint32_t> triangle_end;  // Cumulative triangle count per mesh.
    uint32_t triangles = 0;
    for (size_t i = 0; i < layout.instances.size(); ++i) {
      const Instance& instance = layout.instances[i];
      const core::TriangleMesh& model = instance.object->mesh;
      core::TriangleMesh& posed = meshes[i];
      const Eigen::Matrix3f r = instance.T_world_from_model.linear().cast<float>();
      const Vector3f t = instance.T_world_from_model.translation().cast<float>();
      posed.positions.resize(model.num_vertices());
      for (size_t v = 0; v < model.num_vertices(); ++v)
        posed.positions[v] = r * model.positions[v] + t;
      posed.normals.resize(model.normals.size());
      for (size_t v = 0; v < model.normals.size(); ++v) posed.normals[v] = r * model.normals[v];
      posed.uvs = model.uvs;
      posed.triangles = model.triangles;
      posed.triangle_materials = model.triangle_materials;
      posed.materials = model.materials;
      posed.vertex_int_attributes.clear();
      posed.vertex_float_attributes.clear();
      for (auto& m : posed.materials)
        m.diffuse_rgb = m.diffuse_rgb.cwiseProduct(instance.colour_scale).cwiseMin(1.0f);
      triangles += static_cast<uint32_t>(model.num_triangles());
      triangle_end.push_back(triangles);
    }
    meshes[layout.instances.size()] =
        internal::MakeTable(o_.table_size_m, o_.texture_period_m, texture);
    render::Renderer& renderer = ThreadRenderer();
    renderer.SetScene(std::span(meshes.data(), layout.instances.size() + 1));

    const std::string dir = BopSceneDir(o_.split, frame);
    // Sub filter for RGB and depth, run-length zlib for masks: smaller and cheaper than libpng's
    // adaptive filters on these images; libdeflate compresses RGB and depth 2.5x faster than
    // zlib at level 1, and smaller (measured, docs/datasets.md).
    const core::PngWriteOptions png{.compression_level = o_.png_compression,
                                    .sub_filter_only = true,
                                    .libdeflate = o_.png_encoder == "libdeflate"};
    // Masks are runs of 0 and 255: unfiltered rows compress as well and encode 5x faster, and
    // posebench's run-length deflate (with png_encoder libdeflate) ~5x faster than zlib's.
    const core::PngWriteOptions mask_png{.compression_level = o_.png_compression,
                                         .row_filters = false,
                                         .run_length = true,
                                         .fixed_huffman_runs = o_.png_encoder == "libdeflate"};
    std::vector<OutputFile> files;
    std::map<int, BopImageCamera> scene_camera;
    std::map<int, std::vector<BopGtPose>> scene_gt;
    std::map<int, std::vector<BopGtInfo>> scene_gt_info;
    int num_annotated = 0;
    for (const Instance& instance : layout.instances) num_annotated += instance.obj_id > 0;

    // Reused by every view, as are the depth PNG and the two masks, and kept per thread from
    // frame to frame (the renderer refills what it is asked for; fresh 640x480 buffers cost a
    // page fault per 4 KiB).
    thread_local render::GBuffer g;
    thread_local core::Image<uint16_t> depth_png;
    thread_local core::Image<uint8_t> full_mask, visible_mask;
    for (auto* mask : {&full_mask, &visible_mask}) {
      if (mask->width() != o_.width || mask->height() != o_.height) {
        *mask = core::Image<uint8_t>(o_.width, o_.height, 1, 0);
      } else {
        mask->Fill(0);  // Cleared after each use, but not if an earlier frame threw midway.
      }
    }
    if (depth_png.width() != o_.width || depth_png.height() != o_.height)
      depth_png = core::Image<uint16_t>(o_.width, o_.height, 1, 0);
    const render::BufferSet ideal_buffers = sensor_->IdealBuffers();
    // The annotated instance of each triangle id in (0, last_annotated_id]: instance i has the
    // ids (triangle_end[i - 1], triangle_end[i]] (a look-up per pixel instead of a search).
    const uint32_t last_annotated_id =
        num_annotated == 0 ? 0 : triangle_end[static_cast<size_t>(num_annotated) - 1];
    thread_local std::vector<uint16_t> instance_of_id;
    instance_of_id.resize(size_t{last_annotated_id} + 1);
    for (int i = 0; i < num_annotated; ++i) {
      const uint32_t first_id = i == 0 ? 0 : triangle_end[static_cast<size_t>(i) - 1];
      std::fill(instance_of_id.begin() + first_id + 1,
                instance_of_id.begin() + triangle_end[static_cast<size_t>(i)] + 1,
                static_cast<uint16_t>(i));
    }
    for (int im = 0; im < static_cast<int>(layout.views.size()); ++im) {
      const View& view = layout.views[static_cast<size_t>(im)];
      const core::Camera& camera = view.camera;
      // One render of the view gives RGB, the instance ids and the sensor's noiseless input.
      render::RenderRequest request;
      request.buffers = ideal_buffers;
      request.buffers.triangle_id = true;
      request.buffers.rgb = true;
      request.light = view.light;
      request.background_rgb = layout.background_rgb;
      renderer.Render(camera, request, g);
      const render::SensorFrame sensed = sensor_->CaptureFrom(
          renderer, camera, g, seed_, static_cast<uint64_t>(frame) * o_.views_per_scene + im);

      // Depth PNG: depth_m * 1000 / depth_scale, 0 where invalid or beyond 16 bits.
      int64_t idx = 0;
      for (const float d : sensed.depth_m.pixels()) {
        const double units = d * 1000.0 / o_.depth_scale_mm;
        depth_png.data()[idx++] =
            (d > 0 && units < 65535.5) ? static_cast<uint16_t>(RoundNonNegative(units)) : 0;
      }
      // Visible masks: the pixels whose nearest surface belongs to the instance (from the triangle
      // ids; distractors and the table come after the annotated instances). Counted and boxed
      // here; each mask is drawn within its box when it is written.
      std::vector<int64_t> visib(static_cast<size_t>(num_annotated), 0);
      std::vector<PixelBox> visible_box(static_cast<size_t>(num_annotated));
      for (int y = 0; y < o_.height; ++y) {
        const uint32_t* ids = &g.triangle_id(0, y);
        for (int x = 0; x < o_.width; ++x) {
          const uint32_t id = ids[x];
          if (id == 0 || id > last_annotated_id) continue;
          const size_t instance = instance_of_id[id];
          ++visib[instance];
          visible_box[instance].Add(x, y);
        }
      }

      files.push_back(
          {core::StrCat(dir, "/rgb/", BopImageFileName(im)), core::EncodePng(g.rgb, png)});
      files.push_back(
          {core::StrCat(dir, "/depth/", BopImageFileName(im)), core::EncodePng(depth_png, png)});

      const Eigen::Isometry3d T_camera_from_world = camera.T_world_from_camera.inverse();
      std::vector<BopGtPose>& gt = scene_gt[im];
      std::vector<BopGtInfo>& gt_info = scene_gt_info[im];
      for (int gt_id = 0; gt_id < num_annotated; ++gt_id) {
        const Instance& instance = layout.instances[static_cast<size_t>(gt_id)];
        const Eigen::Isometry3d T_camera_from_model =
            T_camera_from_world * instance.T_world_from_model;
        const core::TriangleMesh& model = instance.object->mesh;
        thread_local std::vector<Vector3d> p_camera;
        p_camera.resize(model.num_vertices());
        for (size_t v = 0; v < model.num_vertices(); ++v)
          p_camera[v] = T_camera_from_model * model.positions[v].cast<double>();
        const render::Silhouette full =
            render::RasterizeSilhouette(p_camera, model.triangles, intrinsics_, full_mask);
        int64_t valid = 0;
        for (int y = full.row_begin; y < full.row_end; ++y) {
          const uint8_t* in_mask = &full_mask(0, y);
          const float* depth_m = &sensed.depth_m(0, y);
          for (int x = full.col_begin; x < full.col_end; ++x)
            valid += in_mask[x] != 0 && depth_m[x] > 0;
        }
        const int64_t visib_px = visib[static_cast<size_t>(gt_id)];
        const PixelBox& box = visible_box[static_cast<size_t>(gt_id)];
        // This instance's triangle ids are (first_id, last_id].
        const uint32_t first_id = gt_id == 0 ? 0 : triangle_end[static_cast<size_t>(gt_id) - 1];
        const uint32_t last_id = triangle_end[static_cast<size_t>(gt_id)];
        for (int y = box.y0; y <= box.y1; ++y) {
          const uint32_t* ids = &g.triangle_id(0, y);
          for (int x = box.x0; x <= box.x1; ++x)
            if (ids[x] > first_id && ids[x] <= last_id) visible_mask(x, y) = 255;
        }
        gt.push_back({.obj_id = instance.obj_id,
                      .R_m2c = T_camera_from_model.linear(),
                      .t_m2c_mm = T_camera_from_model.translation() * 1000.0});
        const std::array<int, 4> bbox_obj =
            visib_px > 0 ? full.bbox : std::array<int, 4>{-1, -1, -1, -1};
        const std::array<int, 4> bbox_visib = visible_box[static_cast<size_t>(gt_id)].Bop();
        gt_info.push_back({.bbox_obj = bbox_obj,
                           .bbox_visib = bbox_visib,
                           .px_count_all = full.px_count,
                           .px_count_valid = valid,
                           .px_count_visib = visib_px,
                           .visib_fract = full.px_count > 0 ? static_cast<double>(visib_px) /
                                                                  static_cast<double>(full.px_count)
                                                            : 0.0});
        files.push_back({core::StrCat(dir, "/mask/", BopMaskFileName(im, gt_id)),
                         core::EncodePng(full_mask, mask_png)});
        files.push_back({core::StrCat(dir, "/mask_visib/", BopMaskFileName(im, gt_id)),
                         core::EncodePng(visible_mask, mask_png)});
        ClearBox(full_mask, full.row_begin, full.row_end, full.col_begin, full.col_end);
        ClearBox(visible_mask, box.y0, box.y1 + 1, box.x0, box.x1 + 1);
      }
      const Eigen::Isometry3d& T_cw = T_camera_from_world;
      scene_camera[im] = {.K = intrinsics_.K(),
                          .depth_scale = o_.depth_scale_mm,
                          .R_w2c = T_cw.linear(),
                          .t_w2c_mm = T_cw.translation() * 1000.0};
    }
    files.push_back({dir + "/scene_camera.json", BopSceneCameraJson(scene_camera)});
    files.push_back({dir + "/scene_gt.json", BopSceneGtJson(scene_gt)});
    files.push_back({dir + "/scene_gt_info.json", BopSceneGtInfoJson(scene_gt_info)});
    return files;
  }

 private:
  // Objects, distractors, cameras and lights of scene `frame`, from Rng(seed, kSceneFrame, frame).
  SceneLayout Layout(int64_t frame) const {
    core::Rng rng =
        core::Rng::ForItem(seed_, core::RngStream::kSceneFrame, static_cast<uint64_t>(frame));
    SceneLayout layout;
    const int num_objects = static_cast<int>(rng.UniformInt(o_.objects_min, o_.objects_max));
    const int num_distractors =
        static_cast<int>(rng.UniformInt(o_.distractors_min, o_.distractors_max));
    std::vector<int> order(objects_.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    if (!o_.repeats) rng.Shuffle(order.begin(), order.end());

    std::vector<Instance> candidates;
    for (int i = 0; i < num_objects; ++i) {
      const int index =
          o_.repeats ? static_cast<int>(rng.UniformInt(static_cast<uint32_t>(objects_.size())))
                     : order[static_cast<size_t>(i)];
      Instance instance;
      instance.object = objects_[static_cast<size_t>(index)];
      instance.obj_id = index + 1;
      candidates.push_back(std::move(instance));
    }
    for (int i = 0; i < num_distractors; ++i) {
      Instance instance;
      instance.object = std::make_shared<const ZooObject>(
          MakeDistractor(rng, o_.distractor_size_min_m, o_.distractor_size_max_m));
      candidates.push_back(std::move(instance));
    }

    // Resting placement (footprint circles about each model origin never overlap, so the objects,
    // which all stand on the plane, cannot interpenetrate).
    struct Footprint {
      Vector2d centre;
      double radius;
    };
    std::vector<Footprint> placed;
    for (Instance& instance : candidates) {
      const ZooObject& object = *instance.object;
      size_t rest = 0;
      if (object.resting_rotations.size() > 1 && rng.Bernoulli(o_.lying_probability))
        rest = 1 + rng.UniformInt(static_cast<uint32_t>(object.resting_rotations.size() - 1));
      const Eigen::Matrix3d& R_rest = object.resting_rotations[rest];
      double min_z = std::numeric_limits<double>::max(), radius = 0.0;
      for (const auto& p : object.mesh.positions) {
        const Vector3d q = R_rest * p.cast<double>();
        min_z = std::min(min_z, q.z());
        radius = std::max(radius, q.head<2>().norm());
      }
      for (int c = 0; c < 3; ++c)
        instance.colour_scale[c] =
            static_cast<float>(1.0 + o_.colour_jitter * rng.Uniform(-1.0, 1.0));
      bool ok = false;
      for (int attempt = 0; attempt < kPlacementAttempts && !ok; ++attempt) {
        const double yaw = rng.Uniform(0.0, 2 * kPi);
        const double rho = o_.placement_radius_m * std::sqrt(rng.Uniform());
        const double phi = rng.Uniform(0.0, 2 * kPi);
        const Vector2d centre(rho * std::cos(phi), rho * std::sin(phi));
        ok = std::all_of(placed.begin(), placed.end(), [&](const Footprint& f) {
          return (f.centre - centre).norm() >= f.radius + radius + o_.min_gap_m;
        });
        if (!ok) continue;
        placed.push_back({centre, radius});
        instance.T_world_from_model.linear() =
            Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix() * R_rest;
        instance.T_world_from_model.translation() = Vector3d(centre.x(), centre.y(), -min_z);
        instance.bounding_radius_m = BoundingRadius(object.mesh);
        layout.instances.push_back(std::move(instance));
      }
    }

    layout.background_rgb = Vector3f(static_cast<float>(rng.Uniform(0.05, 0.9)),
                                     static_cast<float>(rng.Uniform(0.05, 0.9)),
                                     static_cast<float>(rng.Uniform(0.05, 0.9)));
    for (int v = 0; v < o_.views_per_scene; ++v) {
      View view;
      for (int attempt = 0; attempt < kCameraAttempts; ++attempt) {
        const double distance = rng.Uniform(o_.distance_min_m, o_.distance_max_m);
        const double elevation = rng.Uniform(o_.elevation_min_deg, o_.elevation_max_deg) * kDeg;
        const double azimuth = rng.Uniform(0.0, 2 * kPi);
        const double jr = o_.target_jitter_m * std::sqrt(rng.Uniform());
        const double jphi = rng.Uniform(0.0, 2 * kPi);
        const Vector3d target(jr * std::cos(jphi), jr * std::sin(jphi), 0.0);
        const Vector3d eye = target + distance * Vector3d(std::cos(elevation) * std::cos(azimuth),
                                                          std::cos(elevation) * std::sin(azimuth),
                                                          std::sin(elevation));
        view.camera = render::LookAt(intrinsics_, eye, target, Vector3d::UnitZ());
        // Every object's bounding sphere lies in front of the camera (so rasterising its
        // silhouette never meets a vertex behind the camera).
        const bool clear =
            std::all_of(layout.instances.begin(), layout.instances.end(), [&](const Instance& i) {
              const Vector3d c = view.camera.CameraFromWorld(i.T_world_from_model.translation());
              return c.z() > i.bounding_radius_m + kCameraClearance_m;
            });
        if (clear) break;
      }
      const double light_elevation = rng.Uniform(o_.light_elevation_min_deg, 90.0) * kDeg;
      const double light_azimuth = rng.Uniform(0.0, 2 * kPi);
      const Vector3d to_light_world(std::cos(light_elevation) * std::cos(light_azimuth),
                                    std::cos(light_elevation) * std::sin(light_azimuth),
                                    std::sin(light_elevation));
      view.light.direction_to_light_camera =
          view.camera.T_world_from_camera.linear().transpose() * to_light_world;
      view.light.ambient = rng.Uniform(o_.ambient_min, o_.ambient_max);
      layout.views.push_back(view);
    }
    return layout;
  }

  // One renderer per pool thread, created on first use (renderers hold the scene of the frame
  // their thread is generating).
  render::Renderer& ThreadRenderer() const {
    const auto index = static_cast<size_t>(core::ThreadPool::CurrentThreadIndex());
    std::lock_guard<std::mutex> lock(mutex_);
    if (renderers_.size() <= index) renderers_.resize(index + 1);
    if (renderers_[index] == nullptr) renderers_[index] = render::CreateRenderer(o_.backend);
    return *renderers_[index];
  }

  Options o_;
  uint64_t seed_;
  std::vector<std::shared_ptr<const ZooObject>> objects_;
  std::unique_ptr<render::Sensor> sensor_;
  core::PinholeIntrinsics intrinsics_;
  mutable std::mutex mutex_;
  mutable std::vector<std::unique_ptr<render::Renderer>> renderers_;
};

}  // namespace

std::unique_ptr<KindGenerator> CreateObjectRgbdGenerator(GeneratorConfig& config,
                                                         const GeneratorContext& context) {
  Options options = ReadOptions(config);
  const core::ConfigNode sensor_node = config.node().Child("sensor");
  std::unique_ptr<render::Sensor> sensor = render::CreateSensor(options.sensor_model, &sensor_node);
  const core::Json sensor_parameters = sensor->Parameters();
  for (const auto& [key, value] : sensor_parameters.items())
    config.Record(core::StrCat("sensor.", key), value);
  std::vector<std::shared_ptr<const ZooObject>> objects;
  for (size_t i = 0; i < options.object_names.size(); ++i) {
    objects.push_back(GetZooObject(options.object_names[i],
                                   config.Where(core::StrCat("objects.names[", i, "]"))));
  }
  // Starting the backend here makes a backend that cannot run fail before anything renders.
  std::unique_ptr<render::Renderer> renderer = render::CreateRenderer(options.backend);
  return std::make_unique<ObjectRgbdGenerator>(std::move(options), context.seed, std::move(objects),
                                               std::move(sensor), std::move(renderer));
}

}  // namespace posebench::scenes
