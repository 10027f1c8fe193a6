#include "render/renderer.h"

#include <array>
#include <cmath>
#include <cstring>
#include <numbers>
#include <set>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/thread_pool.h"
#include "render/shapes.h"

namespace posebench::render {
namespace {

core::PinholeIntrinsics Intrinsics(int width, int height, double f) {
  return {f, f, 0.5 * (width - 1), 0.5 * (height - 1), width, height};
}

// A camera at the origin looking down +z, world = camera frame.
core::Camera AxisCamera(const core::PinholeIntrinsics& k) {
  return core::Camera{k, Eigen::Isometry3d::Identity()};
}

class BackendTest : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Renderer> Make() { return CreateRenderer(GetParam()); }
};

TEST_P(BackendTest, PlaneAtDistanceGivesThatDepthEverywhere) {
  auto renderer = Make();
  const double d = 2.345;
  const core::TriangleMesh plane = MakeRectangle(-50, -50, 50, 50, d);
  renderer->SetScene({&plane, 1});
  GBuffer g;
  RenderRequest request;
  renderer->Render(AxisCamera(Intrinsics(64, 48, 40.0)), request, g);
  ASSERT_EQ(g.depth_m.width(), 64);
  for (int y = 0; y < 48; ++y) {
    for (int x = 0; x < 64; ++x) {
      ASSERT_NEAR(g.depth_m(x, y), d, 1e-5 * d) << x << "," << y;
      ASSERT_TRUE(g.triangle_id(x, y) == 1 || g.triangle_id(x, y) == 2);
    }
  }
  // A tilted camera sees z along its own axis: depth = d / cos(angle) on the axis pixel.
  const double angle = 0.3;
  core::Camera tilted = AxisCamera(Intrinsics(65, 49, 40.0));
  tilted.T_world_from_camera.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).matrix();
  renderer->Render(tilted, request, g);
  EXPECT_NEAR(g.depth_m(32, 24), d / std::cos(angle), 1e-5 * d);
}

TEST_P(BackendTest, SphereSilhouetteAreaMatchesClosedForm) {
  auto renderer = Make();
  const double r = 0.5;
  const double d = 3.0;
  const double f = 500.0;
  const core::TriangleMesh sphere = MakeUvSphere(Eigen::Vector3d(0, 0, d), r, 256, 512);
  renderer->SetScene({&sphere, 1});
  GBuffer g;
  renderer->Render(AxisCamera(Intrinsics(320, 240, f)), {}, g);
  int covered = 0;
  for (float z : g.depth_m.pixels()) covered += z > 0.0f;
  // On-axis sphere: the silhouette is a circle of radius f tan(alpha), sin(alpha) = r / d.
  const double rho = f * r / std::sqrt(d * d - r * r);
  const double area = std::numbers::pi * rho * rho;
  EXPECT_NEAR(covered, area, 0.005 * area);
  // The nearest point is on the axis at d - r.
  EXPECT_NEAR(g.depth_m(160, 120), d - r, 2e-3);
}

TEST_P(BackendTest, CubeFacesGetTheirTriangleIds) {
  auto renderer = Make();
  const core::TriangleMesh cube = MakeCube(Eigen::Vector3d::Zero(), 1.0);
  renderer->SetScene({&cube, 1});
  const core::PinholeIntrinsics k = Intrinsics(60, 60, 60.0);
  // Face order -z, +z, -y, +y, -x, +x; a camera 3 m out along each face's normal sees only it.
  const Eigen::Vector3d normals[6] = {-Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(),
                                      -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitY(),
                                      -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitX()};
  for (int face = 0; face < 6; ++face) {
    const Eigen::Vector3d up =
        std::abs(normals[face].y()) > 0.5 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
    const core::Camera camera = LookAt(k, 3.0 * normals[face], Eigen::Vector3d::Zero(), up);
    GBuffer g;
    renderer->Render(camera, {}, g);
    std::set<uint32_t> ids;
    for (uint32_t id : g.triangle_id.pixels()) {
      if (id != 0) ids.insert(id);
    }
    EXPECT_EQ(ids, (std::set<uint32_t>{static_cast<uint32_t>(2 * face + 1),
                                       static_cast<uint32_t>(2 * face + 2)}))
        << "face " << face;
    EXPECT_NEAR(g.depth_m(30, 30), 2.5f, 1e-5f) << "face " << face;
  }
}

// Pixel (u, v) samples the ray through its centre (u, v): a rectangle whose image spans
// u in [9.7, 20.3] and v in [5.2, 15.6] covers exactly columns 10..20 and rows 6..15.
TEST_P(BackendTest, PixelCentresAreAtIntegerCoordinates) {
  auto renderer = Make();
  const core::PinholeIntrinsics k{50.0, 40.0, 12.0, 9.0, 32, 24};
  const double z = 2.0;
  const auto X = [&](double u) { return (u - k.cx) / k.fx * z; };
  const auto Y = [&](double v) { return (v - k.cy) / k.fy * z; };
  const core::TriangleMesh rect = MakeRectangle(X(9.7), Y(5.2), X(20.3), Y(15.6), z);
  renderer->SetScene({&rect, 1});
  GBuffer g;
  renderer->Render(AxisCamera(k), {}, g);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const bool inside = u >= 10 && u <= 20 && v >= 6 && v <= 15;
      EXPECT_EQ(g.depth_m(u, v) > 0.0f, inside) << "pixel " << u << "," << v;
    }
  }
}

TEST_P(BackendTest, DerivedBuffersFollowTheHitTriangle) {
  auto renderer = Make();
  core::TriangleMesh rect = MakeRectangle(-1, -1, 1, 1, 2.0);
  rect.vertex_int_attributes["part"] = {10, 11, 12, 13};
  rect.vertex_float_attributes["xy"] = {2, {-1, -1, 1, -1, 1, 1, -1, 1}};
  renderer->SetScene({&rect, 1});
  RenderRequest request;
  request.buffers = {.barycentrics = true,
                     .nearest_vertex = true,
                     .normal = true,
                     .rgb = true,
                     .float_attributes = {"xy"},
                     .int_attributes = {"part"}};
  const core::PinholeIntrinsics k = Intrinsics(41, 41, 20.0);
  GBuffer g;
  renderer->Render(AxisCamera(k), request, g);
  // The interpolated "xy" attribute equals the hit point's x, y; the nearest vertex is the corner
  // of the pixel's quadrant; the normal faces the camera.
  for (const auto& [u, v] :
       {std::pair{12, 12}, std::pair{28, 12}, std::pair{28, 28}, std::pair{12, 28}}) {
    const Eigen::Vector3d p = k.Unproject(Eigen::Vector2d(u, v), 2.0);
    EXPECT_NEAR(g.float_attributes.at("xy")(u, v, 0), p.x(), 1e-4) << u << "," << v;
    EXPECT_NEAR(g.float_attributes.at("xy")(u, v, 1), p.y(), 1e-4) << u << "," << v;
    const uint32_t corner = g.nearest_vertex(u, v);
    ASSERT_LT(corner, 4u);
    EXPECT_EQ(rect.positions[corner].x() > 0, p.x() > 0);
    EXPECT_EQ(rect.positions[corner].y() > 0, p.y() > 0);
    EXPECT_EQ(g.int_attributes.at("part")(u, v), 10 + static_cast<int>(corner));
    EXPECT_FLOAT_EQ(g.normal_camera(u, v, 2), -1.0f);
    EXPECT_GT(g.rgb(u, v, 0), 0);
  }
  EXPECT_EQ(g.depth_m.width(), 41);
}

// Triangles in every corner order and winding, paired (consecutive, sharing an edge) or not: a
// lone triangle, and two consecutive triangles that share only a vertex. Whatever the backend does
// internally (Embree intersects consecutive edge-sharing triangles as quads), every pixel must get
// the triangle it sees and barycentrics that interpolate to the hit point.
TEST_P(BackendTest, EveryCornerOrderAndPairingResolvesToTheSeenTriangle) {
  auto renderer = Make();
  core::TriangleMesh mesh;
  // Six unit squares side by side in x at z = 3, each as two triangles with a different rotation
  // and winding of their corners; then a lone triangle, and two triangles sharing one vertex.
  const std::array<std::array<int, 3>, 6> kOrders = {
      {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}}};
  auto add_vertex = [&](float x, float y) {
    mesh.positions.emplace_back(x, y, 3.0f);
    return static_cast<uint32_t>(mesh.positions.size() - 1);
  };
  for (int square = 0; square < 6; ++square) {
    const float x0 = -3.0f + static_cast<float>(square);
    const std::array<uint32_t, 4> c = {add_vertex(x0, -1.0f), add_vertex(x0 + 1, -1.0f),
                                       add_vertex(x0 + 1, 0.0f), add_vertex(x0, 0.0f)};
    const std::array<uint32_t, 3> a = {c[0], c[1], c[2]};
    const std::array<uint32_t, 3> b = {c[0], c[2], c[3]};
    const auto& order = kOrders[static_cast<size_t>(square)];
    const auto& order_b = kOrders[static_cast<size_t>(5 - square)];
    mesh.triangles.push_back({a[order[0]], a[order[1]], a[order[2]]});
    mesh.triangles.push_back({b[order_b[0]], b[order_b[1]], b[order_b[2]]});
  }
  mesh.triangles.push_back({add_vertex(-3, 0.2f), add_vertex(-1, 0.2f), add_vertex(-2, 1.2f)});
  const uint32_t shared = add_vertex(1, 0.2f);
  mesh.triangles.push_back({add_vertex(0, 0.2f), shared, add_vertex(0.5f, 1.2f)});
  mesh.triangles.push_back({shared, add_vertex(2, 0.2f), add_vertex(1.5f, 1.2f)});
  std::vector<float> xy;
  for (const auto& p : mesh.positions) xy.insert(xy.end(), {p.x(), p.y()});
  mesh.vertex_float_attributes["xy"] = {2, xy};
  renderer->SetScene({&mesh, 1});
  RenderRequest request;
  request.buffers.barycentrics = true;
  request.buffers.float_attributes = {"xy"};
  const core::PinholeIntrinsics k = Intrinsics(97, 41, 40.0);
  GBuffer g;
  renderer->Render(AxisCamera(k), request, g);
  int hits = 0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const uint32_t id = g.triangle_id(u, v);
      if (id == 0) continue;
      ++hits;
      const Eigen::Vector3d p = k.Unproject(Eigen::Vector2d(u, v), 3.0);
      ASSERT_NEAR(g.float_attributes.at("xy")(u, v, 0), p.x(), 1e-4) << u << "," << v;
      ASSERT_NEAR(g.float_attributes.at("xy")(u, v, 1), p.y(), 1e-4) << u << "," << v;
      // The pixel's ray passes inside (or on the edge of) the triangle it reports.
      const auto& t = mesh.triangles[id - 1];
      const Eigen::Vector2f q(static_cast<float>(p.x()), static_cast<float>(p.y()));
      auto edge = [&](int i, int j) {
        const Eigen::Vector2f a = mesh.positions[t[i]].head<2>();
        const Eigen::Vector2f b = mesh.positions[t[j]].head<2>();
        const Eigen::Vector2f c = mesh.positions[t[3 - i - j]].head<2>();
        auto cross = [](const Eigen::Vector2f& e, const Eigen::Vector2f& f) {
          return e.x() * f.y() - e.y() * f.x();
        };
        return cross(b - a, q - a) * cross(b - a, c - a) >= -1e-5f;
      };
      EXPECT_TRUE(edge(0, 1) && edge(1, 2) && edge(0, 2))
          << "pixel " << u << "," << v << " id " << id;
    }
  }
  EXPECT_GT(hits, 600);
}

TEST_P(BackendTest, UpdatedPositionsMoveTheSurface) {
  auto renderer = Make();
  const core::TriangleMesh near_plane = MakeRectangle(-5, -5, 5, 5, 1.0);
  renderer->SetScene({&near_plane, 1});
  GBuffer g;
  const core::Camera camera = AxisCamera(Intrinsics(16, 16, 10.0));
  renderer->Render(camera, {}, g);
  EXPECT_NEAR(g.depth_m(8, 8), 1.0f, 1e-6f);
  for (int frame = 2; frame < 5; ++frame) {
    const core::TriangleMesh moved = MakeRectangle(-5, -5, 5, 5, frame);
    renderer->UpdatePositions(0, moved.positions);
    renderer->Render(camera, {}, g);
    EXPECT_NEAR(g.depth_m(8, 8), frame, 1e-5f * frame);
  }
}

TEST_P(BackendTest, OneAndTwoThreadsGiveIdenticalBytes) {
  const core::TriangleMesh sphere = MakeUvSphere(Eigen::Vector3d(0.1, 0, 2), 0.6, 32, 64);
  const core::TriangleMesh cube = MakeCube(Eigen::Vector3d(-0.3, 0.2, 1.5), 0.3);
  const std::vector<core::TriangleMesh> meshes = {sphere, cube};
  RenderRequest request;
  request.buffers.barycentrics = true;
  request.buffers.nearest_vertex = true;
  request.buffers.normal = true;
  request.buffers.rgb = true;
  const core::Camera camera = AxisCamera(Intrinsics(97, 61, 70.0));
  auto render_with = [&](int threads) {
    core::SetDefaultThreadCount(threads);
    auto renderer = Make();
    renderer->SetScene(meshes);
    GBuffer g;
    renderer->Render(camera, request, g);
    return g;
  };
  const int default_threads = core::DefaultThreadCount();
  const GBuffer a = render_with(1);
  const GBuffer b = render_with(2);
  core::SetDefaultThreadCount(default_threads);
  auto same = [](const auto& x, const auto& y) {
    return x.size() == y.size() &&
           std::memcmp(x.data(), y.data(), x.size() * sizeof(*x.data())) == 0;
  };
  EXPECT_TRUE(same(a.depth_m, b.depth_m));
  EXPECT_TRUE(same(a.triangle_id, b.triangle_id));
  EXPECT_TRUE(same(a.barycentrics, b.barycentrics));
  EXPECT_TRUE(same(a.nearest_vertex, b.nearest_vertex));
  EXPECT_TRUE(same(a.normal_camera, b.normal_camera));
  EXPECT_TRUE(same(a.rgb, b.rgb));
}

// Depth, triangle id and nearest vertex alone take the Resolver's whole-tile path (Tile4x4) for
// tiles inside the image; with a shaded buffer requested too, every pixel goes through Hit / Miss.
// Both must write the same bytes, on an image whose sides are not multiples of the 4x4 tile.
TEST_P(BackendTest, UnshadedBuffersAreTheSameWithAndWithoutShading) {
  const core::TriangleMesh sphere = MakeUvSphere(Eigen::Vector3d(0.1, 0, 2), 0.6, 32, 64);
  const core::TriangleMesh cube = MakeCube(Eigen::Vector3d(-0.3, 0.2, 1.5), 0.3);
  const std::vector<core::TriangleMesh> meshes = {sphere, cube};
  auto renderer = Make();
  renderer->SetScene(meshes);
  const core::Camera camera = AxisCamera(Intrinsics(97, 61, 70.0));
  RenderRequest plain;
  plain.buffers.nearest_vertex = true;
  RenderRequest shaded = plain;
  shaded.buffers.barycentrics = true;
  GBuffer a, b;
  renderer->Render(camera, plain, a);
  renderer->Render(camera, shaded, b);
  auto same = [](const auto& x, const auto& y) {
    return x.size() == y.size() && x.size() > 0 &&
           std::memcmp(x.data(), y.data(), x.size() * sizeof(*x.data())) == 0;
  };
  EXPECT_TRUE(same(a.depth_m, b.depth_m));
  EXPECT_TRUE(same(a.triangle_id, b.triangle_id));
  EXPECT_TRUE(same(a.nearest_vertex, b.nearest_vertex));
  int hits = 0;
  for (uint32_t id : a.triangle_id.pixels()) hits += id != 0;
  EXPECT_GT(hits, 500);
}

INSTANTIATE_TEST_SUITE_P(AllBackends, BackendTest, ::testing::Values("embree", "osmesa", "egl"),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                           return param.param;
                         });

TEST(CreateRenderer, UnknownBackendIsBadInputListingTheKnownOnes) {
  try {
    CreateRenderer("vulkan");
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput);
    EXPECT_NE(std::string(e.what()).find("embree, osmesa, egl"), std::string::npos) << e.what();
  }
}

TEST(AvailableBackends, ListsEveryBackendOnThisMachine) {
  EXPECT_EQ(AvailableBackends(), KnownBackends());
}

TEST(Renderer, RefusesWrongVertexCountsAndMissingAttributes) {
  auto renderer = CreateRenderer("embree");
  const core::TriangleMesh rect = MakeRectangle(-1, -1, 1, 1, 2.0);
  renderer->SetScene({&rect, 1});
  EXPECT_THROW(renderer->UpdatePositions(0, std::vector<Eigen::Vector3f>(3)), core::Error);
  EXPECT_THROW(renderer->UpdatePositions(1, rect.positions), core::Error);
  RenderRequest request;
  request.buffers.float_attributes = {"missing"};
  GBuffer g;
  EXPECT_THROW(renderer->Render(AxisCamera(Intrinsics(8, 8, 8.0)), request, g), core::Error);
}

}  // namespace
}  // namespace posebench::render
