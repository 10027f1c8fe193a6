#include "render/silhouette.h"

#include <algorithm>
#include <array>
#include <vector>

#include <gtest/gtest.h>

#include "core/rng.h"

namespace posebench::render {
namespace {

using Eigen::Vector3d;
using Triangle = core::TriangleMesh::Triangle;

// fx = fy = 1 and the principal point at 0: a point (u, v, 1) projects to pixel (u, v) exactly.
core::PinholeIntrinsics UnitIntrinsics(int width, int height) {
  return {1.0, 1.0, 0.0, 0.0, width, height};
}

int64_t MaskCount(const core::Image<uint8_t>& mask) {
  int64_t n = 0;
  for (const uint8_t v : mask.pixels()) n += v != 0;
  return n;
}

TEST(Silhouette, RectangleCoversThePixelCentresInsideIt) {
  const core::PinholeIntrinsics k = UnitIntrinsics(20, 16);
  // [2.3, 7.6] x [1.4, 4.8] holds the centres x = 3..7, y = 2..4.
  const std::vector<Vector3d> p = {{2.3, 1.4, 1}, {7.6, 1.4, 1}, {7.6, 4.8, 1}, {2.3, 4.8, 1}};
  const std::vector<Triangle> triangles = {{0, 1, 2}, {0, 2, 3}};
  core::Image<uint8_t> mask(k.width, k.height, 1, 0);
  const Silhouette s = RasterizeSilhouette(p, triangles, k, mask);
  EXPECT_EQ(s.px_count, 15);
  EXPECT_EQ(MaskCount(mask), 15);
  EXPECT_EQ(s.bbox, (std::array<int, 4>{3, 2, 4, 2}));
  EXPECT_EQ(s.row_begin, 2);
  EXPECT_EQ(s.row_end, 5);
  EXPECT_EQ(s.col_begin, 3);
  EXPECT_EQ(s.col_end, 8);
  for (int y = 2; y <= 4; ++y)
    for (int x = 3; x <= 7; ++x) EXPECT_EQ(mask(x, y), 255) << x << " " << y;
}

// The right triangle with legs from (0.5, 0.5) to 10.7 holds the centres i, j >= 1 with
// i + j <= 11 (the hypotenuse is x + y = 11.2): 10 + 9 + ... + 1 = 55 pixels, whichever winding.
// Its rows are 10 candidate pixels wide, so they go by spans.
TEST(Silhouette, RightTriangleCoversATriangularNumberOfPixels) {
  const core::PinholeIntrinsics k = UnitIntrinsics(16, 16);
  const std::vector<Vector3d> p = {{0.5, 0.5, 1}, {10.7, 0.5, 1}, {0.5, 10.7, 1}};
  for (const Triangle& t : {Triangle{0, 1, 2}, Triangle{0, 2, 1}}) {
    core::Image<uint8_t> mask(k.width, k.height, 1, 0);
    const Silhouette s = RasterizeSilhouette(p, std::vector<Triangle>{t}, k, mask);
    EXPECT_EQ(s.px_count, 55);
    EXPECT_EQ(MaskCount(mask), 55);
    EXPECT_EQ(s.bbox, (std::array<int, 4>{1, 1, 9, 9}));
    for (int j = 1; j <= 10; ++j)
      for (int i = 1; i <= 10; ++i) EXPECT_EQ(mask(i, j) != 0, i + j <= 11) << i << " " << j;
  }
}

// Three candidate pixels per row: the per-pixel path. 3 + 2 + 1 = 6 pixels.
TEST(Silhouette, SmallTriangleCoversATriangularNumberOfPixels) {
  const core::PinholeIntrinsics k = UnitIntrinsics(8, 8);
  const std::vector<Vector3d> p = {{0.5, 0.5, 1}, {3.7, 0.5, 1}, {0.5, 3.7, 1}};
  core::Image<uint8_t> mask(k.width, k.height, 1, 0);
  const Silhouette s = RasterizeSilhouette(p, std::vector<Triangle>{{0, 1, 2}}, k, mask);
  EXPECT_EQ(s.px_count, 6);
  EXPECT_EQ(MaskCount(mask), 6);
  EXPECT_EQ(s.bbox, (std::array<int, 4>{1, 1, 2, 2}));
}

TEST(Silhouette, TruncatedSilhouetteKeepsItsWholeBox) {
  const core::PinholeIntrinsics k = UnitIntrinsics(10, 10);
  // [-2.6, 2.4] x [1.4, 3.6]: centres x = -2..2, y = 2..3, of which x = 0..2 are in the image.
  const std::vector<Vector3d> p = {{-2.6, 1.4, 1}, {2.4, 1.4, 1}, {2.4, 3.6, 1}, {-2.6, 3.6, 1}};
  core::Image<uint8_t> mask(k.width, k.height, 1, 0);
  const Silhouette s = RasterizeSilhouette(p, std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}}, k, mask);
  EXPECT_EQ(s.bbox, (std::array<int, 4>{-2, 2, 4, 1}));
  EXPECT_EQ(s.px_count, 6);
  EXPECT_EQ(MaskCount(mask), 6);
  EXPECT_EQ(s.col_begin, 0);
  EXPECT_EQ(s.col_end, 3);
}

TEST(Silhouette, DegenerateAndBehindTheCameraTrianglesSetNothing) {
  const core::PinholeIntrinsics k = UnitIntrinsics(10, 10);
  const std::vector<Vector3d> p = {{1, 1, 1}, {8, 1, 1}, {8, 8, 1},  {1.5, 1.5, 1},
                                   {3, 3, 1}, {6, 6, 1}, {1, 1, -1}, {8, 1, -1}};
  core::Image<uint8_t> mask(k.width, k.height, 1, 0);
  const Silhouette s = RasterizeSilhouette(p, std::vector<Triangle>{{3, 4, 5}, {6, 7, 2}}, k, mask);
  EXPECT_EQ(s.px_count, 0);
  EXPECT_EQ(MaskCount(mask), 0);
  EXPECT_EQ(s.bbox, (std::array<int, 4>{-1, -1, -1, -1}));
  EXPECT_EQ(s.row_begin, s.row_end);
}

// The spans of wide rows give exactly the pixels of the per-pixel edge test, on random
// triangles of all sizes, partly outside the image.
TEST(Silhouette, SpansMatchThePerPixelEdgeTest) {
  const core::PinholeIntrinsics k = UnitIntrinsics(30, 20);
  core::Rng rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Vector3d> p;
    std::vector<Triangle> triangles;
    const double spread = trial % 2 == 0 ? 4.0 : 30.0;
    for (uint32_t t = 0; t < 4; ++t) {
      const double cx = rng.Uniform(-10.0, 40.0), cy = rng.Uniform(-10.0, 30.0);
      for (int v = 0; v < 3; ++v)
        p.emplace_back(cx + rng.Uniform(-spread, spread), cy + rng.Uniform(-spread, spread), 1.0);
      triangles.push_back({3 * t, 3 * t + 1, 3 * t + 2});
    }
    core::Image<uint8_t> mask(k.width, k.height, 1, 0);
    const Silhouette s = RasterizeSilhouette(p, triangles, k, mask);

    // Every pixel centre of the search range against the three edge functions
    // sign ((e1 - e0).x (y - e0.y) - (e1 - e0).y (x - e0.x)) >= 0, operation for operation.
    core::Image<uint8_t> expected(k.width, k.height, 1, 0);
    int x_min = 1 << 20, y_min = 1 << 20, x_max = -(1 << 20), y_max = -(1 << 20);
    for (const Triangle& t : triangles) {
      const Eigen::Vector2d a = p[t[0]].head<2>(), b = p[t[1]].head<2>(), c = p[t[2]].head<2>();
      const double area = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
      if (area == 0.0) continue;
      const double sign = area > 0 ? 1.0 : -1.0;
      auto inside = [&](const Eigen::Vector2d& e0, const Eigen::Vector2d& e1, int x, int y) {
        const Eigen::Vector2d e = e1 - e0;
        return !(sign * (e.x() * (y - e0.y()) - e.y() * (x - e0.x())) < 0);
      };
      for (int y = -k.height; y < 2 * k.height; ++y) {
        for (int x = -k.width; x < 2 * k.width; ++x) {
          if (!inside(a, b, x, y) || !inside(b, c, x, y) || !inside(c, a, x, y)) continue;
          x_min = std::min(x_min, x), x_max = std::max(x_max, x);
          y_min = std::min(y_min, y), y_max = std::max(y_max, y);
          if (x >= 0 && x < k.width && y >= 0 && y < k.height) expected(x, y) = 255;
        }
      }
    }
    ASSERT_EQ(MaskCount(mask), MaskCount(expected)) << "trial " << trial;
    EXPECT_EQ(s.px_count, MaskCount(expected)) << "trial " << trial;
    for (int y = 0; y < k.height; ++y)
      for (int x = 0; x < k.width; ++x)
        ASSERT_EQ(mask(x, y), expected(x, y)) << "trial " << trial << " " << x << " " << y;
    const std::array<int, 4> box =
        x_max < x_min ? std::array<int, 4>{-1, -1, -1, -1}
                      : std::array<int, 4>{x_min, y_min, x_max - x_min, y_max - y_min};
    EXPECT_EQ(s.bbox, box) << "trial " << trial;
  }
}

}  // namespace
}  // namespace posebench::render
