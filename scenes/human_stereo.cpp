#include "scenes/human_stereo.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "bodymodels/parts.h"
#include "core/error.h"
#include "core/json.h"
#include "core/png.h"
#include "core/rng.h"
#include "core/strings.h"
#include "render/sensors.h"
#include "scenes/human_dataset.h"
#include "scenes/human_scene.h"

namespace posebench::scenes {
namespace {

using bodymodels::BodyPart;

struct StereoSceneOptions {
  render::StereoOptions stereo;
  // texture.*: procedural clothing. A texture tile covers tile_m x tile_m of the body surface.
  int texture_size_px = 64;
  double texture_tile_m = 0.3;
  double stripe_probability = 0.4;
  double check_probability = 0.3;  // Otherwise plain cloth.
  double noise_amplitude = 0.35;   // Per-texel brightness noise (weave), relative.
  double long_sleeve_probability = 0.5;
  // background.*
  double wall_probability = 0.8;
  double wall_distance_min_m = 1.0;  // Behind the body's hip, along the viewing direction.
  double wall_distance_max_m = 6.0;
  double floor_tile_m = 1.0;
  // mask.*: the stereo foreground is every valid SGBM pixel whose 3D point lies in the body's
  // world bounding box grown by margin_m and higher than floor_margin_m above the floor.
  double mask_margin_m = 0.15;
  double mask_floor_margin_m = 0.05;
};

// Garments, indexed as the body's materials.
enum Garment : uint32_t { kSkin = 0, kTop, kSleeve, kBottom, kShoes, kNumGarments };

Garment GarmentOfPart(int part) {
  switch (static_cast<BodyPart>(part)) {
    case BodyPart::kLeftUpperHead:
    case BodyPart::kRightUpperHead:
    case BodyPart::kLeftLowerHead:
    case BodyPart::kRightLowerHead:
    case BodyPart::kNeck:
    case BodyPart::kLeftHand:
    case BodyPart::kRightHand:
      return kSkin;
    case BodyPart::kLeftLowerArm:
    case BodyPart::kRightLowerArm:
    case BodyPart::kLeftWrist:
    case BodyPart::kRightWrist:
      return kSleeve;  // Skin or the top's cloth, per frame.
    case BodyPart::kLeftUpperLeg:
    case BodyPart::kRightUpperLeg:
    case BodyPart::kLeftLowerLeg:
    case BodyPart::kRightLowerLeg:
    case BodyPart::kLeftKnee:
    case BodyPart::kRightKnee:
      return kBottom;
    case BodyPart::kLeftAnkle:
    case BodyPart::kRightAnkle:
    case BodyPart::kLeftFoot:
    case BodyPart::kRightFoot:
      return kShoes;
    default:
      return kTop;
  }
}

Eigen::Vector3f RandomColour(core::Rng& rng, float lo, float hi) {
  return Eigen::Vector3f(static_cast<float>(rng.Uniform(lo, hi)),
                         static_cast<float>(rng.Uniform(lo, hi)),
                         static_cast<float>(rng.Uniform(lo, hi)));
}

// A procedural cloth tile: plain, stripes or checks of two colours, times per-texel noise.
std::shared_ptr<const core::Image<uint8_t>> ClothTexture(core::Rng& rng,
                                                         const Eigen::Vector3f& colour,
                                                         const StereoSceneOptions& o) {
  const int n = o.texture_size_px;
  const Eigen::Vector3f second = RandomColour(rng, 0.05f, 0.95f);
  const double kind = rng.Uniform();
  const int periods = static_cast<int>(rng.UniformInt(int64_t{2}, int64_t{6}));
  const bool vertical = rng.Bernoulli(0.3);
  auto image = std::make_shared<core::Image<uint8_t>>(n, n, 3);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const int band_x = x * periods * 2 / n;
      const int band_y = y * periods * 2 / n;
      double t = 0.0;
      if (kind < o.stripe_probability) {
        t = ((vertical ? band_x : band_y) % 2 == 0) ? 0.0 : 1.0;
      } else if (kind < o.stripe_probability + o.check_probability) {
        t = ((band_x + band_y) % 2 == 0) ? 0.0 : 1.0;
      }
      const double noise = 1.0 + o.noise_amplitude * (rng.Uniform() - 0.5) * 2.0;
      for (int c = 0; c < 3; ++c) {
        const double v = ((1.0 - t) * colour[c] + t * second[c]) * noise;
        (*image)(x, y, c) = static_cast<uint8_t>(std::lround(255.0 * std::clamp(v, 0.0, 1.0)));
      }
    }
  }
  return image;
}

// Floor or wall texture: tiles or blotches with strong per-texel noise, so SGBM finds matches.
std::shared_ptr<const core::Image<uint8_t>> BackgroundTexture(core::Rng& rng, int n) {
  const Eigen::Vector3f a = RandomColour(rng, 0.2f, 0.9f);
  const Eigen::Vector3f b = RandomColour(rng, 0.2f, 0.9f);
  const int tiles = static_cast<int>(rng.UniformInt(int64_t{1}, int64_t{4}));
  auto image = std::make_shared<core::Image<uint8_t>>(n, n, 3);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const bool grout = (x * tiles) % n < 2 || (y * tiles) % n < 2;
      const double t = ((x * tiles / n + y * tiles / n) % 2 == 0) ? 0.0 : 1.0;
      const double noise = 0.6 + 0.8 * rng.Uniform();
      for (int c = 0; c < 3; ++c) {
        const double v = grout ? 0.15 : ((1.0 - t) * a[c] + t * b[c]) * noise;
        (*image)(x, y, c) = static_cast<uint8_t>(std::lround(255.0 * std::clamp(v, 0.0, 1.0)));
      }
    }
  }
  return image;
}

class HumanStereoGenerator final : public KindGenerator {
 public:
  HumanStereoGenerator(const HumanSceneOptions& options, const StereoSceneOptions& stereo,
                       uint64_t seed)
      : scene_(options, seed), o_(stereo), sensor_(render::MakeStereoSensor(stereo.stereo)) {
    const core::TriangleMesh& rest = scene_.base().rest_mesh;
    const std::vector<int32_t> parts = bodymodels::LabelBodyParts(rest, scene_.base().rig);
    for (const auto& p : rest.positions) {
      body_uvs_.emplace_back(static_cast<float>((p.x() + p.z()) / o_.texture_tile_m),
                             static_cast<float>(p.y() / o_.texture_tile_m));
    }
    for (const auto& t : rest.triangles) triangle_garments_.push_back(GarmentOfPart(parts[t[0]]));
  }

  std::vector<OutputFile> DatasetFiles() const override {
    core::Json j = scene_.DatasetJson("human_stereo");
    j["sensor"] = sensor_->name();
    j["sensor_parameters"] = sensor_->Parameters();
    j["baseline_m"] = o_.stereo.baseline_m;
    j["gt_depth_file"] = true;
    return {{std::string(kHumanDatasetJson), j.dump(2) + "\n"}};
  }

  std::vector<OutputFile> GenerateFrame(int64_t frame) const override {
    const HumanFrameDraw draw = scene_.Draw(frame);
    const std::vector<core::TriangleMesh> meshes = Meshes(frame, draw);
    HumanScene::ThreadRenderer& slot = scene_.RendererForThisThread(/*set_scene=*/false);
    std::unique_lock lock(slot.mutex);
    render::Renderer& renderer = *slot.renderer;
    renderer.SetScene(meshes);
    renderer.Render(draw.camera, scene_.LabelRequest(), slot.gbuffer);
    const HumanLabels labels = scene_.Label(draw, slot.gbuffer);
    render::SensorFrame s =
        sensor_->Capture(renderer, draw.camera, scene_.seed(), static_cast<uint64_t>(frame));
    lock.unlock();

    const core::Image<uint8_t> mask = StereoMask(draw, s.depth_m);
    core::Json json = scene_.FrameJson(frame, draw, labels);
    json["baseline_m"] = o_.stereo.baseline_m;
    json["wall"] = meshes.size() > scene_.first_box_mesh() + draw.boxes.size();

    std::vector<OutputFile> files;
    files.push_back({HumanFramePath(frame, "left.png"), scene_.EncodePng8(s.left_rgb)});
    files.push_back({HumanFramePath(frame, "right.png"), scene_.EncodePng8(s.right_rgb)});
    files.push_back(
        {HumanFramePath(frame, "disparity.exr"), scene_.EncodeFloatExr(s.disparity_px, "Y")});
    files.push_back({HumanFramePath(frame, "gt_disparity.exr"),
                     scene_.EncodeFloatExr(s.true_disparity_px, "Y")});
    files.push_back({HumanFramePath(frame, "depth.exr"), scene_.EncodeFloatExr(s.depth_m, "Y")});
    files.push_back({HumanFramePath(frame, "depth.png"), scene_.EncodeDepthPngMm(s.depth_m)});
    files.push_back(
        {HumanFramePath(frame, "gt_depth.exr"), scene_.EncodeFloatExr(labels.gt_depth_m, "Y")});
    files.push_back({HumanFramePath(frame, "mask.png"), scene_.EncodeLabelPng(mask)});
    files.push_back({HumanFramePath(frame, "gt_mask.png"), scene_.EncodeLabelPng(labels.mask)});
    files.push_back({HumanFramePath(frame, "parts.png"), scene_.EncodeLabelPng(labels.parts)});
    if (scene_.options().correspondences) {
      files.push_back(
          {HumanFramePath(frame, "correspondences.exr"), scene_.EncodeCorrespondenceExr(labels)});
    }
    files.push_back({HumanFramePath(frame, "frame.json"), json.dump(1) + "\n"});
    return files;
  }

 private:
  // The frame's scene: the body in its clothes, the textured floor, a wall behind the body (with
  // wall_probability) and the clutter boxes that are present.
  std::vector<core::TriangleMesh> Meshes(int64_t frame, const HumanFrameDraw& draw) const {
    core::Rng rng =
        core::Rng::ForItem(scene_.seed(), core::RngStream::kTexture, static_cast<uint64_t>(frame));
    std::vector<core::TriangleMesh> meshes = scene_.SceneMeshes();
    // Body: garments as materials, UVs from the rest pose.
    core::TriangleMesh& body = meshes[0];
    body.positions = draw.vertices_world;
    body.uvs = body_uvs_;
    const double tone = rng.Uniform();
    const Eigen::Vector3f skin = (1.0 - tone) * Eigen::Vector3f(0.95f, 0.80f, 0.68f) +
                                 tone * Eigen::Vector3f(0.36f, 0.24f, 0.16f);
    const bool long_sleeves = rng.Bernoulli(o_.long_sleeve_probability);
    body.materials.resize(kNumGarments);
    body.materials[kSkin].name = "skin";
    body.materials[kSkin].diffuse_rgb = Eigen::Vector3f::Ones();
    StereoSceneOptions skin_options;  // Skin: plain, fine grain.
    skin_options.texture_size_px = 16;
    skin_options.stripe_probability = 0.0;
    skin_options.check_probability = 0.0;
    skin_options.noise_amplitude = 0.12;
    body.materials[kSkin].diffuse_texture = ClothTexture(rng, skin, skin_options);
    const char* names[] = {"skin", "top", "sleeve", "bottom", "shoes"};
    for (uint32_t g = kTop; g < kNumGarments; ++g) {
      body.materials[g].name = names[g];
      body.materials[g].diffuse_rgb = Eigen::Vector3f::Ones();
      body.materials[g].diffuse_texture = ClothTexture(rng, RandomColour(rng, 0.05f, 0.95f), o_);
    }
    body.materials[kSleeve] = long_sleeves ? body.materials[kTop] : body.materials[kSkin];
    body.materials[kSleeve].name = "sleeve";
    body.triangle_materials = triangle_garments_;

    const size_t box_begin = scene_.first_box_mesh();
    if (scene_.options().floor) {
      core::TriangleMesh& floor = meshes[1];
      for (auto& uv : floor.uvs) uv /= static_cast<float>(o_.floor_tile_m);
      floor.materials.resize(1);
      floor.materials[0].diffuse_rgb = Eigen::Vector3f::Ones();
      floor.materials[0].diffuse_texture = BackgroundTexture(rng, 128);
    }
    // Boxes: the present ones, each a plain random colour with noise.
    std::vector<core::TriangleMesh> boxes;
    for (size_t b = 0; b < draw.boxes.size(); ++b) {
      core::TriangleMesh box = std::move(meshes[box_begin + b]);
      box.positions = scene_.BoxPositions(draw, static_cast<int>(b));
      box.uvs.clear();
      for (const auto& p : box.positions) box.uvs.emplace_back(p.x() + p.z(), p.y() + p.z());
      box.materials.resize(1);
      box.materials[0].diffuse_rgb = Eigen::Vector3f::Ones();
      box.materials[0].diffuse_texture = BackgroundTexture(rng, 32);
      boxes.push_back(std::move(box));
    }
    meshes.resize(box_begin);
    for (auto& box : boxes) meshes.push_back(std::move(box));
    // Wall: a vertical quad facing the camera, behind the hip.
    const double wall_distance = rng.Uniform(o_.wall_distance_min_m, o_.wall_distance_max_m);
    if (rng.Bernoulli(o_.wall_probability)) {
      const Eigen::Vector3d hip =
          draw.joints_world[bodymodels::Index(bodymodels::Joint::kHipCenter)];
      const Eigen::Vector3d eye = draw.camera.T_world_from_camera.translation();
      Eigen::Vector3d along(hip.x() - eye.x(), 0.0, hip.z() - eye.z());
      along.normalize();
      const Eigen::Vector3d centre = hip + wall_distance * along;
      const Eigen::Vector3d side = along.cross(Eigen::Vector3d::UnitY()).normalized();
      const double half = 40.0;
      const double top = 30.0;
      core::TriangleMesh wall;
      const Eigen::Vector3d c0(centre.x(), 0.0, centre.z());
      wall.positions = {(c0 - half * side).cast<float>(), (c0 + half * side).cast<float>(),
                        (c0 + half * side + top * Eigen::Vector3d::UnitY()).cast<float>(),
                        (c0 - half * side + top * Eigen::Vector3d::UnitY()).cast<float>()};
      wall.uvs = {
          {static_cast<float>(-half / o_.floor_tile_m), 0.0f},
          {static_cast<float>(half / o_.floor_tile_m), 0.0f},
          {static_cast<float>(half / o_.floor_tile_m), static_cast<float>(top / o_.floor_tile_m)},
          {static_cast<float>(-half / o_.floor_tile_m), static_cast<float>(top / o_.floor_tile_m)}};
      wall.triangles = {{0, 1, 2}, {0, 2, 3}};
      wall.materials.resize(1);
      wall.materials[0].diffuse_rgb = Eigen::Vector3f::Ones();
      wall.materials[0].diffuse_texture = BackgroundTexture(rng, 128);
      meshes.push_back(std::move(wall));
    }
    return meshes;
  }

  // Foreground from the stereo depth (stereo paper §3.1's Omega): valid SGBM pixels whose 3D point
  // lies inside the body's world bounding box grown by mask_margin_m and above the floor band.
  core::Image<uint8_t> StereoMask(const HumanFrameDraw& draw,
                                  const core::Image<float>& depth_m) const {
    Eigen::AlignedBox3d box;
    for (const auto& p : draw.vertices_world) box.extend(p.cast<double>());
    box.min().array() -= o_.mask_margin_m;
    box.max().array() += o_.mask_margin_m;
    const core::PinholeIntrinsics& k = draw.camera.intrinsics;
    core::Image<uint8_t> mask(k.width, k.height, 1, 0);
    for (int y = 0; y < k.height; ++y) {
      for (int x = 0; x < k.width; ++x) {
        const float z = depth_m(x, y);
        if (!(z > 0.0f)) continue;
        const Eigen::Vector3d p =
            draw.camera.WorldFromCamera(k.Unproject(Eigen::Vector2d(x, y), z));
        if (box.contains(p) && p.y() > o_.mask_floor_margin_m) mask(x, y) = 255;
      }
    }
    return mask;
  }

  HumanScene scene_;
  StereoSceneOptions o_;
  std::unique_ptr<render::Sensor> sensor_;
  std::vector<Eigen::Vector2f> body_uvs_;
  std::vector<uint32_t> triangle_garments_;
};

}  // namespace

std::unique_ptr<KindGenerator> CreateHumanStereoGenerator(GeneratorConfig& config,
                                                          const GeneratorContext& context) {
  HumanSceneOptions defaults;  // Stereo reaches further than a Kinect: 2 to 10 m.
  defaults.distance_min_m = 2.0;
  defaults.distance_max_m = 10.0;
  defaults.height_min_m = 1.0;
  defaults.height_max_m = 2.0;
  defaults.clutter_max_boxes = 2;
  defaults.correspondences = false;
  const HumanSceneOptions scene = ReadHumanSceneOptions(config, defaults);
  StereoSceneOptions o;
  render::StereoOptions& s = o.stereo;
  s.baseline_m = config.GetInRange("stereo.baseline_m", s.baseline_m, 0.01, 5.0);
  s.num_disparities = config.GetInRange("stereo.num_disparities", 64, 16, 1024);
  if (s.num_disparities % 16 != 0) {
    throw core::Error::BadInput(config.Where("stereo.num_disparities"),
                                core::StrCat("must be a multiple of 16, got ", s.num_disparities));
  }
  s.min_disparity = config.GetInRange("stereo.min_disparity", 0, 0, 256);
  s.block_size = config.GetInRange("stereo.block_size", 5, 1, 31);
  if (s.block_size % 2 == 0)
    throw core::Error::BadInput(config.Where("stereo.block_size"), "must be odd");
  s.uniqueness_ratio = config.GetInRange("stereo.uniqueness_ratio", 10, 0, 100);
  s.speckle_window_size = config.GetInRange("stereo.speckle_window_size", 100, 0, 10000);
  s.speckle_range = config.GetInRange("stereo.speckle_range", 2, 0, 64);
  s.disp12_max_diff = config.GetInRange("stereo.disp12_max_diff", 1, -1, 64);
  s.three_way = config.Get("stereo.three_way", true);
  s.vertex_noise_albedo = false;  // The clothing and background carry their own texture.
  s.mask_background = config.Get("stereo.mask_background", true);
  // The body's nearest point is about 0.5 m nearer than the hip: its disparity must be searchable.
  const core::PinholeIntrinsics k = core::PinholeIntrinsics::FromHorizontalFov(
      scene.width, scene.height, scene.horizontal_fov_deg);
  const double needed = k.fx * s.baseline_m / (scene.distance_min_m - 0.5);
  if (needed > s.min_disparity + s.num_disparities) {
    throw core::Error::BadInput(
        config.Where("stereo.num_disparities"),
        core::StrCat("the body at camera.distance_min_m needs disparities up to ",
                     static_cast<int>(std::ceil(needed)),
                     " px; min_disparity + num_disparities is ",
                     s.min_disparity + s.num_disparities));
  }
  o.texture_size_px = config.GetInRange("texture.size_px", o.texture_size_px, 4, 1024);
  o.texture_tile_m = config.GetInRange("texture.tile_m", o.texture_tile_m, 0.01, 10.0);
  o.stripe_probability =
      config.GetInRange("texture.stripe_probability", o.stripe_probability, 0.0, 1.0);
  o.check_probability =
      config.GetInRange("texture.check_probability", o.check_probability, 0.0, 1.0);
  if (o.stripe_probability + o.check_probability > 1.0) {
    throw core::Error::BadInput(config.Where("texture.check_probability"),
                                "stripe_probability + check_probability must be <= 1");
  }
  o.noise_amplitude = config.GetInRange("texture.noise_amplitude", o.noise_amplitude, 0.0, 1.0);
  o.long_sleeve_probability =
      config.GetInRange("texture.long_sleeve_probability", o.long_sleeve_probability, 0.0, 1.0);
  o.wall_probability =
      config.GetInRange("background.wall_probability", o.wall_probability, 0.0, 1.0);
  o.wall_distance_min_m =
      config.GetInRange("background.wall_distance_min_m", o.wall_distance_min_m, 0.5, 100.0);
  o.wall_distance_max_m =
      config.GetInRange("background.wall_distance_max_m", o.wall_distance_max_m, 0.5, 100.0);
  if (o.wall_distance_min_m > o.wall_distance_max_m) {
    throw core::Error::BadInput(config.Where("background.wall_distance_max_m"),
                                "must be >= background.wall_distance_min_m");
  }
  o.floor_tile_m = config.GetInRange("background.floor_tile_m", o.floor_tile_m, 0.01, 100.0);
  o.mask_margin_m = config.GetInRange("mask.margin_m", o.mask_margin_m, 0.0, 2.0);
  o.mask_floor_margin_m = config.GetInRange("mask.floor_margin_m", o.mask_floor_margin_m, 0.0, 1.0);
  config.RejectUnknownKeys();
  return std::make_unique<HumanStereoGenerator>(scene, o, context.seed);
}

}  // namespace posebench::scenes
