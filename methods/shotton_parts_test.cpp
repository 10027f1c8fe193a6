#include "methods/shotton_parts.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "methods/canonical_body.h"

namespace posebench::methods {
namespace {

const double kNan = std::numeric_limits<double>::quiet_NaN();

std::array<Eigen::Vector3d, kNumJoints> Offsets() {
  std::array<Eigen::Vector3d, kNumJoints> o;
  for (int j = 0; j < kNumJoints; ++j)
    o[static_cast<size_t>(j)] = Eigen::Vector3d(0.1 * j, -0.05 * j, 0.0);
  return o;
}

TEST(FillMissingJoints, TranslatesTheMeanSkeletonOntoTheFoundJoints) {
  const auto offsets = Offsets();
  Eigen::MatrixXd joints = Eigen::MatrixXd::Constant(kNumJoints, 3, kNan);
  // Two found joints: residuals (1, 2, 3) and (1, 2, 5) -> t = (1, 2, 4).
  joints.row(0) = (offsets[0] + Eigen::Vector3d(1, 2, 3)).transpose();
  joints.row(5) = (offsets[5] + Eigen::Vector3d(1, 2, 5)).transpose();
  FillMissingJoints(offsets, Eigen::Vector3d(9, 9, 9), joints);
  EXPECT_TRUE(joints.allFinite());
  EXPECT_NEAR((joints.row(0).transpose() - (offsets[0] + Eigen::Vector3d(1, 2, 3))).norm(), 0.0,
              1e-12);
  EXPECT_NEAR((joints.row(7).transpose() - (offsets[7] + Eigen::Vector3d(1, 2, 4))).norm(), 0.0,
              1e-12);
  // Nothing found: the mean skeleton sits on the centroid.
  Eigen::MatrixXd none = Eigen::MatrixXd::Constant(kNumJoints, 3, kNan);
  FillMissingJoints(offsets, Eigen::Vector3d(0, 1, 2), none);
  EXPECT_NEAR((none.row(3).transpose() - (offsets[3] + Eigen::Vector3d(0, 1, 2))).norm(), 0.0,
              1e-12);
}

TEST(BestCorrespondencePoint, MinimisesTheExpectedGeodesicError) {
  PartMedoids medoids;
  for (int k = 0; k < kNumParts; ++k) {
    medoids.point[static_cast<size_t>(k)] = static_cast<uint32_t>(100 + k);
    for (int c = 0; c < kNumParts; ++c)
      medoids.mean_distance_m[static_cast<size_t>(k)][static_cast<size_t>(c)] = k == c ? 0.05 : 0.5;
  }
  // Part 3 is far from everything except itself, parts 1 and 2 are close to each other.
  medoids.mean_distance_m[1][2] = medoids.mean_distance_m[2][1] = 0.08;
  std::vector<float> p(kNumParts, 0.0f);
  p[1] = 0.3f;
  p[2] = 0.3f;
  p[3] = 0.4f;
  // Expected errors: medoid 1: 0.3*0.05 + 0.3*0.08 + 0.4*0.5 = 0.239; medoid 2 the same; medoid 3:
  // 0.3*0.5 + 0.3*0.5 + 0.4*0.05 = 0.32. The argmax part (3) is not the best choice.
  EXPECT_EQ(BestCorrespondencePoint(medoids, p), 101u);
  p[3] = 0.9f;
  EXPECT_EQ(BestCorrespondencePoint(medoids, p), 103u);
}

TEST(CanonicalBody, GeodesicTableIsSymmetricAndMatchesDijkstra) {
  const auto body = CanonicalBody::Load("capsule", 64);
  const metrics::GeodesicTable& t = body->table();
  ASSERT_EQ(t.num_points, 64);
  const bodymodels::MeshGraph graph = bodymodels::BuildMeshGraph(body->rest_mesh());
  const std::vector<double> d =
      bodymodels::GeodesicDistances(graph, body->kernel().point_vertices[5]);
  for (uint32_t j = 0; j < 64; ++j) {
    EXPECT_EQ(t.Distance_m(j, j), 0.0f);
    EXPECT_EQ(t.Distance_m(5, j), t.Distance_m(j, 5));
    const double expected = d[body->kernel().point_vertices[j]];
    if (std::isfinite(expected)) {
      EXPECT_NEAR(t.Distance_m(5, j), expected, 1e-5);
    }
  }
  // Snapping a rest-pose vertex finds itself (or a vertex at the same place).
  const Eigen::Vector3f p = body->rest_mesh().positions[17];
  EXPECT_EQ((body->rest_mesh().positions[body->NearestVertex(p)] - p).norm(), 0.0f);
  const PartMedoids medoids = ComputePartMedoids(*body);
  int with_medoid = 0;
  for (int c = 0; c < kNumParts; ++c) {
    const uint32_t point = medoids.point[static_cast<size_t>(c)];
    if (point == metrics::kNoCorrespondencePoint) continue;
    ++with_medoid;
    // The medoid of a part is a point some vertex of the part maps to.
    bool on_part = false;
    for (size_t v = 0; v < body->num_vertices(); ++v)
      on_part = on_part || (body->vertex_parts()[v] == c &&
                            body->PointOfVertex(static_cast<uint32_t>(v)) == point);
    EXPECT_TRUE(on_part) << c;
  }
  EXPECT_GT(with_medoid, 10);
}

}  // namespace
}  // namespace posebench::methods
