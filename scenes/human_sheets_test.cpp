// Contact sheets of the human dataset kinds for docs/datasets.md, drawn with posebench's own code
// from datasets generated with the quick configs. Disabled by default (it loads the MakeHuman body
// and writes into the source tree); regenerate with
//
//   build/release/bin/posebench_scenes_tests --gtest_also_run_disabled_tests
//       --gtest_filter='HumanSheets.*'
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "bodymodels/body_model.h"
#include "bodymodels/lbs.h"
#include "bodymodels/procedural_poses.h"
#include "bodymodels/spheres.h"
#include "core/json.h"
#include "core/png.h"
#include "core/temp_dir.h"
#include "render/renderer.h"
#include "render/visualize.h"
#include "scenes/generators.h"
#include "scenes/human_dataset.h"

namespace posebench::scenes {
namespace {

namespace fs = std::filesystem;

constexpr int kFrames = 8;
constexpr int kScale = 2;  // Tiles are the frames downsampled by this factor.

// Averages kScale x kScale blocks of an 8-bit RGB image.
core::Image<uint8_t> Shrink(const core::Image<uint8_t>& rgb) {
  core::Image<uint8_t> out(rgb.width() / kScale, rgb.height() / kScale, 3);
  for (int y = 0; y < out.height(); ++y) {
    for (int x = 0; x < out.width(); ++x) {
      for (int c = 0; c < 3; ++c) {
        int sum = 0;
        for (int dy = 0; dy < kScale; ++dy) {
          for (int dx = 0; dx < kScale; ++dx) sum += rgb(kScale * x + dx, kScale * y + dy, c);
        }
        out(x, y, c) = static_cast<uint8_t>(sum / (kScale * kScale));
      }
    }
  }
  return out;
}

Eigen::Vector3f Hsv(float h, float s, float v) {
  const float i = std::floor(h * 6.0f);
  const float f = h * 6.0f - i;
  const float p = v * (1 - s), q = v * (1 - f * s), t = v * (1 - (1 - f) * s);
  switch (static_cast<int>(i) % 6) {
    case 0:
      return {v, t, p};
    case 1:
      return {q, v, p};
    case 2:
      return {p, v, t};
    case 3:
      return {p, q, v};
    case 4:
      return {t, p, v};
    default:
      return {v, p, q};
  }
}

core::Image<uint8_t> ColourParts(const core::Image<uint8_t>& parts) {
  core::Image<uint8_t> rgb(parts.width(), parts.height(), 3, 0);
  for (int y = 0; y < parts.height(); ++y) {
    for (int x = 0; x < parts.width(); ++x) {
      const int p = parts(x, y);
      if (p == kBackgroundPart) continue;
      const float hue = std::fmod(static_cast<float>(p) * 0.61803f, 1.0f);
      const Eigen::Vector3f c = Hsv(hue, p % 2 == 0 ? 0.9f : 0.55f, p % 3 == 0 ? 0.75f : 1.0f);
      for (int k = 0; k < 3; ++k) rgb(x, y, k) = static_cast<uint8_t>(255.0f * c[k]);
    }
  }
  return rgb;
}

// Canonical xyz mapped to RGB over the rest body's extent (x +-0.9 m, y 0..1.8 m, z +-0.3 m).
core::Image<uint8_t> ColourCorrespondences(const core::Image<float>& xyz,
                                           const core::Image<uint8_t>& mask) {
  core::Image<uint8_t> rgb(xyz.width(), xyz.height(), 3, 0);
  const float lo[3] = {-0.9f, 0.0f, -0.3f}, hi[3] = {0.9f, 1.8f, 0.3f};
  for (int y = 0; y < xyz.height(); ++y) {
    for (int x = 0; x < xyz.width(); ++x) {
      if (!mask(x, y)) continue;
      for (int k = 0; k < 3; ++k) {
        const float t = std::clamp((xyz(x, y, k) - lo[k]) / (hi[k] - lo[k]), 0.0f, 1.0f);
        rgb(x, y, k) = static_cast<uint8_t>(40 + 215 * t);
      }
    }
  }
  return rgb;
}

// A 5 x 5 square of `colour` centred on pixel (u, v), clipped to the image.
void DrawSquare(core::Image<uint8_t>& rgb, int u, int v, const uint8_t colour[3]) {
  for (int dy = -2; dy <= 2; ++dy) {
    for (int dx = -2; dx <= 2; ++dx) {
      if (!rgb.view().Contains(u + dx, v + dy)) continue;
      for (int c = 0; c < 3; ++c) rgb(u + dx, v + dy, c) = colour[c];
    }
  }
}

// Marks joints on an RGB image: green squares when visible, red when not.
void DrawJoints(core::Image<uint8_t>& rgb, const HumanFrame& f) {
  for (size_t j = 0; j < f.joints_px.size(); ++j) {
    const uint8_t colour[3] = {static_cast<uint8_t>(f.joint_visible[j] ? 0 : 255),
                               static_cast<uint8_t>(f.joint_visible[j] ? 255 : 0), 0};
    DrawSquare(rgb, static_cast<int>(std::lround(f.joints_px[j].x())),
               static_cast<int>(std::lround(f.joints_px[j].y())), colour);
  }
}

// Stereo mask (white) against the true silhouette: both = white, stereo only = magenta, GT only
// = dark green.
core::Image<uint8_t> CompareMasks(const HumanFrame& f) {
  core::Image<uint8_t> rgb(f.mask.width(), f.mask.height(), 3, 0);
  for (int y = 0; y < rgb.height(); ++y) {
    for (int x = 0; x < rgb.width(); ++x) {
      const bool s = f.mask(x, y), g = f.gt_mask(x, y);
      const uint8_t c[3] = {static_cast<uint8_t>(s ? 255 : 0),
                            static_cast<uint8_t>(s && g ? 255 : (g ? 110 : 0)),
                            static_cast<uint8_t>(s ? 255 : 0)};
      for (int k = 0; k < 3; ++k) rgb(x, y, k) = c[k];
    }
  }
  return rgb;
}

core::Image<uint8_t> ColourDisparity(const core::Image<float>& disparity, double max_px) {
  // Turbo over disparity: near (large disparity) red, like depth's colouring.
  core::Image<float> inverse(disparity.width(), disparity.height());
  for (size_t i = 0; i < disparity.size(); ++i)
    inverse.data()[i] =
        disparity.data()[i] > 0 ? static_cast<float>(max_px) / disparity.data()[i] : 0;
  return render::ColourizeDepth(inverse, 1.0, 8.0);
}

void WriteSheet(const std::vector<std::vector<core::Image<uint8_t>>>& rows, const fs::path& out) {
  const int tw = rows[0][0].width(), th = rows[0][0].height(), gap = 2;
  const int cols = static_cast<int>(rows[0].size());
  core::Image<uint8_t> sheet(cols * (tw + gap) - gap,
                             static_cast<int>(rows.size()) * (th + gap) - gap, 3, 255);
  for (size_t r = 0; r < rows.size(); ++r) {
    for (int c = 0; c < cols; ++c) {
      const core::Image<uint8_t>& tile = rows[r][static_cast<size_t>(c)];
      for (int y = 0; y < th; ++y) {
        for (int x = 0; x < tw; ++x) {
          for (int k = 0; k < 3; ++k)
            sheet(c * (tw + gap) + x, static_cast<int>(r) * (th + gap) + y, k) = tile(x, y, k);
        }
      }
    }
  }
  fs::create_directories(out.parent_path());
  core::WritePng(out, sheet.view(), {.compression_level = 9});
}

HumanDataset Generate(const std::string& kind, const core::ScopedTempDir& dir) {
  const fs::path config =
      fs::path(POSEBENCH_SOURCE_DIR) / "scenes/configs" / (kind + "_quick.yaml");
  const LoadedGenerator loaded = LoadGenerator(config, kFrames);
  GenerateOptions options;
  options.frames = kFrames;
  options.progress.mode = core::ProgressMode::kSilent;
  GenerateDataset(*loaded.generator, dir / kind, options);
  return HumanDataset::Open(dir / kind);
}

const fs::path kOut = fs::path(POSEBENCH_SOURCE_DIR) / "docs/images/datasets";

TEST(HumanSheets, DISABLED_WriteHumanDepthSheet) {
  core::ScopedTempDir dir;
  const HumanDataset data = Generate("human_depth", dir);
  std::vector<std::vector<core::Image<uint8_t>>> rows;
  for (int64_t k = 0; k < kFrames; ++k) {
    HumanFrameBuffers all;
    all.correspondences = true;
    const HumanFrame f = data.Read(k, all);
    core::Image<uint8_t> joints = render::ColourizeDepth(f.depth_m, 0.5, 8.0);
    DrawJoints(joints, f);
    std::vector<core::Image<uint8_t>> row;
    row.push_back(Shrink(render::ColourizeDepth(f.depth_m, 0.5, 8.0)));
    row.push_back(Shrink(ColourParts(f.parts)));
    row.push_back(Shrink(ColourCorrespondences(f.correspondence, f.mask)));
    row.push_back(Shrink(joints));
    rows.push_back(std::move(row));
  }
  WriteSheet(rows, kOut / "human_depth.png");
}

TEST(HumanSheets, DISABLED_WriteHumanStereoSheet) {
  core::ScopedTempDir dir;
  const HumanDataset data = Generate("human_stereo", dir);
  std::vector<std::vector<core::Image<uint8_t>>> rows;
  for (int64_t k = 0; k < kFrames; ++k) {
    HumanFrameBuffers all;
    all.stereo = true;
    const HumanFrame f = data.Read(k, all);
    core::Image<uint8_t> left = f.left_rgb.Clone();
    DrawJoints(left, f);
    std::vector<core::Image<uint8_t>> row;
    row.push_back(Shrink(left));
    row.push_back(Shrink(f.right_rgb));
    row.push_back(Shrink(ColourDisparity(f.disparity_px, 64.0)));
    row.push_back(Shrink(ColourDisparity(f.gt_disparity_px, 64.0)));
    row.push_back(Shrink(CompareMasks(f)));
    rows.push_back(std::move(row));
  }
  WriteSheet(rows, kOut / "human_stereo.png");
}

// Draws the segment a-b (pixels) on an RGB image, a dot every half pixel of its length.
void DrawLine(core::Image<uint8_t>& rgb, Eigen::Vector2d a, Eigen::Vector2d b,
              const uint8_t colour[3]) {
  const int steps = std::max(1, static_cast<int>(2.0 * (b - a).norm()));
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(i) / steps);
    const int u = static_cast<int>(std::lround(p.x())), v = static_cast<int>(std::lround(p.y()));
    if (!rgb.view().Contains(u, v)) continue;
    for (int c = 0; c < 3; ++c) rgb(u, v, c) = colour[c];
  }
}

// skeleton_pairs: two frames of each of the quick config's four sequences, each the rendered body
// depth (grey, near = light) with the ground-truth skeleton (green) and the simulator's estimate
// (red) projected into it; occluded joints' estimates (rule 1 of docs/datasets.md) get a yellow
// square.
TEST(HumanSheets, DISABLED_WriteSkeletonPairsSheet) {
  core::ScopedTempDir dir;
  const fs::path config =
      fs::path(POSEBENCH_SOURCE_DIR) / "scenes/configs/skeleton_pairs_quick.yaml";
  const LoadedGenerator loaded = LoadGenerator(config, 48);
  GenerateOptions options;
  options.frames = 48;
  options.progress.mode = core::ProgressMode::kSilent;
  GenerateDataset(*loaded.generator, dir / "pairs", options);
  const core::Json header = core::ReadJsonFile(dir / "pairs/skeleton_pairs.json");
  const std::vector<int> parents = header.at("joint_parents").get<std::vector<int>>();
  std::vector<std::vector<core::Image<uint8_t>>> rows(2);
  for (int k = 0; k < 8; ++k) {
    const int frame = 6 * k;
    const std::string stem = (dir / "pairs/frames").string() + "/" +
                             std::string(6 - std::to_string(frame).size(), '0') +
                             std::to_string(frame);
    const core::Json f = core::ReadJsonFile(stem + ".json");
    const core::Image<uint16_t> depth_mm = core::ReadPng16(stem + "_depth.png");
    core::Image<float> depth_m(depth_mm.width(), depth_mm.height());
    for (size_t i = 0; i < depth_mm.size(); ++i) depth_m.data()[i] = 1e-3f * depth_mm.data()[i];
    // Grey depth (near = light), drawn at kZoom x the image size so the skeletons are legible.
    constexpr int kZoom = 2;
    core::Image<uint8_t> tile(kZoom * depth_m.width(), kZoom * depth_m.height(), 3, 0);
    for (int y = 0; y < tile.height(); ++y)
      for (int x = 0; x < tile.width(); ++x) {
        const float z = depth_m(x / kZoom, y / kZoom);
        const auto grey =
            static_cast<uint8_t>(z > 0 ? 60 + 150 * std::clamp((6.0f - z) / 5.0f, 0.0f, 1.0f) : 0);
        for (int c = 0; c < 3; ++c) tile(x, y, c) = grey;
      }
    const std::vector<double> K = f.at("camera").at("K").get<std::vector<double>>();
    auto project = [&](const core::Json& p) {
      const double x = p[0].get<double>(), y = p[1].get<double>(), z = p[2].get<double>();
      return Eigen::Vector2d(kZoom * (K[0] * x / z + K[2] + 0.5) - 0.5,
                             kZoom * (K[4] * y / z + K[5] + 0.5) - 0.5);
    };
    const uint8_t green[3] = {0, 255, 0}, red[3] = {255, 40, 40}, yellow[3] = {255, 255, 0};
    for (const auto& [key, colour] :
         {std::pair{"gt_camera_m", green}, std::pair{"estimate_camera_m", red}}) {
      const core::Json& joints = f.at(key);
      for (size_t j = 0; j < parents.size(); ++j) {
        if (parents[j] < 0) continue;
        DrawLine(tile, project(joints[j]), project(joints[static_cast<size_t>(parents[j])]),
                 colour);
      }
    }
    for (size_t j = 0; j < parents.size(); ++j) {
      if (!f.at("occluded")[j].get<bool>()) continue;
      const Eigen::Vector2d p = project(f.at("estimate_camera_m")[j]);
      DrawSquare(tile, static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())),
                 yellow);
    }
    rows[static_cast<size_t>(k / 4)].push_back(std::move(tile));
  }
  WriteSheet(rows, kOut / "skeleton_pairs.png");
}

// Procedural poses (bodymodels/procedural_poses.h) for docs/bodymodels_motion.md: the first 16 of
// seed 1 on the MakeHuman body, feet on the floor, seen from 30 degrees left of the front; depth
// in grey, near = light, stretched over each body's own depth range.
TEST(HumanSheets, DISABLED_WriteProceduralPosesSheet) {
  const bodymodels::BodyModel body = bodymodels::LoadMakeHumanBody();
  bodymodels::ProceduralPoseOptions options;
  options.seed = 1;
  options.num_poses = 16;
  options.leg_spheres = bodymodels::LegIntersectionSpheres(body.rest_mesh, body.rig);
  const auto poses =
      bodymodels::SampleProceduralPoses(body.rig, bodymodels::AnatomicalJointLimits(), options);
  auto renderer = render::CreateRenderer("embree");
  renderer->SetScene(std::vector<core::TriangleMesh>{body.rest_mesh});
  core::Camera camera;
  camera.intrinsics = core::PinholeIntrinsics::FromHorizontalFov(240, 320, 45.0);
  const double yaw = 30.0 * std::numbers::pi / 180.0;
  const Eigen::Vector3d position(2.7 * std::sin(yaw), 1.0, 2.7 * std::cos(yaw));
  const Eigen::Vector3d z = (Eigen::Vector3d(0.0, 1.0, 0.0) - position).normalized();
  const Eigen::Vector3d right = z.cross(Eigen::Vector3d::UnitY()).normalized();
  camera.T_world_from_camera.linear().col(0) = right;
  camera.T_world_from_camera.linear().col(1) = z.cross(right);
  camera.T_world_from_camera.linear().col(2) = z;
  camera.T_world_from_camera.translation() = position;
  render::RenderRequest request;
  request.buffers.triangle_id = false;
  std::vector<std::vector<core::Image<uint8_t>>> rows(4);
  for (size_t k = 0; k < poses.size(); ++k) {
    std::vector<Eigen::Vector3f> v =
        bodymodels::PoseVertices(body.rest_mesh.positions, body.rig, poses[k].theta);
    const Eigen::Vector3f hip = bodymodels::PoseJoints(body.rig, poses[k].theta)[0].cast<float>();
    float min_y = std::numeric_limits<float>::max();
    for (const auto& p : v) min_y = std::min(min_y, p.y());
    for (auto& p : v) p -= Eigen::Vector3f(hip.x(), min_y, hip.z());
    renderer->UpdatePositions(0, v);
    render::GBuffer g;
    renderer->Render(camera, request, g);
    float near = std::numeric_limits<float>::max(), far = 0.0f;
    for (size_t i = 0; i < g.depth_m.size(); ++i) {
      const float d = g.depth_m.data()[i];
      if (d <= 0.0f) continue;
      near = std::min(near, d);
      far = std::max(far, d);
    }
    core::Image<uint8_t> tile(g.depth_m.width(), g.depth_m.height(), 3, 0);
    for (int y = 0; y < tile.height(); ++y)
      for (int x = 0; x < tile.width(); ++x) {
        const float d = g.depth_m(x, y);
        const float t = far > near ? (far - d) / (far - near) : 1.0f;
        const auto grey = static_cast<uint8_t>(d > 0 ? 70 + 185 * std::clamp(t, 0.0f, 1.0f) : 0);
        for (int c = 0; c < 3; ++c) tile(x, y, c) = grey;
      }
    rows[k / 4].push_back(std::move(tile));
  }
  WriteSheet(rows, fs::path(POSEBENCH_SOURCE_DIR) / "docs/images/procedural_poses.png");
}

}  // namespace
}  // namespace posebench::scenes
