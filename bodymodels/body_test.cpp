#include <algorithm>
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "bodymodels/capsule_body.h"
#include "bodymodels/geodesics.h"
#include "bodymodels/internal/geometry.h"
#include "bodymodels/internal/test_bodies.h"
#include "bodymodels/parts.h"
#include "bodymodels/shapes.h"
#include "bodymodels/spheres.h"
#include "core/rng.h"
#include "core/temp_dir.h"
#include "core/thread_pool.h"

namespace posebench::bodymodels {
namespace {

using internal::TestCapsuleBody;
using internal::TestMakeHumanBody;

TEST(BodyShapes, FifteenShapesKeepTheVertexIndexingAndSpanOneToTwoMetres) {
  const BodyModel& body = TestMakeHumanBody();
  const auto& shapes = StandardBodyShapes();
  ASSERT_GE(shapes.size(), 15u);
  double lowest = 1e300, tallest = 0.0, previous = 0.0;
  for (const BodyShape& shape : shapes) {
    const BodyModel shaped = ApplyBodyShape(body, shape);
    ASSERT_EQ(shaped.rest_mesh.num_vertices(), body.rest_mesh.num_vertices());
    ASSERT_EQ(shaped.rest_mesh.triangles, body.rest_mesh.triangles);
    const double height = shaped.rest_mesh.Bounds().sizes().y();
    EXPECT_NEAR(height, shape.height_m, 1e-4);
    EXPECT_GT(height, previous);
    previous = height;
    lowest = std::min(lowest, height);
    tallest = std::max(tallest, height);
    for (int j = 0; j < kNumJoints; ++j)
      EXPECT_TRUE(internal::PointInsideMesh(
          shaped.rest_mesh, shaped.rig.joints_m[static_cast<size_t>(j)].cast<double>()))
          << shape.name << " " << JointName(j);
  }
  EXPECT_NEAR(lowest, 1.0, 1e-4);
  EXPECT_NEAR(tallest, 2.0, 1e-4);
}

TEST(BodyShapes, ChildHasRelativelyShorterLegsThanTheAdult) {
  const BodyModel& body = TestMakeHumanBody();
  auto leg_fraction = [&](const BodyShape& s) {
    const BodyModel b = ApplyBodyShape(body, s);
    return b.rig.joints_m[static_cast<size_t>(Index(Joint::kHipLeft))].y() / s.height_m;
  };
  EXPECT_LT(leg_fraction(StandardBodyShapes().front()),
            leg_fraction(StandardBodyShapes().back()) - 0.02);
}

std::vector<double> PartAreas(const core::TriangleMesh& mesh, const std::vector<int32_t>& labels) {
  std::vector<double> area(kNumBodyParts, 0.0);
  for (const auto& t : mesh.triangles) {
    const double a = 0.5 * (mesh.positions[t[1]] - mesh.positions[t[0]])
                               .cross(mesh.positions[t[2]] - mesh.positions[t[0]])
                               .norm();
    for (int k = 0; k < 3; ++k)
      area[static_cast<size_t>(labels[t[static_cast<size_t>(k)]])] += a / 3.0;
  }
  return area;
}

TEST(BodyParts, ThirtyOnePartsEachOneConnectedRegion) {
  const BodyModel& body = TestMakeHumanBody();
  const auto labels = LabelBodyParts(body.rest_mesh, body.rig);
  ASSERT_EQ(labels.size(), body.rest_mesh.num_vertices());
  const auto neighbours = internal::VertexNeighbours(body.rest_mesh);
  for (int part = 0; part < kNumBodyParts; ++part) {
    std::vector<uint32_t> members;
    for (uint32_t v = 0; v < labels.size(); ++v)
      if (labels[v] == part) members.push_back(v);
    ASSERT_FALSE(members.empty()) << BodyPartName(part);
    std::set<uint32_t> seen = {members[0]};
    std::vector<uint32_t> stack = {members[0]};
    while (!stack.empty()) {
      const uint32_t u = stack.back();
      stack.pop_back();
      for (uint32_t w : neighbours[u])
        if (labels[w] == part && seen.insert(w).second) stack.push_back(w);
    }
    EXPECT_EQ(seen.size(), members.size()) << BodyPartName(part) << " is not one region";
  }
}

TEST(BodyParts, LeftAndRightPartsMirrorWithin10PercentOfArea) {
  const BodyModel& body = TestMakeHumanBody();
  const auto area = PartAreas(body.rest_mesh, LabelBodyParts(body.rest_mesh, body.rig));
  for (int part = 0; part < kNumBodyParts; ++part) {
    const int mirror = MirrorBodyPart(part);
    EXPECT_EQ(MirrorBodyPart(mirror), part);
    EXPECT_NEAR(area[static_cast<size_t>(part)] / area[static_cast<size_t>(mirror)], 1.0, 0.1)
        << BodyPartName(part) << " vs " << BodyPartName(mirror);
  }
  // Sides are right: the left hand is at +x.
  const auto labels = LabelBodyParts(body.rest_mesh, body.rig);
  for (uint32_t v = 0; v < labels.size(); ++v)
    if (labels[v] == static_cast<int>(BodyPart::kLeftHand)) {
      ASSERT_GT(body.rest_mesh.positions[v].x(), 0.2f);
    }
}

TEST(Geodesics, FlatGridDistanceAlongAnAxisIsExact) {
  core::TriangleMesh grid;
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 5; ++x) grid.positions.emplace_back(0.1f * x, 0.1f * y, 0.0f);
  for (uint32_t y = 0; y < 4; ++y)
    for (uint32_t x = 0; x < 4; ++x) {
      const uint32_t a = y * 5 + x;
      grid.triangles.push_back({a, a + 1, a + 6});
      grid.triangles.push_back({a, a + 6, a + 5});
    }
  const auto d = GeodesicDistances(BuildMeshGraph(grid), 0);
  EXPECT_NEAR(d[4], 0.4, 1e-6);
  EXPECT_NEAR(d[24], 0.4 * std::sqrt(2.0), 1e-6);  // Along the diagonals.
  EXPECT_NEAR(d[7], 0.1 + 0.1 * std::sqrt(2.0), 1e-6);
}

TEST(Geodesics, AtLeastEuclideanAndSymmetricOnTenThousandPairs) {
  const BodyModel& body = TestMakeHumanBody();
  const MeshGraph graph = BuildMeshGraph(body.rest_mesh);
  core::Rng rng = core::Rng::ForItem(3, core::RngStream::kTest, 0);
  std::vector<uint32_t> sources(100);
  for (auto& s : sources) s = rng.UniformInt(static_cast<uint32_t>(body.rest_mesh.num_vertices()));
  std::vector<std::vector<double>> d(sources.size());
  core::ParallelFor(0, 100, 1, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i)
      d[static_cast<size_t>(i)] = GeodesicDistances(graph, sources[static_cast<size_t>(i)]);
  });
  int pairs = 0;
  for (size_t i = 0; i < sources.size(); ++i)
    for (size_t j = 0; j < sources.size(); ++j) {
      const double dij = d[i][sources[j]], dji = d[j][sources[i]];
      const double euclid =
          (body.rest_mesh.positions[sources[i]] - body.rest_mesh.positions[sources[j]])
              .cast<double>()
              .norm();
      ASSERT_TRUE(std::isfinite(dij));
      ASSERT_GE(dij, euclid - 1e-7);
      ASSERT_NEAR(dij, dji, 1e-9);
      ++pairs;
    }
  EXPECT_EQ(pairs, 10000);
}

const GeodesicKernel& MakeHumanKernel() {
  static const GeodesicKernel kernel = BuildGeodesicKernel(TestMakeHumanBody().rest_mesh);
  return kernel;
}

TEST(GeodesicKernel, RowsSumToOneAndKeepOnlyNeighboursWithinTheCutoff) {
  const GeodesicKernel& k = MakeHumanKernel();
  ASSERT_EQ(k.num_points(), 3000u);
  ASSERT_EQ(k.alpha.size(), TestMakeHumanBody().rest_mesh.num_vertices());
  const double min_value_unnormalised = std::exp(-0.5 * 3.0 * 3.0);
  for (size_t i = 0; i < k.num_points(); ++i) {
    double sum = 0.0;
    bool self = false;
    float largest = 0.0f;
    const auto& row_offsets = k.matrix.row_begin;
    const auto& neighbours = k.matrix.neighbour;
    auto values = [&](size_t e) { return static_cast<float>(k.matrix.weight[e]); };
    const auto row_begin = static_cast<size_t>(row_offsets[i]);
    const auto row_end = static_cast<size_t>(row_offsets[i + 1]);
    for (size_t e = row_begin; e < row_end; ++e) {
      sum += values(e);
      self |= static_cast<size_t>(neighbours[e]) == i;
      largest = std::max(largest, values(e));
      if (e > row_begin) {
        ASSERT_LT(neighbours[e - 1], neighbours[e]);
      }
    }
    ASSERT_NEAR(sum, 1.0, 1e-5);
    ASSERT_TRUE(self);
    // The smallest kept entry relative to the self entry (kernel value 1) is above exp(-4.5).
    for (size_t e = row_begin; e < row_end; ++e)
      ASSERT_GE(values(e) / largest, min_value_unnormalised * 0.999);
  }
  // Alpha maps each discretisation vertex to itself.
  for (size_t i = 0; i < k.num_points(); ++i) ASSERT_EQ(k.alpha[k.point_vertices[i]], i);
  // Near-uniform: every vertex within 2.5 cm of a point.
  EXPECT_LT(k.max_vertex_to_point_m, 0.025);
}

TEST(GeodesicKernel, SameInputsGiveIdenticalKernelBytesForAnyThreadCount) {
  const BodyModel& body = TestMakeHumanBody();
  const int previous_threads = core::DefaultThreadCount();
  core::SetDefaultThreadCount(1);
  const GeodesicKernel one = BuildGeodesicKernel(body.rest_mesh);
  core::SetDefaultThreadCount(2);
  const GeodesicKernel two = BuildGeodesicKernel(body.rest_mesh);
  core::SetDefaultThreadCount(previous_threads);
  EXPECT_EQ(EncodeGeodesicKernel(one, 1), EncodeGeodesicKernel(two, 1));
  EXPECT_EQ(EncodeGeodesicKernel(one, 1), EncodeGeodesicKernel(MakeHumanKernel(), 1));
}

TEST(GeodesicKernel, CacheRoundTripsAndRebuildsWhenStale) {
  core::ScopedTempDir dir("bodymodels-kernel");
  setenv("POSEBENCH_CACHE_DIR", dir.path().c_str(), 1);
  const BodyModel& body = TestCapsuleBody();
  GeodesicKernelOptions options;
  options.num_points = 500;
  bool first = true, second = false;
  const GeodesicKernel built =
      LoadOrBuildGeodesicKernel(body.rest_mesh, "capsule", options, false, &first);
  const GeodesicKernel cached =
      LoadOrBuildGeodesicKernel(body.rest_mesh, "capsule", options, false, &second);
  options.sigma_m = 0.04;  // A different key: not read from the old file.
  bool third = true;
  LoadOrBuildGeodesicKernel(body.rest_mesh, "capsule", options, false, &third);
  unsetenv("POSEBENCH_CACHE_DIR");
  EXPECT_FALSE(first);
  EXPECT_TRUE(second);
  EXPECT_FALSE(third);
  EXPECT_EQ(EncodeGeodesicKernel(built, 5), EncodeGeodesicKernel(cached, 5));
  GeodesicKernel decoded;
  EXPECT_FALSE(DecodeGeodesicKernel(EncodeGeodesicKernel(built, 5), 6, decoded));
}

TEST(IntersectionSpheres, FifteenPerLegInsideTheMeshAttachedToThighOrShin) {
  const BodyModel& body = TestMakeHumanBody();
  const auto spheres = LegIntersectionSpheres(body.rest_mesh, body.rig);
  ASSERT_EQ(spheres.size(), 2u * kSpheresPerLeg);
  const Eigen::Vector3d directions[6] = {Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX(),
                                         Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitY(),
                                         Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ()};
  for (const auto& s : spheres) {
    EXPECT_GT(s.radius_m, 0.01f);
    const std::set<int> allowed =
        s.leg == 0 ? std::set<int>{Index(Joint::kHipLeft), Index(Joint::kKneeLeft)}
                   : std::set<int>{Index(Joint::kHipRight), Index(Joint::kKneeRight)};
    EXPECT_EQ(allowed.count(s.limb), 1u);
    EXPECT_EQ(s.center_m.x() > 0.0f, s.leg == 0);
    for (const auto& d : directions)
      EXPECT_TRUE(internal::PointInsideMesh(body.rest_mesh,
                                            s.center_m.cast<double>() + 0.99 * s.radius_m * d));
  }
  // Equal spacing along each leg.
  const double step = (spheres[1].center_m - spheres[0].center_m).norm();
  for (int i = 1; i < kSpheresPerLeg; ++i)
    EXPECT_NEAR(
        (spheres[static_cast<size_t>(i)].center_m - spheres[static_cast<size_t>(i - 1)].center_m)
            .norm(),
        step, 0.01);
}

TEST(CapsuleBody, IsOneClosedConnectedMesh) {
  const BodyModel& body = TestCapsuleBody();
  const core::TriangleMesh& mesh = body.rest_mesh;
  EXPECT_GT(mesh.num_vertices(), 1000u);
  std::map<std::pair<uint32_t, uint32_t>, int> edge_count;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = t[static_cast<size_t>(k)], b = t[static_cast<size_t>((k + 1) % 3)];
      ++edge_count[std::minmax(a, b)];
    }
  for (const auto& [edge, count] : edge_count) ASSERT_EQ(count, 2);
  const auto d = GeodesicDistances(BuildMeshGraph(mesh), 0);
  for (double x : d) ASSERT_TRUE(std::isfinite(x));
  // Outward orientation: the signed volume is positive and near the capsules' union volume scale.
  double volume = 0.0;
  for (const auto& t : mesh.triangles)
    volume += mesh.positions[t[0]].cast<double>().dot(
                  mesh.positions[t[1]].cast<double>().cross(mesh.positions[t[2]].cast<double>())) /
              6.0;
  EXPECT_GT(volume, 0.03);
  EXPECT_LT(volume, 0.12);
}

}  // namespace
}  // namespace posebench::bodymodels
