#include "scenes/object_rgbd.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/file.h"
#include "core/json.h"
#include "core/png.h"
#include "core/strings.h"
#include "core/temp_dir.h"
#include "core/thread_pool.h"
#include "render/visualize.h"
#include "scenes/bop_dataset.h"
#include "scenes/dataset_writer.h"
#include "scenes/generators.h"
#include "scenes/manifest.h"

namespace posebench::scenes {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector2d;
using Eigen::Vector3d;

std::string SmallConfig(const std::string& extra = "") {
  return R"(kind: object_rgbd
seed: 5
frames: 3
objects:
  names: [duck, milk_carton, cup, joystick, can, shampoo, camera, juice_carton]
  count_min: 3
  count_max: 6
distractors:
  count_min: 1
  count_max: 2
table:
  texture_px: 32
camera:
  width: 160
  height: 120
  views_per_scene: 2
sensor:
  model: kinect_v1
  dot_window_px: 1
)" + extra;
}

// Generates `yaml` into `dir` with `threads` threads (and restores the default count).
GenerateSummary Generate(const std::string& yaml, const fs::path& dir, int threads,
                         Shard shard = {}) {
  const LoadedGenerator loaded = LoadGeneratorFromText(yaml, "test.yaml");
  const int previous = core::DefaultThreadCount();
  core::SetDefaultThreadCount(threads);
  GenerateOptions options;
  options.frames = loaded.frames;
  options.shard = shard;
  options.progress.mode = core::ProgressMode::kSilent;
  const GenerateSummary summary = GenerateDataset(*loaded.generator, dir, options);
  core::SetDefaultThreadCount(previous);
  return summary;
}

// One generated dataset shared by the format tests (generating takes a moment under ASan).
const fs::path& SharedDataset() {
  static core::ScopedTempDir* dir = [] {
    auto* d = new core::ScopedTempDir("object_rgbd_test");
    Generate(SmallConfig(), d->path() / "bop", 2);
    return d;
  }();
  static const fs::path path = dir->path() / "bop";
  return path;
}

void ExpectNumberArray(const core::Json& value, size_t n, const std::string& what) {
  ASSERT_TRUE(value.is_array()) << what;
  ASSERT_EQ(value.size(), n) << what;
  for (const auto& v : value) EXPECT_TRUE(v.is_number()) << what;
}

TEST(ObjectRgbd, WritesTheBopLayoutWithTypedKeys) {
  const fs::path& dir = SharedDataset();
  const core::Json camera = core::ReadJsonFile(dir / "camera.json");
  for (const char* key : {"cx", "cy", "depth_scale", "fx", "fy"})
    EXPECT_TRUE(camera.at(key).is_number_float()) << key;
  EXPECT_EQ(camera.at("width").get<int>(), 160);
  EXPECT_EQ(camera.at("height").get<int>(), 120);
  EXPECT_DOUBLE_EQ(camera.at("depth_scale").get<double>(), 0.1);

  const core::Json info = core::ReadJsonFile(dir / "models" / "models_info.json");
  ASSERT_EQ(info.size(), 8u);
  for (int obj_id = 1; obj_id <= 8; ++obj_id) {
    const core::Json& m = info.at(std::to_string(obj_id));
    for (const char* key : {"diameter", "min_x", "min_y", "min_z", "size_x", "size_y", "size_z"})
      EXPECT_TRUE(m.at(key).is_number()) << obj_id << " " << key;
    // Millimetres: zoo objects measure 5-30 cm.
    EXPECT_GT(m.at("diameter").get<double>(), 50.0);
    EXPECT_LT(m.at("diameter").get<double>(), 450.0);
    char ply[32];
    std::snprintf(ply, sizeof(ply), "obj_%06d.ply", obj_id);
    const std::string bytes = core::ReadFileToString(dir / "models" / ply);
    EXPECT_EQ(bytes.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
    EXPECT_THAT(bytes, testing::HasSubstr("property float x\n"));
    EXPECT_THAT(bytes, testing::HasSubstr("property uchar red\n"));
    EXPECT_THAT(bytes, testing::HasSubstr("property list uchar int vertex_indices\n"));
  }
  // milk_carton (2): Rz(180) as a row-major 4x4; can (5): continuous about z plus the flip.
  ExpectNumberArray(info.at("2").at("symmetries_discrete").at(0), 16, "milk symmetry");
  EXPECT_DOUBLE_EQ(info.at("2").at("symmetries_discrete").at(0).at(0).get<double>(), -1.0);
  EXPECT_DOUBLE_EQ(info.at("2").at("symmetries_discrete").at(0).at(15).get<double>(), 1.0);
  EXPECT_EQ(info.at("5").at("symmetries_continuous").at(0).at("axis"), core::Json({0, 0, 1}));
  EXPECT_FALSE(info.at("3").contains("symmetries_discrete"));  // The cup's handle.

  for (int scene = 0; scene < 3; ++scene) {
    char name[16];
    std::snprintf(name, sizeof(name), "%06d", scene);
    const fs::path s = dir / "train" / name;
    const core::Json cams = core::ReadJsonFile(s / "scene_camera.json");
    const core::Json gt = core::ReadJsonFile(s / "scene_gt.json");
    const core::Json gt_info = core::ReadJsonFile(s / "scene_gt_info.json");
    ASSERT_EQ(cams.size(), 2u);
    ASSERT_EQ(gt.size(), 2u);
    ASSERT_EQ(gt_info.size(), 2u);
    for (int im = 0; im < 2; ++im) {
      const std::string key = std::to_string(im);
      const core::Json& c = cams.at(key);
      ExpectNumberArray(c.at("cam_K"), 9, "cam_K");
      ExpectNumberArray(c.at("cam_R_w2c"), 9, "cam_R_w2c");
      ExpectNumberArray(c.at("cam_t_w2c"), 3, "cam_t_w2c");
      EXPECT_DOUBLE_EQ(c.at("depth_scale").get<double>(), 0.1);
      const core::Json& instances = gt.at(key);
      ASSERT_GE(instances.size(), 3u);
      ASSERT_LE(instances.size(), 6u);
      ASSERT_EQ(gt_info.at(key).size(), instances.size());
      for (size_t g = 0; g < instances.size(); ++g) {
        const core::Json& i = instances[g];
        EXPECT_TRUE(i.at("obj_id").is_number_integer());
        ExpectNumberArray(i.at("cam_R_m2c"), 9, "cam_R_m2c");
        ExpectNumberArray(i.at("cam_t_m2c"), 3, "cam_t_m2c");
        // Millimetres: the camera is 0.5-1.5 m from a table point near the objects.
        const Vector3d t(i.at("cam_t_m2c")[0].get<double>(), i.at("cam_t_m2c")[1].get<double>(),
                         i.at("cam_t_m2c")[2].get<double>());
        EXPECT_GT(t.norm(), 150.0);
        EXPECT_LT(t.norm(), 2200.0);
        const core::Json& gi = gt_info.at(key)[g];
        ExpectNumberArray(gi.at("bbox_obj"), 4, "bbox_obj");
        ExpectNumberArray(gi.at("bbox_visib"), 4, "bbox_visib");
        for (const char* k : {"px_count_all", "px_count_valid", "px_count_visib"})
          EXPECT_TRUE(gi.at(k).is_number_integer()) << k;
        EXPECT_LE(gi.at("px_count_visib").get<int64_t>(), gi.at("px_count_all").get<int64_t>());
        EXPECT_LE(gi.at("px_count_valid").get<int64_t>(), gi.at("px_count_all").get<int64_t>());
        EXPECT_GE(gi.at("visib_fract").get<double>(), 0.0);
        EXPECT_LE(gi.at("visib_fract").get<double>(), 1.0);
        char mask[32];
        std::snprintf(mask, sizeof(mask), "%06d_%06d.png", im, static_cast<int>(g));
        const core::Image<uint8_t> full = core::ReadPng8(s / "mask" / mask);
        const core::Image<uint8_t> visib = core::ReadPng8(s / "mask_visib" / mask);
        ASSERT_EQ(full.width(), 160);
        ASSERT_EQ(visib.height(), 120);
        int64_t all = 0, vis = 0, visible_outside_full = 0;
        for (size_t p = 0; p < full.size(); ++p) {
          all += full.data()[p] != 0;
          vis += visib.data()[p] != 0;
          visible_outside_full += visib.data()[p] != 0 && full.data()[p] == 0;
        }
        EXPECT_EQ(all, gi.at("px_count_all").get<int64_t>());
        EXPECT_EQ(vis, gi.at("px_count_visib").get<int64_t>());
        // Both masks sample pixel centres on the same triangles; only edge ties may differ.
        EXPECT_LE(visible_outside_full, std::max<int64_t>(2, vis / 50));
      }
      char image[16];
      std::snprintf(image, sizeof(image), "%06d.png", im);
      const core::Image<uint8_t> rgb = core::ReadPng8(s / "rgb" / image);
      EXPECT_EQ(rgb.channels(), 3);
      const core::Image<uint16_t> depth = core::ReadPng16(s / "depth" / image);
      EXPECT_EQ(depth.width(), 160);
      int64_t valid = 0;
      for (const uint16_t d : depth.pixels()) {
        valid += d != 0;
        if (d != 0) {
          EXPECT_GT(d * 0.1, 300.0);  // Millimetres (kinect_v1 range 0.4-4.5 m).
          EXPECT_LT(d * 0.1, 4600.0);
        }
      }
      EXPECT_GT(valid, depth.size() / 4);
    }
  }
}

TEST(ObjectRgbd, GroundTruthPosesProjectModelsIntoTheirMasks) {
  const BopDataset bop = BopDataset::Open(SharedDataset());
  int checked = 0;
  for (const int scene_id : bop.SceneIds("train")) {
    const BopScene scene = bop.OpenScene("train", scene_id);
    for (const int im : scene.ImageIds()) {
      const Eigen::Matrix3d K = scene.Camera(im).K;
      const auto& gts = scene.Gt(im);
      for (size_t g = 0; g < gts.size(); ++g) {
        const BopGtInfo& info = scene.GtInfo(im)[g];
        const std::array<int, 4> b = info.bbox_obj;
        const bool inside = b[0] >= 0 && b[1] >= 0 && b[0] + b[2] < 160 && b[1] + b[3] < 120;
        if (!inside || info.px_count_all < 30) continue;
        const bool unoccluded = info.visib_fract > 0.99;
        const core::Image<uint8_t> mask = unoccluded ? scene.ReadMaskVisib(im, static_cast<int>(g))
                                                     : scene.ReadMask(im, static_cast<int>(g));
        const core::TriangleMesh model = bop.LoadModelMesh_m(gts[g].obj_id);
        const Eigen::Isometry3d T = gts[g].T_camera_from_model_m();
        int64_t in = 0;
        for (const auto& p : model.positions) {
          const Vector3d q = T * p.cast<double>();
          const Vector3d uvw = K * q;
          const int u = static_cast<int>(std::lround(uvw.x() / uvw.z()));
          const int v = static_cast<int>(std::lround(uvw.y() / uvw.z()));
          // Within one pixel: vertices on the silhouette outline round either way.
          bool hit = false;
          for (int dy = -1; dy <= 1 && !hit; ++dy)
            for (int dx = -1; dx <= 1 && !hit; ++dx)
              hit = mask.view().Contains(u + dx, v + dy) && mask(u + dx, v + dy) != 0;
          in += hit;
        }
        EXPECT_GE(static_cast<double>(in), 0.95 * static_cast<double>(model.num_vertices()))
            << "scene " << scene_id << " image " << im << " gt " << g;
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 6);
}

// 2D convex hull (Andrew's monotone chain), counter-clockwise.
std::vector<Vector2d> ConvexHull(std::vector<Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Vector2d& a, const Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Vector2d& o, const Vector2d& a, const Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Vector2d> hull(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], p[i - 1]) <= 0) --k;
    hull[k++] = p[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

// True when a separating line exists between two convex polygons (separating axis theorem).
bool Disjoint(const std::vector<Vector2d>& a, const std::vector<Vector2d>& b) {
  for (const auto* poly : {&a, &b}) {
    for (size_t i = 0; i < poly->size(); ++i) {
      const Vector2d e = (*poly)[(i + 1) % poly->size()] - (*poly)[i];
      const Vector2d n(-e.y(), e.x());
      double amin = 1e9, amax = -1e9, bmin = 1e9, bmax = -1e9;
      for (const auto& p : a) amin = std::min(amin, n.dot(p)), amax = std::max(amax, n.dot(p));
      for (const auto& p : b) bmin = std::min(bmin, n.dot(p)), bmax = std::max(bmax, n.dot(p));
      if (amax < bmin || bmax < amin) return true;
    }
  }
  return false;
}

TEST(ObjectRgbd, ObjectsRestOnTheTableWithoutInterpenetration) {
  const BopDataset bop = BopDataset::Open(SharedDataset());
  for (const int scene_id : bop.SceneIds("train")) {
    const BopScene scene = bop.OpenScene("train", scene_id);
    const BopImageCamera& cam = scene.Camera(0);
    ASSERT_TRUE(cam.R_w2c && cam.t_w2c_mm);
    Eigen::Isometry3d T_camera_from_world = Eigen::Isometry3d::Identity();
    T_camera_from_world.linear() = *cam.R_w2c;
    T_camera_from_world.translation() = *cam.t_w2c_mm * 1e-3;
    std::vector<std::vector<Vector2d>> footprints;
    for (const BopGtPose& gt : scene.Gt(0)) {
      const core::TriangleMesh model = bop.LoadModelMesh_m(gt.obj_id);
      const Eigen::Isometry3d T = T_camera_from_world.inverse() * gt.T_camera_from_model_m();
      double min_z = 1e9;
      std::vector<Vector2d> xy;
      for (const auto& p : model.positions) {
        const Vector3d w = T * p.cast<double>();
        min_z = std::min(min_z, w.z());
        xy.push_back(w.head<2>());
      }
      EXPECT_NEAR(min_z, 0.0, 1e-5) << "scene " << scene_id << " obj " << gt.obj_id;
      footprints.push_back(ConvexHull(xy));
    }
    for (size_t i = 0; i < footprints.size(); ++i)
      for (size_t j = 0; j < i; ++j)
        EXPECT_TRUE(Disjoint(footprints[i], footprints[j]))
            << "scene " << scene_id << " " << i << "/" << j;
  }
}

TEST(ObjectRgbd, IdenticalForAnyThreadCountAndSharding) {
  core::ScopedTempDir tmp("object_rgbd_determinism");
  const std::string yaml = SmallConfig();
  Generate(yaml, tmp / "t1", 1);
  Generate(yaml, tmp / "t2", 2);
  for (int i = 0; i < 3; ++i) Generate(yaml, tmp / core::StrCat("s", i), 2, Shard{i, 3});
  MergeDatasets({tmp / "s0", tmp / "s1", tmp / "s2"}, tmp / "merged");
  const std::string m1 = core::ReadFileToString(tmp / "t1" / "manifest.json");
  EXPECT_EQ(m1, core::ReadFileToString(tmp / "t2" / "manifest.json"));
  EXPECT_EQ(m1, core::ReadFileToString(tmp / "merged" / "manifest.json"));
  const Manifest manifest = ReadManifest(tmp / "t1");
  EXPECT_TRUE(manifest.complete);
  EXPECT_EQ(manifest.files.count("train/000002/scene_gt.json"), 1u);
  EXPECT_EQ(manifest.files.count("models/obj_000008.ply"), 1u);
}

TEST(ObjectRgbd, ResolvedConfigReloadsToItself) {
  const LoadedGenerator a = LoadGeneratorFromText(SmallConfig(), "test.yaml");
  const std::string resolved = a.generator->ResolvedConfigYaml();
  EXPECT_THAT(resolved, testing::HasSubstr("baseline_m"));  // The sensor's parameters.
  const LoadedGenerator b = LoadGeneratorFromText(resolved, "config.yaml");
  EXPECT_EQ(b.generator->ResolvedConfigYaml(), resolved);
}

void ExpectRejected(const std::string& yaml, const std::string& key) {
  try {
    LoadGeneratorFromText(yaml, "bad.yaml");
    ADD_FAILURE() << "accepted; expected an error naming " << key;
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput) << e.what();
    EXPECT_THAT(e.what(), testing::HasSubstr("bad.yaml: " + key)) << e.what();
  }
}

TEST(ObjectRgbd, BadConfigsAreRejectedNamingTheKey) {
  auto with_objects = [](const std::string& objects) {
    return "kind: object_rgbd\nobjects:\n" + objects;
  };
  ExpectRejected(with_objects("  names: [duck, toaster]\n"), "objects.names[1]");
  ExpectRejected(with_objects("  names: [duck, duck]\n"), "objects.names");
  ExpectRejected(with_objects("  names: []\n"), "objects.names");
  ExpectRejected(with_objects("  count_max: 40\n"), "objects.count_max");
  ExpectRejected(with_objects("  count_min: 5\n  count_max: 4\n"), "objects.count_max");
  ExpectRejected(with_objects("  names: [duck, can]\n  repeats: false\n  count_max: 3\n"),
                 "objects.count_max");
  ExpectRejected(with_objects("  colour: 0.3\n"), "objects.colour");
  ExpectRejected("kind: object_rgbd\ncamera:\n  distance_min_m: -1\n", "camera.distance_min_m");
  ExpectRejected("kind: object_rgbd\nsensor:\n  model: stereo\n", "sensor.model");
  ExpectRejected("kind: object_rgbd\noutput:\n  split: ../x\n", "output.split");
}

// Regenerates docs/images/datasets/object_rgbd_contact_sheet.png (run with
// --gtest_also_run_disabled_tests --gtest_filter='*ContactSheet*'): per row one image of a
// scene: RGB, depth (Turbo), visible masks coloured per instance over grey, full masks.
TEST(ObjectRgbd, DISABLED_WritesContactSheet) {
  core::ScopedTempDir tmp("object_rgbd_sheet");
  const std::string yaml = R"(kind: object_rgbd
seed: 3
frames: 4
camera:
  width: 320
  height: 240
  views_per_scene: 2
sensor:
  model: kinect_v1
  dot_window_px: 1
)";
  Generate(yaml, tmp / "bop", 2);
  const BopDataset bop = BopDataset::Open(tmp / "bop");
  const int w = 320, h = 240, gap = 4, columns = 4;
  std::vector<std::pair<int, int>> rows;
  for (const int s : bop.SceneIds("train"))
    for (const int im : bop.OpenScene("train", s).ImageIds()) rows.emplace_back(s, im);
  rows.resize(std::min<size_t>(rows.size(), 6));
  core::Image<uint8_t> sheet(columns * w + (columns - 1) * gap,
                             static_cast<int>(rows.size()) * (h + gap) - gap, 3, 255);
  auto blit = [&](const core::Image<uint8_t>& image, int col, int row) {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < 3; ++c)
          sheet(col * (w + gap) + x, row * (h + gap) + y, c) =
              image(x, y, image.channels() == 3 ? c : 0);
  };
  const std::array<std::array<uint8_t, 3>, 8> palette = {{{230, 25, 75},
                                                          {60, 180, 75},
                                                          {255, 225, 25},
                                                          {0, 130, 200},
                                                          {245, 130, 48},
                                                          {145, 30, 180},
                                                          {70, 240, 240},
                                                          {240, 50, 230}}};
  for (size_t r = 0; r < rows.size(); ++r) {
    const BopScene scene = bop.OpenScene("train", rows[r].first);
    const int im = rows[r].second;
    blit(scene.ReadRgb(im), 0, static_cast<int>(r));
    const core::Image<float> depth = scene.ReadDepth_m(im);
    blit(render::ColourizeDepth(depth, 0.3, 2.0), 1, static_cast<int>(r));
    core::Image<uint8_t> visib(w, h, 3, 60), full(w, h, 3, 60);
    for (size_t g = 0; g < scene.Gt(im).size(); ++g) {
      const auto& colour = palette[g % palette.size()];
      const core::Image<uint8_t> mv = scene.ReadMaskVisib(im, static_cast<int>(g));
      const core::Image<uint8_t> mf = scene.ReadMask(im, static_cast<int>(g));
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
          for (int c = 0; c < 3; ++c) {
            if (mv(x, y) != 0) visib(x, y, c) = colour[c];
            if (mf(x, y) != 0)
              full(x, y, c) = static_cast<uint8_t>((full(x, y, c) + colour[c]) / 2);
          }
        }
      }
    }
    blit(visib, 2, static_cast<int>(r));
    blit(full, 3, static_cast<int>(r));
  }
  const fs::path out = fs::path(POSEBENCH_SOURCE_DIR) / "docs" / "images" / "datasets";
  fs::create_directories(out);
  core::WritePng(out / "object_rgbd_contact_sheet.png", sheet, {9});
}

}  // namespace
}  // namespace posebench::scenes
