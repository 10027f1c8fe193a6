#include "scenes/object_zoo.h"

#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/data_paths.h"
#include "core/error.h"
#include "core/png.h"
#include "core/rng.h"
#include "render/renderer.h"
#include "render/shapes.h"

namespace posebench::scenes {
namespace {

using Eigen::Vector3d;

// Largest over the vertices of `t(v)` of the distance to the nearest vertex (brute force).
double MaxNearestDistance_m(const core::TriangleMesh& mesh, const Eigen::Isometry3d& t) {
  double worst = 0.0;
  for (const auto& p : mesh.positions) {
    const Vector3d q = t * p.cast<double>();
    double best = std::numeric_limits<double>::max();
    for (const auto& r : mesh.positions)
      best = std::min(best, (r.cast<double>() - q).squaredNorm());
    worst = std::max(worst, std::sqrt(best));
  }
  return worst;
}

Eigen::Isometry3d RotationAbout(const Vector3d& axis, double deg) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(deg * std::numbers::pi / 180.0, axis).toRotationMatrix();
  return t;
}

bool Available(const std::string& name) {
  for (const auto& file : core::KnownDataFiles()) {
    if (file.id == name || (name == "teapot" && file.id == "teapots"))
      return core::FindDataFile(file).has_value();
  }
  return true;  // Procedural.
}

TEST(ObjectZoo, CanDiameterIsTheDiagonalOfItsAxialSection) {
  const auto can = GetZooObject("can", "test");
  // 11 cm high, end discs of radius 3.0 cm inside 3.3 cm bevelled rims; 64 segments (even) give
  // diametrically opposite vertices, so the farthest pair joins opposite edges of the two end
  // discs: hypot(6.0 cm, 11 cm) (the rims give only hypot(6.6, 10.3) = 12.2 cm).
  EXPECT_NEAR(can->diameter_m, std::hypot(0.060, 0.110), 1e-6);
}

TEST(ObjectZoo, DiameterMatchesBruteForce) {
  core::Rng rng(7);
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 300; ++i)
    points.emplace_back(rng.Uniform(-1, 1), rng.Uniform(-0.2, 0.3), rng.Uniform(-0.5, 0.5));
  double brute = 0.0;
  for (const auto& a : points)
    for (const auto& b : points) brute = std::max(brute, (a - b).cast<double>().norm());
  EXPECT_DOUBLE_EQ(Diameter_m(points), brute);
}

TEST(ObjectZoo, DiscreteSymmetriesMapTheVertexSetOntoItself) {
  for (const std::string name : {"milk_carton", "shampoo", "joystick", "can"}) {
    const auto object = GetZooObject(name, "test");
    ASSERT_FALSE(object->symmetries_discrete.empty()) << name;
    for (const auto& t : object->symmetries_discrete) {
      EXPECT_TRUE(t.linear().isUnitary(1e-12)) << name;
      EXPECT_NEAR(t.linear().determinant(), 1.0, 1e-12) << name;
      EXPECT_LT(MaxNearestDistance_m(object->mesh, t), 1e-6) << name;
    }
  }
}

TEST(ObjectZoo, ShapesWithoutSymmetryAreNotMappedOntoThemselves) {
  // The transforms that would be symmetries but for one part (cap, handle, lens).
  EXPECT_GT(MaxNearestDistance_m(GetZooObject("juice_carton", "test")->mesh,
                                 RotationAbout(Vector3d::UnitZ(), 180)),
            0.01);
  EXPECT_GT(MaxNearestDistance_m(GetZooObject("cup", "test")->mesh,
                                 RotationAbout(Vector3d::UnitZ(), 180)),
            0.01);
  EXPECT_GT(MaxNearestDistance_m(GetZooObject("camera", "test")->mesh,
                                 RotationAbout(Vector3d::UnitZ(), 180)),
            0.01);
  // The milk carton has Rz(180) but not Rz(90) (the gable ridge runs along x).
  EXPECT_GT(MaxNearestDistance_m(GetZooObject("milk_carton", "test")->mesh,
                                 RotationAbout(Vector3d::UnitZ(), 90)),
            0.005);
  for (const std::string name : {"juice_carton", "cup", "camera"}) {
    EXPECT_TRUE(GetZooObject(name, "test")->symmetries_discrete.empty()) << name;
    EXPECT_TRUE(GetZooObject(name, "test")->symmetries_continuous.empty()) << name;
  }
}

TEST(ObjectZoo, CanIsInvariantUnderAnyRotationAboutItsAxis) {
  const auto can = GetZooObject("can", "test");
  ASSERT_EQ(can->symmetries_continuous.size(), 1u);
  const ContinuousSymmetry& s = can->symmetries_continuous[0];
  EXPECT_EQ(s.axis, Vector3d::UnitZ());
  EXPECT_EQ(s.offset_m, Vector3d::Zero());
  // Rotations by the tessellation step map vertices exactly; any other angle lands within half a
  // segment chord of a vertex (64 segments of a 3.3 cm radius: 1.6 mm).
  EXPECT_LT(MaxNearestDistance_m(can->mesh, RotationAbout(s.axis, 360.0 / 64 * 5)), 1e-6);
  const double half_chord = 0.033 * std::sin(std::numbers::pi / 64) + 1e-6;
  for (const double deg : {1.0, 17.3, 123.4}) {
    EXPECT_LT(MaxNearestDistance_m(can->mesh, RotationAbout(s.axis, deg)), half_chord) << deg;
  }
  // A rotation about another axis is no symmetry.
  EXPECT_GT(MaxNearestDistance_m(can->mesh, RotationAbout(Vector3d::UnitX(), 90)), 0.01);
}

TEST(ObjectZoo, EveryObjectHasARealisticSizeAndRestsUprightFirst) {
  for (const std::string& name : ZooObjectNames()) {
    if (!Available(name)) {
      ADD_FAILURE() << name << ": Debian data missing (scripts/install-deps.sh)";
      continue;
    }
    const auto object = GetZooObject(name, "test");
    const Eigen::AlignedBox3f box = object->mesh.Bounds();
    EXPECT_GE(box.sizes().maxCoeff(), 0.05f) << name;
    EXPECT_LE(box.sizes().maxCoeff(), 0.30f) << name;
    EXPECT_GE(object->diameter_m, box.sizes().maxCoeff() - 1e-6) << name;
    EXPECT_LE(object->diameter_m, box.sizes().norm() + 1e-6) << name;
    // Origin at the bounding-box centre (along z for every object; BOP models are centred).
    EXPECT_NEAR(box.center().z(), 0.0f, 1e-5f) << name;
    ASSERT_FALSE(object->resting_rotations.empty()) << name;
    EXPECT_TRUE(object->resting_rotations[0].isIdentity()) << name;
    for (const auto& r : object->resting_rotations)
      EXPECT_NEAR(r.determinant(), 1.0, 1e-12) << name;
    const bool procedural = name == "milk_carton" || name == "juice_carton" || name == "cup" ||
                            name == "shampoo" || name == "camera" || name == "joystick" ||
                            name == "can";
    EXPECT_EQ(object->family, procedural ? "procedural" : "debian") << name;
  }
}

TEST(ObjectZoo, ProceduralNormalsPointOutwardsOfClosedShapes) {
  // The can is convex: every triangle's normal points away from its centre.
  for (const std::string name : {"can"}) {
    const auto object = GetZooObject(name, "test");
    const auto& m = object->mesh;
    for (const auto& t : m.triangles) {
      const Eigen::Vector3f a = m.positions[t[0]], b = m.positions[t[1]], c = m.positions[t[2]];
      const Eigen::Vector3f n = (b - a).cross(c - a);
      if (n.norm() < 1e-12f) continue;
      EXPECT_GT(n.dot((a + b + c) / 3.0f), 0.0f) << name;
    }
  }
}

TEST(ObjectZoo, DistractorsAreDeterministicAndSized) {
  core::Rng a = core::Rng::ForItem(3, core::RngStream::kTest, 1);
  core::Rng b = core::Rng::ForItem(3, core::RngStream::kTest, 1);
  for (int i = 0; i < 10; ++i) {
    const ZooObject x = MakeDistractor(a, 0.03, 0.12);
    const ZooObject y = MakeDistractor(b, 0.03, 0.12);
    EXPECT_EQ(x.name, y.name);
    ASSERT_EQ(x.mesh.positions.size(), y.mesh.positions.size());
    EXPECT_EQ(x.mesh.positions, y.mesh.positions);
    EXPECT_LE(x.mesh.Bounds().sizes().maxCoeff(), 0.12f + 1e-6f);
    EXPECT_GE(x.mesh.Bounds().sizes().maxCoeff(), 0.03f - 1e-6f);
  }
}

TEST(ObjectZoo, UnknownNameIsRejectedNamingTheKey) {
  try {
    GetZooObject("toaster", "cfg.yaml: objects.names[2]");
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput);
    EXPECT_THAT(e.what(), testing::HasSubstr("cfg.yaml: objects.names[2]"));
    EXPECT_THAT(e.what(), testing::HasSubstr("toaster"));
  }
}

}  // namespace
}  // namespace posebench::scenes

namespace posebench::scenes {
namespace {

// Regenerates docs/images/datasets/object_zoo.png (run with --gtest_also_run_disabled_tests
// --gtest_filter='*ZooPicture*'): every zoo object upright in its model frame, seen from 35
// degrees above the horizon, on a 20 cm grid of tiles so sizes compare.
TEST(ObjectZoo, DISABLED_WritesZooPicture) {
  const std::vector<std::string>& names = ZooObjectNames();
  const int tile = 200, columns = 7;
  const int rows = static_cast<int>((names.size() + columns - 1) / columns);
  core::Image<uint8_t> sheet(columns * tile, rows * tile, 3, 255);
  auto renderer = render::CreateRenderer("embree");
  const auto k = core::PinholeIntrinsics::FromHorizontalFov(tile, tile, 40.0);
  for (size_t i = 0; i < names.size(); ++i) {
    const auto object = GetZooObject(names[i], "test");
    std::vector<core::TriangleMesh> meshes = {object->mesh};
    renderer->SetScene(meshes);
    // Every tile sees a 0.36 m wide view: sizes compare across tiles.
    const double elevation = 35.0 * std::numbers::pi / 180.0, distance = 0.5;
    const Vector3d eye = distance * Vector3d(std::cos(elevation) * 0.6, -std::cos(elevation) * 0.8,
                                             std::sin(elevation));
    const core::Camera camera = render::LookAt(k, eye, Vector3d::Zero(), Vector3d::UnitZ());
    render::RenderRequest request;
    request.buffers.rgb = true;
    request.background_rgb = Eigen::Vector3f(0.93f, 0.93f, 0.93f);
    render::GBuffer g;
    renderer->Render(camera, request, g);
    const int ox = static_cast<int>(i % columns) * tile, oy = static_cast<int>(i / columns) * tile;
    for (int y = 0; y < tile; ++y)
      for (int x = 0; x < tile; ++x)
        for (int c = 0; c < 3; ++c) sheet(ox + x, oy + y, c) = g.rgb(x, y, c);
  }
  const std::filesystem::path out =
      std::filesystem::path(POSEBENCH_SOURCE_DIR) / "docs" / "images" / "datasets";
  std::filesystem::create_directories(out);
  core::WritePng(out / "object_zoo.png", sheet, {9});
}

}  // namespace
}  // namespace posebench::scenes
